//! How the `fuzzynav` binary behaves as a command-line tool: a closed pipe ends it quietly,
//! it writes only the files asked for, and an absurd time limit is refused with the file and
//! field named.

use crate::common::{QUICK_BENCH, temp_dir};

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn fuzzynav() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fuzzynav"))
}

fn scenario(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name)
}

/// Every file below `dir`, relative to it, sorted.
fn files_in(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).expect("readable") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                stack.push(path);
            } else {
                let relative = path.strip_prefix(dir).expect("below dir");
                out.push(relative.display().to_string());
            }
        }
    }
    out.sort();
    out
}

/// Runs `args` with standard output a pipe whose reading end is closed at once, as
/// `| head -0` would: the command writes into a closed pipe.
fn run_into_closed_pipe(args: &[&str]) -> std::process::Output {
    let mut child = fuzzynav()
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    drop(child.stdout.take());
    child.wait_with_output().expect("it ends")
}

#[test]
fn a_closed_pipe_ends_the_command_quietly() {
    let file = scenario("simple_field.ron");
    let file = file.to_str().expect("UTF-8 path");
    for args in [
        vec!["run", file, "--json"],
        vec!["run", file],
        vec!["compare", file, "--csv"],
        vec!["compare", file, "--json"],
        vec!["fis", "export", "--controller", "motion"],
        QUICK_BENCH.to_vec(),
        vec![
            "batch",
            file,
            "--methods",
            "proposed",
            "--seeds",
            "0",
            "--no-reference",
            "--no-progress",
            "--csv",
            "/dev/null",
        ],
    ] {
        let output = run_into_closed_pipe(&args);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(
            output.status.success(),
            "{args:?}: {:?}, stderr: {stderr}",
            output.status
        );
        assert!(stderr.is_empty(), "{args:?} wrote to stderr: {stderr}");
    }
}

#[test]
fn an_open_pipe_still_gets_the_whole_output() {
    let output = fuzzynav()
        .args([
            "run",
            scenario("simple_field.ron").to_str().unwrap(),
            "--json",
        ])
        .output()
        .expect("runs");
    assert!(output.status.success());
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).expect("one JSON object");
    assert_eq!(json["outcome"], "reached");
}

#[test]
fn batch_writes_only_the_files_asked_for() {
    let file = scenario("simple_field.ron");
    let common = [
        "batch",
        file.to_str().unwrap(),
        "--methods",
        "proposed",
        "--seeds",
        "0",
        "--no-reference",
        "--no-progress",
        "--threads",
        "1",
    ];
    for (extra, expected) in [
        (vec!["--csv", "rows.csv"], vec!["rows.csv"]),
        (vec!["--json", "rows.jsonl"], vec!["rows.jsonl"]),
        (vec![], vec!["out/batch.csv", "out/batch.jsonl"]),
    ] {
        let dir = temp_dir("batch-outputs");
        let output = fuzzynav()
            .args(common)
            .args(&extra)
            .current_dir(&dir)
            .output()
            .expect("runs");
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        assert_eq!(files_in(&dir), expected, "with {extra:?}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn import_map_writes_only_the_scenario() {
    let dir = temp_dir("import-outputs");
    // A 4 m square room at 0.1 m per pixel, as a bare PGM.
    let side = 40usize;
    let mut pgm = format!("P5\n{side} {side}\n255\n").into_bytes();
    for y in 0..side {
        for x in 0..side {
            let wall = x == 0 || y == 0 || x == side - 1 || y == side - 1;
            pgm.push(if wall { 0 } else { 254 });
        }
    }
    std::fs::write(dir.join("room.pgm"), pgm).unwrap();
    let output = fuzzynav()
        .args([
            "import-map",
            "room.pgm",
            "--resolution",
            "0.1",
            "--start",
            "1,1,45",
            "--target",
            "3,3",
            "-o",
            "room.ron",
        ])
        .current_dir(&dir)
        .output()
        .expect("runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_eq!(files_in(&dir), vec!["room.pgm", "room.ron"]);
    let run = fuzzynav()
        .args(["run", "room.ron", "--json"])
        .current_dir(&dir)
        .output()
        .expect("runs");
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).expect("JSON");
    assert_eq!(json["outcome"], "reached");
    assert_eq!(
        files_in(&dir),
        vec!["room.pgm", "room.ron"],
        "run wrote nothing"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_absurd_time_limit_is_refused_naming_the_file_and_field() {
    let dir = temp_dir("max-time");
    let text = std::fs::read_to_string(scenario("deep_u_trap.ron")).unwrap();
    let text = text.replace("max_time_s: 120.0", "max_time_s: 1e12");
    let path = dir.join("forever.ron");
    std::fs::write(&path, text).unwrap();
    let started = std::time::Instant::now();
    let output = fuzzynav()
        .args(["run", path.to_str().unwrap(), "--method", "baseline"])
        .output()
        .expect("runs");
    assert!(started.elapsed().as_secs() < 30, "refused at once");
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    // file:line:column: field: message
    assert!(stderr.contains("forever.ron:14:"), "{stderr}");
    assert!(
        stderr.contains("max_time_s: must be at most 3600 s"),
        "{stderr}"
    );
    assert!(output.stdout.is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}
