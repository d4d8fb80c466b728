//! What the integration tests share: a fresh temporary folder, the image snapshot metric, and
//! (with the window) the kittest setup. Test helpers live here, not in the shipped library.

#![allow(dead_code)]

pub mod snapshot;
#[cfg(feature = "window")]
pub mod window;

/// `fuzzynav bench` at its quickest: one scene of 50 obstacles, 0.02 s a measurement, no
/// scaling and no scenario throughput. For tests of how the command behaves, not its figures.
pub const QUICK_BENCH: [&str; 7] = [
    "bench",
    "--seconds",
    "0.02",
    "--obstacles",
    "50",
    "--no-scaling",
    "--no-scenarios",
];

/// An empty folder of its own for one test, `fuzzynav-NAME-PID` under the system's temporary
/// folder (emptied first if a run before left it behind).
pub fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("fuzzynav-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}
