//! A user's own controller on the command line: exported as `.fis`, edited, and batched with
//! `--motion`; named by a scenario file; and the commands that need no checkout working from
//! an empty folder.

use crate::common::{QUICK_BENCH, temp_dir};

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn fuzzynav() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fuzzynav"))
}

fn succeed(command: &mut Command) -> Output {
    let output = command.output().expect("the binary starts");
    assert!(
        output.status.success(),
        "{command:?} failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

/// The motion controller exported as `.fis`, with the top of the left wheel's `PB` term moved
/// from 7.5 to 7 rad/s: one term changed, the rest as built in. `PB` is the term every run
/// drives on in open space (a term the rules seldom fire, such as `NM`, may leave a run as
/// it was).
fn edited_motion_fis(dir: &Path) -> PathBuf {
    let path = dir.join("motion.fis");
    succeed(
        fuzzynav()
            .args(["fis", "export", "--controller", "motion", "-o"])
            .arg(&path),
    );
    let text = std::fs::read_to_string(&path).expect("exported");
    let original = "MF5='PB':'trimf',[5 7.5 10]";
    assert_eq!(
        text.matches(original).count(),
        2,
        "the export names PB alike for both wheels:\n{text}"
    );
    // Only the first output's term (omega_left).
    let edited = text.replacen(original, "MF5='PB':'trimf',[5 7 10]", 1);
    std::fs::write(&path, edited).expect("written");
    path
}

/// The CSV rows of a batch without the wall-time column (the one thing that may differ).
fn batch_rows(dir: &Path, name: &str, extra: &[&std::ffi::OsStr]) -> Vec<String> {
    let csv = dir.join(format!("{name}.csv"));
    let mut command = fuzzynav();
    command
        .args([
            "batch",
            "simple_field",
            "deep_u_trap",
            "--methods",
            "proposed",
            "--seeds",
            "0..2",
            "--sonar-noise",
            "0.02",
            "--no-progress",
            "--no-reference",
            "--csv",
        ])
        .arg(&csv)
        .args(extra)
        .current_dir(dir);
    succeed(&mut command);
    let text = std::fs::read_to_string(&csv).expect("the CSV");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let wall = header
        .iter()
        .position(|c| *c == "wall_time_s")
        .expect("a wall_time_s column");
    lines
        .map(|line| {
            let mut cells: Vec<&str> = line.split(',').collect();
            cells.remove(wall);
            cells.join(",")
        })
        .collect()
}

#[test]
fn an_edited_fis_controller_batches_like_its_fll_form_and_unlike_the_default() {
    let dir = temp_dir("controller-round-trip");
    let fis = edited_motion_fis(&dir);
    let fll = dir.join("motion.fll");
    succeed(
        fuzzynav()
            .args(["fis", "export", "--input"])
            .arg(&fis)
            .arg("-o")
            .arg(&fll),
    );
    let default = batch_rows(&dir, "default", &[]);
    let with_fis = batch_rows(&dir, "fis", &["--motion".as_ref(), fis.as_os_str()]);
    let with_fll = batch_rows(&dir, "fll", &["--motion".as_ref(), fll.as_os_str()]);
    assert_eq!(default.len(), 4, "2 scenarios x 2 seeds");
    assert_eq!(with_fis, with_fll, "the same controller in either format");
    for (a, b) in default.iter().zip(&with_fis) {
        assert_ne!(a, b, "the edited term changes every run");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `run --json` of `scenario` with `extra` flags, as the JSON object.
fn run_json(dir: &Path, scenario: &Path, extra: &[&std::ffi::OsStr]) -> serde_json::Value {
    let output = succeed(
        fuzzynav()
            .arg("run")
            .arg(scenario)
            .args(["--json", "--no-progress"])
            .args(extra)
            .current_dir(dir),
    );
    serde_json::from_slice(&output.stdout).expect("JSON")
}

#[test]
fn a_scenario_that_names_its_controller_runs_with_it() {
    let dir = temp_dir("scenario-controller");
    let controllers = dir.join("controllers");
    std::fs::create_dir_all(&controllers).expect("folder");
    let fis = edited_motion_fis(&controllers);
    let plain = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/u_trap.ron");
    let text = std::fs::read_to_string(&plain).expect("u_trap");
    let named = dir.join("tuned_u_trap.ron");
    std::fs::write(
        &named,
        text.replacen(
            "seed:",
            "controllers: (motion: \"controllers/motion.fis\"),\n    seed:",
            1,
        ),
    )
    .expect("written");
    // From another folder: the path is relative to the scenario file.
    let elsewhere = temp_dir("scenario-controller-cwd");
    let by_scenario = run_json(&elsewhere, &named, &[]);
    let by_flag = run_json(&elsewhere, &plain, &["--motion".as_ref(), fis.as_os_str()]);
    let built_in = run_json(&elsewhere, &plain, &[]);
    for key in ["course_length_m", "steps", "outcome"] {
        assert_eq!(by_scenario[key], by_flag[key], "{key}");
    }
    assert_ne!(by_scenario["course_length_m"], built_in["course_length_m"]);
    // The command line's file wins over the scenario's: the built-in motion controller,
    // exported, gives the built-in run back.
    let stock = dir.join("stock.fll");
    succeed(
        fuzzynav()
            .args(["fis", "export", "--controller", "motion", "-o"])
            .arg(&stock),
    );
    let overridden = run_json(
        &elsewhere,
        &named,
        &["--motion".as_ref(), stock.as_os_str()],
    );
    assert_eq!(overridden["course_length_m"], built_in["course_length_m"]);

    // A misspelt variable: the file, the line and the name it should have.
    let broken = controllers.join("motion.fis");
    let text = std::fs::read_to_string(&broken).expect("fis");
    std::fs::write(&broken, text.replacen("Name='d_front'", "Name='d_frnt'", 1)).expect("write");
    let output = fuzzynav()
        .arg("run")
        .arg(&named)
        .current_dir(&elsewhere)
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    let line = text
        .lines()
        .position(|l| l == "Name='d_front'")
        .expect("declared")
        + 1;
    assert!(
        stderr.contains(&format!("controllers/motion.fis:{line}:"))
            && stderr.contains("'d_front'")
            && stderr.contains("'d_frnt'"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&elsewhere);
}

#[test]
fn compare_and_run_need_no_checkout() {
    let empty = temp_dir("empty-folder");
    let output = succeed(fuzzynav().arg("compare").current_dir(&empty));
    let table = String::from_utf8_lossy(&output.stdout);
    for name in [
        "simple field",
        "deep U trap",
        "complex field",
        "complex field with a deep trap",
    ] {
        assert!(table.contains(name), "{name} missing from\n{table}");
    }
    assert!(table.matches("reached").count() >= 4, "{table}");
    let run = run_json(&empty, Path::new("deep_u_trap"), &[]);
    assert_eq!(run["outcome"], "reached");
    let listed = succeed(fuzzynav().arg("scenarios").current_dir(&empty));
    assert!(String::from_utf8_lossy(&listed.stdout).contains("deep_u_trap"));
    // Nothing was written to the folder it ran in.
    assert_eq!(std::fs::read_dir(&empty).expect("dir").count(), 0);
    let _ = std::fs::remove_dir_all(&empty);
}

/// docs/controllers.md lists each controller's variables as the navigators bind them: same
/// names, order, roles, units and ranges, so the page cannot drift from the code.
#[test]
fn the_controllers_page_lists_every_variable_the_navigators_bind() {
    use fuzzynav::nav::ControllerKind;
    use fuzzynav::nav::controller_files::contract;
    let page = include_str!("../docs/controllers.md");
    let number = |x: f64| {
        if x.fract() == 0.0 {
            format!("{x:.0}")
        } else {
            format!("{x}")
        }
    };
    for kind in ControllerKind::ALL {
        let heading = format!("### `{}`\n", kind.name());
        let (_, section) = page
            .split_once(&heading)
            .unwrap_or_else(|| panic!("no section {heading:?}"));
        let rows: Vec<Vec<String>> = section
            .lines()
            .skip_while(|l| !l.starts_with('|'))
            .take_while(|l| l.starts_with('|'))
            .skip(2)
            .map(|l| {
                l.trim_matches('|')
                    .split('|')
                    .map(|c| c.trim().to_owned())
                    .collect()
            })
            .collect();
        let (inputs, outputs) = contract(kind);
        let expected: Vec<Vec<String>> = inputs
            .iter()
            .map(|v| ("input", v))
            .chain(outputs.iter().map(|v| ("output", v)))
            .map(|(role, v)| {
                vec![
                    format!("`{}`", v.name),
                    role.to_owned(),
                    v.unit.to_owned(),
                    format!("{} to {}", number(v.range.0), number(v.range.1)),
                    v.meaning.to_owned(),
                ]
            })
            .collect();
        assert_eq!(rows, expected, "docs/controllers.md, {}", kind.name());
    }
}

#[test]
fn bench_measures_with_the_controllers_it_is_given() {
    let dir = temp_dir("bench-controllers");
    let fis = edited_motion_fis(&dir);
    let output = succeed(fuzzynav().args(QUICK_BENCH).arg("--motion").arg(&fis));
    let stdout = String::from_utf8_lossy(&output.stdout);
    let line = stdout
        .lines()
        .find(|line| line.starts_with("controllers:"))
        .unwrap_or_else(|| panic!("no controllers line in:\n{stdout}"));
    assert!(line.contains(&*fis.to_string_lossy()), "{line}");
    assert!(line.contains("behaviour built-in"), "{line}");
    assert!(stdout.contains("step, proposed"), "{stdout}");
    // A broken file stops the bench before it measures anything, and the error names it.
    let broken = dir.join("broken.fll");
    std::fs::write(&broken, "Engine: broken\nInputVariable obstacle\n").expect("written");
    let output = fuzzynav()
        .args(QUICK_BENCH)
        .arg("--behaviour")
        .arg(&broken)
        .output()
        .expect("the binary starts");
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("broken.fll"), "{stderr}");
    assert!(!String::from_utf8_lossy(&output.stdout).contains("step, proposed"));
}
