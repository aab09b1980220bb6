//! A seeded, bounded fuzz test of the scene format: every committed scene
//! file, mutated thousands of times (byte flips, deletions, duplicated lines
//! and fields, numbers replaced by NaN, infinities, -0, 1e39, huge
//! integers), each parsed, validated and, when accepted, spawned and its
//! lights gathered (no GPU). Nothing may panic or take long; a syntax error
//! must carry a line and column inside the file; an accepted scene's lights
//! must come out finite.
//!
//! `BEVY_PHONG_FUZZ_CASES` (per file, default 10 000) and
//! `BEVY_PHONG_FUZZ_SEED` change the run.

use std::{
    panic::{AssertUnwindSafe, catch_unwind},
    time::{Duration, Instant},
};

use bevy::prelude::*;
use bevy_phong::{
    PhongGatheredLights, PhongLightingPlugin,
    scene::{PhongScene, SceneError},
};

/// xorshift64*: small, seeded, the same sequence everywhere (the glTF
/// fuzz's too).
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    pub(crate) fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// A number in `0..n` (`n > 0`).
    pub(crate) fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    /// One of `items`.
    pub(crate) fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// What a number in a file may become.
const HOSTILE_NUMBERS: [&str; 14] = [
    "NaN",
    "inf",
    "-inf",
    "-0",
    "-0.0",
    "1e39",
    "-1e39",
    "1e-45",
    "4294967296",
    "18446744073709551616",
    "99999999999999999999999",
    "-1",
    "0",
    "3e38",
];

/// The byte ranges of the numbers in `text`.
fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let starts = text[i].is_ascii_digit()
            || (text[i] == b'-' && text.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts && (i == 0 || !text[i - 1].is_ascii_alphanumeric() && text[i - 1] != b'_') {
            let start = i;
            i += 1;
            while i < text.len() && (text[i].is_ascii_digit() || b".eE-+".contains(&text[i])) {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

/// One to three random mutations of `original`.
fn mutate(original: &[u8], numbers: &[(usize, usize)], rng: &mut Rng) -> Vec<u8> {
    let mut text = original.to_vec();
    for _ in 0..1 + rng.below(3) {
        if text.is_empty() {
            break;
        }
        match rng.below(5) {
            // Flip one bit of one byte.
            0 => {
                let at = rng.below(text.len());
                text[at] ^= 1 << rng.below(8);
            }
            // Delete up to 20 bytes.
            1 => {
                let at = rng.below(text.len());
                let end = (at + 1 + rng.below(20)).min(text.len());
                text.drain(at..end);
            }
            // Duplicate a line (a field written twice, an object repeated).
            2 => {
                let lines: Vec<usize> = std::iter::once(0)
                    .chain(
                        text.iter()
                            .enumerate()
                            .filter(|(_, b)| **b == b'\n')
                            .map(|(i, _)| i + 1),
                    )
                    .filter(|&i| i < text.len())
                    .collect();
                let start = lines[rng.below(lines.len())];
                let end = text[start..]
                    .iter()
                    .position(|&b| b == b'\n')
                    .map_or(text.len(), |p| start + p + 1);
                let line = text[start..end].to_vec();
                text.splice(start..start, line);
            }
            // A number of the original becomes a hostile one (only while the
            // text still has the original's length, so the span is right).
            3 if text.len() == original.len() && !numbers.is_empty() => {
                let (start, end) = numbers[rng.below(numbers.len())];
                let hostile = HOSTILE_NUMBERS[rng.below(HOSTILE_NUMBERS.len())];
                text.splice(start..end, hostile.bytes());
            }
            // Insert a few random printable characters or brackets.
            _ => {
                let at = rng.below(text.len() + 1);
                const JUNK: &[u8] = b"(){}[],:\"0123456789abcxyz-.e#/ \n";
                let junk: Vec<u8> = (0..1 + rng.below(4))
                    .map(|_| JUNK[rng.below(JUNK.len())])
                    .collect();
                text.splice(at..at, junk);
            }
        }
    }
    text
}

/// The committed scene files.
fn committed_scenes() -> Vec<(String, String)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes");
    let mut scenes: Vec<(String, String)> = std::fs::read_dir(dir)
        .expect("assets/scenes")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.to_string_lossy().ends_with(".phong.ron"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p.file_name().unwrap().to_string_lossy().into_owned(), text)
        })
        .collect();
    scenes.sort();
    assert!(scenes.len() >= 3, "the committed scenes: {scenes:?}");
    scenes
}

