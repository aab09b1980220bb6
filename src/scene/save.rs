//! Saving a scene file so that no failure loses the one already there.
//!
//! [`PhongScene::save`] writes the new file under a temporary name in the
//! same folder, flushes it to the disk, and only then renames it over the
//! old one (a rename within one folder replaces the name in one step on
//! POSIX systems and on Windows). Whatever goes wrong first — a folder that
//! takes no file, a full disk, a write that fails half-way, the process
//! killed before the rename — the file at the path is still the last one
//! saved, whole; the error names the path and what failed, and the
//! temporary file is removed where the process lives on to do it (a process
//! killed mid-save leaves a `.NAME.*.saving` file beside it, never the
//! file itself).

use std::{
    fs::{self, File, OpenOptions},
    io::{self, BufWriter, Write},
    path::{Path, PathBuf},
    sync::atomic::{AtomicU32, Ordering},
};

use super::PhongScene;

/// Why [`PhongScene::save`] wrote nothing (the file at the path, if any, is
/// as it was).
#[derive(Debug)]
pub enum SceneSaveError {
    /// The scene could not be written as RON.
    Serialize(ron::Error),
    /// The file system refused: what was being done, on which path.
    Io {
        /// The step that failed (`"create"`, `"write"`, `"flush"`, `"rename"`).
        step: &'static str,
        /// The file the step was on.
        path: PathBuf,
        /// What the system said.
        error: io::Error,
    },
}

impl core::fmt::Display for SceneSaveError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Serialize(e) => write!(f, "the scene could not be written as RON: {e}"),
            Self::Io { step, path, error } => {
                write!(f, "could not {step} {}: {error}", path.display())
            }
        }
    }
}

impl std::error::Error for SceneSaveError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Serialize(e) => Some(e),
            Self::Io { error, .. } => Some(error),
        }
    }
}

impl PhongScene {
    /// Writes the scene to `path` as a `.phong.ron` file
    /// ([`to_ron`](Self::to_ron)) without ever leaving a truncated file
    /// there: see [`write_atomically`]. On an error the file at `path`, if
    /// there was one, is the one it was.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), SceneSaveError> {
        let text = self.to_ron().map_err(SceneSaveError::Serialize)?;
        write_atomically(path.as_ref(), text.as_bytes())
    }
}

/// Writes `contents` to `path` so that `path` holds either its old contents
/// or all of the new ones, whatever fails (the module's documentation).
pub fn write_atomically(path: &Path, contents: &[u8]) -> Result<(), SceneSaveError> {
    write_atomically_with(path, |out| out.write_all(contents))
}

/// [`write_atomically`], with the writing done by `write` into the temporary
/// file: what a test puts a failing or stalling writer into. An error from
/// `write` is returned as the `"write"` step's.
pub fn write_atomically_with(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), SceneSaveError> {
    let temporary = temporary_path(path);
    let io = |step, path: &Path| {
        let path = path.to_path_buf();
        move |error| SceneSaveError::Io { step, path, error }
    };
    // `create_new`: never over a file of someone else's.
    let file = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&temporary)
        .map_err(io("create", path))?;
    let written = (|| {
        let mut out = BufWriter::new(file);
        write(&mut out).map_err(io("write", path))?;
        let file = out
            .into_inner()
            .map_err(|e| io("write", path)(e.into_error()))?;
        // On the disk before the name moves (else a crash after the rename
        // can show an empty file under the new name).
        file.sync_all().map_err(io("flush", path))
    })();
    let renamed = written.and_then(|()| fs::rename(&temporary, path).map_err(io("rename", path)));
    if renamed.is_err() {
        fs::remove_file(&temporary).ok();
        return renamed;
    }
    // The rename itself on the disk: the folder's entry. Best effort (not
    // every system lets a folder be opened and synced).
    if let Some(folder) = path.parent() {
        let folder = if folder.as_os_str().is_empty() {
            Path::new(".")
        } else {
            folder
        };
        if let Ok(folder) = File::open(folder) {
            folder.sync_all().ok();
        }
    }
    Ok(())
}

/// `.NAME.PID.N.saving` beside `path`: hidden, this process's, new for
/// each save.
fn temporary_path(path: &Path) -> PathBuf {
    static SAVES: AtomicU32 = AtomicU32::new(0);
    let name = path
        .file_name()
        .map_or_else(|| "scene".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(
        ".{name}.{}.{}.saving",
        std::process::id(),
        SAVES.fetch_add(1, Ordering::Relaxed)
    ))
}
