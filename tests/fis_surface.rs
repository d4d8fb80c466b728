//! `fuzzynav fis surface` end to end: a PNG of the requested size, a CSV with one row per
//! sample and the variables' names in its header, and clear refusals of unknown names.

use std::process::Command;

fn fuzzynav() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fuzzynav"))
}

fn motion_fll(dir: &std::path::Path) -> std::path::PathBuf {
    let path = dir.join("motion.fll");
    std::fs::write(&path, fuzzynav::nav::ControllerKind::Motion.default_fll()).unwrap();
    path
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("fuzzynav-surface-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_surface_is_written_as_png_and_csv() {
    let dir = scratch("ok");
    let fll = motion_fll(&dir);
    let png = dir.join("surface.png");
    let status = fuzzynav()
        .args(["fis", "surface"])
        .arg(&fll)
        .args(["--x", "phi_it_deg", "--y", "d_front", "--z", "omega_right"])
        .args(["--at", "behaviour=0.3", "--image", "640x480", "-o"])
        .arg(&png)
        .status()
        .unwrap();
    assert!(status.success());
    let image = image::open(&png).expect("a PNG").to_rgb8();
    assert_eq!(image.dimensions(), (640, 480));

    let csv = dir.join("surface.csv");
    let status = fuzzynav()
        .args(["fis", "surface"])
        .arg(&fll)
        .args(["--x", "phi_it_deg", "--y", "d_front", "--size", "7x5", "-o"])
        .arg(&csv)
        .status()
        .unwrap();
    assert!(status.success());
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "phi_it_deg,d_front,omega_left");
    assert_eq!(lines.len(), 1 + 7 * 5);
    // Both ends of each range are sampled.
    assert!(lines[1].starts_with("-180,0,"), "{}", lines[1]);
    assert!(lines[35].starts_with("180,3,"), "{}", lines[35]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn unknown_names_and_formats_are_refused_with_what_exists() {
    let dir = scratch("bad");
    let fll = motion_fll(&dir);
    let output = fuzzynav()
        .args(["fis", "surface"])
        .arg(&fll)
        .args(["--x", "phi", "--y", "d_front", "-o"])
        .arg(dir.join("s.png"))
        .output()
        .unwrap();
    assert!(!output.status.success());
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(
        err.contains("no input 'phi'") && err.contains("phi_it_deg"),
        "{err}"
    );
    let output = fuzzynav()
        .args(["fis", "surface"])
        .arg(&fll)
        .args(["--x", "phi_it_deg", "--y", "d_front", "-o"])
        .arg(dir.join("s.jpg"))
        .output()
        .unwrap();
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains(".png or .csv"));
    std::fs::remove_dir_all(&dir).ok();
}
