//! Saving scene files: the file at the path is always the last save, whole,
//! whatever fails (a refusing folder, a writer that fails half-way, the
//! process killed before the rename).

use std::{
    fs, io,
    path::{Path, PathBuf},
    process::Command,
    time::{Duration, Instant},
};

use bevy_phong::scene::{
    PhongScene, SceneSaveError,
    save::{write_atomically, write_atomically_with},
};

/// A folder of its own for one test, empty.
fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bevy_phong_save_{name}_{}", std::process::id()));
    fs::remove_dir_all(&dir).ok();
    fs::create_dir_all(&dir).expect("a temporary folder");
    dir
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .expect("the folder")
        .map(|e| {
            e.expect("an entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    names.sort();
    names
}

const OLD: &str = "(lights: [Point(position: (1, 2, 3))])";

fn two_light_scene() -> PhongScene {
    PhongScene::from_ron("(lights: [Point(position: (0, 4, 0)), Directional()])").expect("parses")
}

#[test]
fn a_save_replaces_the_file_whole_and_leaves_nothing_beside_it() {
    let dir = folder("whole");
    let path = dir.join("room.phong.ron");
    fs::write(&path, OLD).expect("the old file");
    let scene = two_light_scene();
    scene.save(&path).expect("it saves");
    let text = fs::read_to_string(&path).expect("the saved file");
    // Read back, the file is the scene it was made from: its two lights.
    let read = PhongScene::from_ron(&text).expect("the saved file parses");
    assert_eq!(read.lights.len(), 2);
    assert_eq!(text, scene.to_ron().expect("RON"));
    assert_eq!(names(&dir), ["room.phong.ron"]);
    fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_writer_that_fails_half_way_keeps_the_last_save() {
    let dir = folder("half");
    let path = dir.join("room.phong.ron");
    fs::write(&path, OLD).expect("the old file");
    let new = two_light_scene().to_ron().expect("RON");
    // Half of the new file, then the disk is full. 8 KiB of it, more than
    // the writer's buffer, so that some reaches the temporary file.
    let long = new.repeat(1 + 16_384 / new.len());
    let error = write_atomically_with(&path, |out| {
        out.write_all(&long.as_bytes()[..long.len() / 2])?;
        Err(io::Error::new(io::ErrorKind::StorageFull, "no space left"))
    })
    .expect_err("the write fails");
    match &error {
        SceneSaveError::Io { step, path: p, .. } => {
            assert_eq!(*step, "write");
            assert_eq!(p, &path);
        }
        other => panic!("expected the write step's error, got {other:?}"),
    }
    let message = error.to_string();
    assert!(
        message.contains("room.phong.ron") && message.contains("no space left"),
        "{message}"
    );
    assert_eq!(fs::read_to_string(&path).expect("the old file"), OLD);
    // The temporary file is gone.
    assert_eq!(names(&dir), ["room.phong.ron"]);
    fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_folder_that_takes_no_file_keeps_the_last_save() {
    // A folder whose mode forbids new files: only where the mode binds this
    // process (root may write anywhere; CI runs as root).
    let dir = folder("read_only");
    let path = dir.join("room.phong.ron");
    fs::write(&path, OLD).expect("the old file");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        fs::set_permissions(&dir, fs::Permissions::from_mode(0o555)).expect("chmod");
        let binds = fs::File::create(dir.join("probe")).is_err();
        if binds {
            let error = two_light_scene()
                .save(&path)
                .expect_err("the folder refuses");
            assert!(
                matches!(error, SceneSaveError::Io { step: "create", .. }),
                "{error:?}"
            );
            assert_eq!(fs::read_to_string(&path).expect("the old file"), OLD);
            assert_eq!(names(&dir), ["room.phong.ron"]);
        }
        fs::set_permissions(&dir, fs::Permissions::from_mode(0o755)).expect("chmod back");
    }
    fs::remove_dir_all(&dir).ok();
    // A folder in which nobody, root included, can make a file: /proc's.
    #[cfg(target_os = "linux")]
    {
        let path = Path::new("/proc/self/room.phong.ron");
        let error = write_atomically(path, OLD.as_bytes()).expect_err("/proc refuses");
        assert!(
            matches!(&error, SceneSaveError::Io { step: "create", path: p, .. } if p == path),
            "{error:?}"
        );
        assert!(
            error.to_string().contains("/proc/self/room.phong.ron"),
            "{error}"
        );
        assert!(!path.exists());
    }
    // A folder that does not exist: said, nothing made.
    let path = std::env::temp_dir().join("bevy_phong_no_such_folder/room.phong.ron");
    let error = write_atomically(&path, OLD.as_bytes()).expect_err("no folder");
    assert!(error.to_string().contains("could not create"), "{error}");
    assert!(!path.exists());
}

/// What the child process of the kill test does: given a folder in
/// `BEVY_PHONG_SAVE_CHILD` and a way to stop in `BEVY_PHONG_SAVE_STOP`
/// (`half`: half the file written; `whole`: all of it, flushed), it starts a
/// save of `room.phong.ron` there, says so with a file `ready`, and waits to
/// be killed before the save ends. Alone (no variable) it does nothing.
#[test]
#[ignore = "the child process of a_process_killed_mid_save_leaves_the_last_save"]
fn save_child_killed_mid_save() {
    let Ok(dir) = std::env::var("BEVY_PHONG_SAVE_CHILD") else {
        return;
    };
    let dir = PathBuf::from(dir);
    let whole = std::env::var("BEVY_PHONG_SAVE_STOP").as_deref() == Ok("whole");
    let new = two_light_scene().to_ron().expect("RON").repeat(64);
    let _ = write_atomically_with(&dir.join("room.phong.ron"), |out| {
        let end = if whole { new.len() } else { new.len() / 2 };
        out.write_all(&new.as_bytes()[..end])?;
        out.flush()?;
        fs::write(dir.join("ready"), "")?;
        std::thread::sleep(Duration::from_secs(120));
        Ok(())
    });
}

#[test]
fn a_process_killed_mid_save_leaves_the_last_save() {
    let test_binary = std::env::current_exe().expect("the test binary");
    for stop in ["half", "whole"] {
        let dir = folder(&format!("killed_{stop}"));
        let path = dir.join("room.phong.ron");
        fs::write(&path, OLD).expect("the old file");
        let mut child = Command::new(&test_binary)
            .args([
                "save::save_child_killed_mid_save",
                "--exact",
                "--ignored",
                "--test-threads=1",
            ])
            .env("BEVY_PHONG_SAVE_CHILD", &dir)
            .env("BEVY_PHONG_SAVE_STOP", stop)
            .stdout(std::process::Stdio::null())
            .spawn()
            .expect("the child starts");
        let started = Instant::now();
        while !dir.join("ready").exists() {
            if let Some(status) = child.try_wait().expect("the child's state") {
                panic!("the child ended ({status}) before it was saving");
            }
            assert!(
                started.elapsed() < Duration::from_secs(60),
                "the child never got to saving"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
        // SIGKILL: no destructor, no clean-up, as a crash or `kill -9`.
        child.kill().expect("kill");
        child.wait().expect("the child's end");
        assert_eq!(
            fs::read_to_string(&path).expect("the old file"),
            OLD,
            "stopped at {stop}"
        );
        // The new bytes went to a file of their own beside it, not over it.
        let leftovers: Vec<String> = names(&dir)
            .into_iter()
            .filter(|n| n != "room.phong.ron" && n != "ready")
            .collect();
        assert_eq!(leftovers.len(), 1, "{leftovers:?}");
        assert!(
            leftovers[0].starts_with(".room.phong.ron.") && leftovers[0].ends_with(".saving"),
            "{leftovers:?}"
        );
        // And the next save still lands.
        two_light_scene().save(&path).expect("a later save");
        assert_eq!(
            PhongScene::from_ron(&fs::read_to_string(&path).unwrap())
                .unwrap()
                .lights
                .len(),
            2
        );
        fs::remove_dir_all(&dir).ok();
    }
}