fn env_number(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// How one file's mutations came out.
#[derive(Default, Debug)]
struct Tally {
    not_utf8: usize,
    syntax: usize,
    invalid: usize,
    spawned: usize,
    slowest: Duration,
}

#[test]
fn mutated_scene_files_never_panic_hang_or_give_non_finite_lights() {
    let cases = env_number("BEVY_PHONG_FUZZ_CASES", 10_000) as usize;
    let seed = env_number("BEVY_PHONG_FUZZ_SEED", 0x5eed_b0b5_1a7e_f00d);
    let mut app = crate::ecs::app_with(PhongLightingPlugin::default());
    app.init_asset::<Image>()
        .init_asset::<bevy_phong::PhongMaterial>();
    let started = Instant::now();
    let mut total = 0;
    for (name, original) in committed_scenes() {
        let mut rng = Rng(seed ^ name.len() as u64 ^ (original.len() as u64) << 32);
        let spans = numbers(original.as_bytes());
        let lines = original.lines().count() + 1;
        let mut tally = Tally::default();
        for case in 0..cases {
            let bytes = mutate(original.as_bytes(), &spans, &mut rng);
            let Ok(text) = String::from_utf8(bytes) else {
                // The asset loader rejects these before parsing.
                tally.not_utf8 += 1;
                continue;
            };
            let start = Instant::now();
            let outcome = catch_unwind(AssertUnwindSafe(|| match PhongScene::from_ron(&text) {
                Err(SceneError::Syntax { line, column, .. }) => {
                    let text_lines = text.lines().count() + 1;
                    assert!(
                        line >= 1 && column >= 1 && line <= text_lines.max(lines),
                        "case {case}: a syntax error at {line}:{column}"
                    );
                    Outcome::Syntax
                }
                Err(SceneError::Invalid(problems)) => {
                    assert!(!problems.is_empty());
                    Outcome::Invalid
                }
                Ok(scene) => {
                    spawn_and_gather(&mut app, &scene);
                    Outcome::Spawned
                }
            }));
            let took = start.elapsed();
            tally.slowest = tally.slowest.max(took);
            match outcome {
                Ok(Outcome::Syntax) => tally.syntax += 1,
                Ok(Outcome::Invalid) => tally.invalid += 1,
                Ok(Outcome::Spawned) => tally.spawned += 1,
                Err(_) => panic!("{name}, case {case} (seed {seed:#x}) panicked on:\n{text}"),
            }
            assert!(
                took < Duration::from_secs(5),
                "{name}, case {case} (seed {seed:#x}) took {took:?}:\n{text}"
            );
        }
        total += cases;
        println!("fuzz {name}: {cases} mutations: {tally:?}");
        assert!(tally.syntax > 0 && tally.spawned > 0, "{name}: {tally:?}");
    }
    println!(
        "fuzz: {total} mutations in {:.1} s (seed {seed:#x})",
        started.elapsed().as_secs_f64()
    );
}

enum Outcome {
    Syntax,
    Invalid,
    Spawned,
}

/// Spawns `scene`, gathers its lights, checks them, and despawns it.
fn spawn_and_gather(app: &mut App, scene: &PhongScene) {
    let root = app
        .world_mut()
        .spawn((Transform::default(), Visibility::default()))
        .id();
    scene.spawn(app.world_mut(), root);
    scene.settings().insert_into(app.world_mut());
    app.update();
    let gathered = app.world().resource::<PhongGatheredLights>();
    for light in gathered.lights() {
        let finite = light.position.is_finite()
            && light.direction.is_finite()
            && light.ambient.is_finite()
            && light.diffuse.is_finite()
            && light.specular.is_finite()
            && light.attenuation.is_finite()
            && light.spot_exponent.is_finite()
            && light.spot_cos_cutoff.is_finite()
            && !light.range.is_nan();
        assert!(finite, "a gathered light is not finite: {light:?}");
    }
    assert!(gathered.lighting().global_ambient.is_finite());
    app.world_mut().entity_mut(root).despawn();
}
