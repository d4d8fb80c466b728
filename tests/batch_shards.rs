//! A batch split into shards (`batch --shard K/N`) and joined again (`fuzzynav merge`) gives
//! exactly the rows, in the order, of the unsharded run, wall times aside; and `merge` refuses
//! shard sets that are incomplete, repeat a shard or mix batches, naming the file at fault.

use std::path::{Path, PathBuf};
use std::process::Command;

use fuzzynav::batch::jitter::Jitter;
use fuzzynav::batch::output::{write_csv, write_json_lines};
use fuzzynav::batch::runner::{BatchConfig, BatchScenario, collect_scenarios, run_batch};
use fuzzynav::batch::shard::{
    MergeError, OutputFormat, Shard, ShardManifest, WorkList, manifest_path, merge_shards,
    write_manifest,
};
use fuzzynav::nav::{Controllers, Method};

/// 2 scenarios × 2 methods × 4 seeds, with jitter and noise: 16 runs, so 3 shards hold 6, 5
/// and 5 runs and the two methods of one layout often land in different shards.
fn config(shard: Shard) -> BatchConfig {
    BatchConfig {
        methods: vec![Method::Proposed, Method::Baseline],
        seeds: 0..4,
        jitter: Jitter {
            start_m: 0.1,
            target_m: 0.1,
            obstacle_m: 0.05,
            sonar_noise_std_m: Some(0.01),
            max_draws: 10,
        },
        threads: Some(2),
        progress: false,
        reference: true,
        shard,
    }
}

fn scenarios() -> Vec<BatchScenario> {
    collect_scenarios(&[
        PathBuf::from("scenarios/simple_field.ron"),
        PathBuf::from("scenarios/complex_field.ron"),
    ])
    .unwrap()
}

/// A fresh folder under the test target dir.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `config` and writes its CSV and JSON Lines (with manifests when `shard` is given) as
/// `DIR/STEM.csv` and `DIR/STEM.jsonl`.
fn run_and_write(dir: &Path, stem: &str, config: &BatchConfig, shard: Option<Shard>) {
    let scenarios = scenarios();
    let report = run_batch(&scenarios, config, &Controllers::defaults().unwrap()).unwrap();
    assert!(report.errors.is_empty() && report.skipped.is_empty());
    let csv_path = dir.join(format!("{stem}.csv"));
    let json_path = dir.join(format!("{stem}.jsonl"));
    let mut csv = Vec::new();
    write_csv(&report.rows, &mut csv).unwrap();
    std::fs::write(&csv_path, csv).unwrap();
    let mut json = Vec::new();
    write_json_lines(&report.rows, &mut json).unwrap();
    std::fs::write(&json_path, json).unwrap();
    if let Some(shard) = shard {
        let work = WorkList::of(&scenarios, config);
        for (path, format) in [
            (&csv_path, OutputFormat::Csv),
            (&json_path, OutputFormat::JsonLines),
        ] {
            let manifest =
                ShardManifest::new("batch", format, shard, report.rows.len(), work.clone());
            write_manifest(path, &manifest).unwrap();
        }
    }
}

/// CSV rows with the `wall_time_s` cell blanked.
fn csv_without_wall_time(bytes: &[u8]) -> Vec<Vec<String>> {
    let mut reader = csv::Reader::from_reader(bytes);
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let wall = header.iter().position(|c| c == "wall_time_s").unwrap();
    let mut rows = vec![header];
    for record in reader.records() {
        let mut row: Vec<String> = record.unwrap().iter().map(String::from).collect();
        assert!(row[wall].parse::<f64>().unwrap() > 0.0);
        row[wall].clear();
        rows.push(row);
    }
    rows
}

/// JSON Lines objects without their `wall_time_s`.
fn json_without_wall_time(bytes: &[u8]) -> Vec<serde_json::Value> {
    std::str::from_utf8(bytes)
        .unwrap()
        .lines()
        .map(|line| {
            let mut value: serde_json::Value = serde_json::from_str(line).unwrap();
            let removed = value.as_object_mut().unwrap().remove("wall_time_s");
            assert!(removed.is_some_and(|w| w.as_f64().unwrap() > 0.0));
            value
        })
        .collect()
}

fn shard_files(dir: &Path, ext: &str, indices: &[u64]) -> Vec<PathBuf> {
    indices
        .iter()
        .map(|k| dir.join(format!("shard-{k}.{ext}")))
        .collect()
}

#[test]
fn three_merged_shards_equal_one_run_except_wall_time() {
    let dir = scratch("three_merged_shards");
    run_and_write(&dir, "whole", &config(Shard::WHOLE), None);
    let mut sizes = Vec::new();
    // Shards run in reverse order and are given to merge out of order: neither matters.
    for k in [2, 0, 1] {
        let shard = Shard::new(k, 3).unwrap();
        run_and_write(&dir, &format!("shard-{k}"), &config(shard), Some(shard));
        let text = std::fs::read_to_string(dir.join(format!("shard-{k}.jsonl"))).unwrap();
        sizes.push(text.lines().count());
    }
    assert_eq!(sizes, [5, 6, 5], "shards 2, 0, 1 of 16 runs");

    let whole_csv = std::fs::read(dir.join("whole.csv")).unwrap();
    let merged = merge_shards(&shard_files(&dir, "csv", &[1, 2, 0])).unwrap();
    assert_eq!(
        (merged.output, merged.rows, merged.shards),
        (OutputFormat::Csv, 16, 3)
    );
    assert_eq!(merged.work_runs, 16);
    let whole_rows = csv_without_wall_time(&whole_csv);
    assert_eq!(whole_rows.len(), 1 + 16);
    assert_eq!(csv_without_wall_time(&merged.bytes), whole_rows);

    let whole_json = std::fs::read(dir.join("whole.jsonl")).unwrap();
    let merged = merge_shards(&shard_files(&dir, "jsonl", &[0, 2, 1])).unwrap();
    assert_eq!(merged.output, OutputFormat::JsonLines);
    assert_eq!(
        json_without_wall_time(&merged.bytes),
        json_without_wall_time(&whole_json)
    );
    // Line for line, the merged file differs from the unsharded one only in wall times.
    let strip = |text: &[u8]| -> Vec<String> {
        std::str::from_utf8(text)
            .unwrap()
            .lines()
            .map(|l| {
                let start = l.find("\"wall_time_s\":").unwrap();
                let end = start + l[start..].find(',').unwrap();
                format!("{}{}", &l[..start], &l[end..])
            })
            .collect()
    };
    assert_eq!(strip(&merged.bytes), strip(&whole_json));
}

#[test]
fn merge_refuses_incomplete_repeated_and_mixed_shard_sets() {
    let dir = scratch("merge_refuses");
    for k in 0..3 {
        let shard = Shard::new(k, 3).unwrap();
        run_and_write(&dir, &format!("shard-{k}"), &config(shard), Some(shard));
    }
    let message = |inputs: Vec<PathBuf>| merge_shards(&inputs).unwrap_err().to_string();

    let missing = message(shard_files(&dir, "csv", &[0, 2]));
    assert!(missing.contains("missing shards 1 of 3"), "{missing}");

    let mut repeated = shard_files(&dir, "csv", &[0, 1, 2]);
    repeated.push(repeated[1].clone());
    let repeated = message(repeated);
    assert!(repeated.contains("shard 1/3 given twice"), "{repeated}");

    let mut mixed_formats = shard_files(&dir, "csv", &[0, 1]);
    mixed_formats.extend(shard_files(&dir, "jsonl", &[2]));
    let mixed_formats = message(mixed_formats);
    assert!(mixed_formats.contains("output formats"), "{mixed_formats}");

    // A shard of a batch with other seeds (and so another work list).
    let other = dir.join("other");
    std::fs::create_dir_all(&other).unwrap();
    let shard = Shard::new(1, 3).unwrap();
    let mut other_config = config(shard);
    other_config.seeds = 0..5;
    run_and_write(&other, "shard-1", &other_config, Some(shard));
    let mut mixed = shard_files(&dir, "csv", &[0, 2]);
    mixed.push(other.join("shard-1.csv"));
    let mixed = message(mixed);
    assert!(
        mixed.contains("different batches") && mixed.contains("seeds"),
        "{mixed}"
    );

    // Other jitter: the same work list shape, different rows.
    let mut jittered = config(shard);
    jittered.jitter.start_m = 0.2;
    run_and_write(&other, "shard-1", &jittered, Some(shard));
    let mut mixed = shard_files(&dir, "csv", &[0, 2]);
    mixed.push(other.join("shard-1.csv"));
    let mixed = message(mixed);
    assert!(mixed.contains("jitter"), "{mixed}");

    // A file without its manifest.
    let lone = other.join("lone.csv");
    std::fs::copy(dir.join("shard-0.csv"), &lone).unwrap();
    let lone = message(vec![lone]);
    assert!(
        lone.contains("lone.csv") && lone.contains("no manifest"),
        "{lone}"
    );

    // A truncated shard: its manifest counts more rows than the file holds.
    let csv = std::fs::read_to_string(dir.join("shard-2.csv")).unwrap();
    let cut: Vec<&str> = csv.lines().collect();
    std::fs::write(
        dir.join("shard-2.csv"),
        cut[..cut.len() - 1].join("\n") + "\n",
    )
    .unwrap();
    let truncated = message(shard_files(&dir, "csv", &[0, 1, 2]));
    assert!(
        truncated.contains("shard-2.csv") && truncated.contains("4 rows, its manifest says 5"),
        "{truncated}"
    );

    // A row moved to the wrong shard's file.
    let mut moved = cut.clone();
    let first_of_shard_0 = std::fs::read_to_string(dir.join("shard-0.csv")).unwrap();
    let row = first_of_shard_0.lines().nth(1).unwrap().to_string();
    moved.push(&row);
    std::fs::write(dir.join("shard-2.csv"), moved.join("\n") + "\n").unwrap();
    let wrong = message(shard_files(&dir, "csv", &[0, 1, 2]));
    assert!(
        wrong.contains("shard-2.csv") && wrong.contains("belongs to shard 0/3, not 2/3"),
        "{wrong}"
    );

    // A broken manifest names its field.
    std::fs::write(
        manifest_path(&dir.join("shard-1.csv")),
        r#"{"format": "fuzzynav-shard", "version": 1, "shard": 3}"#,
    )
    .unwrap();
    let broken = merge_shards(&shard_files(&dir, "csv", &[0, 1, 2])).unwrap_err();
    assert!(matches!(broken, MergeError::BadManifest { .. }), "{broken}");
    assert!(
        broken.to_string().contains("shard-1.csv.shard.json"),
        "{broken}"
    );
}

/// The Slurm recipe of docs/batch.md end to end: `scripts/slurm/batch-array.sbatch` run by
/// bash once per array task (SLURM_ARRAY_TASK_ID 0..3, SLURM_ARRAY_TASK_COUNT 3, as Slurm sets
/// them), then `scripts/slurm/merge.sbatch`; the merged files hold the unsharded batch's rows.
#[test]
fn slurm_array_recipe_merges_into_the_unsharded_files() {
    let dir = scratch("slurm_recipe");
    let exe = env!("CARGO_BIN_EXE_fuzzynav");
    let shards = dir.join("shards");
    let script = |name: &str, task: Option<u64>| {
        let mut command = Command::new("bash");
        command
            .arg(format!("scripts/slurm/{name}"))
            .env("FUZZYNAV", exe)
            .env(
                "SCENARIOS",
                "scenarios/simple_field.ron scenarios/deep_u_trap.ron",
            )
            .env("SEEDS", "0..2")
            .env("OUT", &shards)
            .env("MERGED", &dir)
            .env("SLURM_CPUS_PER_TASK", "1")
            .env("SLURM_ARRAY_TASK_COUNT", "3");
        if let Some(task) = task {
            command.env("SLURM_ARRAY_TASK_ID", task.to_string());
        }
        command.output().unwrap()
    };
    for task in 0..3 {
        let output = script("batch-array.sbatch", Some(task));
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        assert!(manifest_path(&shards.join(format!("batch-{task}.csv"))).exists());
    }
    let output = script("merge.sbatch", None);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );

    // The same batch unsharded, with the script's settings.
    let whole = Command::new(exe)
        .args([
            "batch",
            "scenarios/simple_field.ron",
            "scenarios/deep_u_trap.ron",
            "--methods",
            "proposed,baseline",
            "--seeds",
            "0..2",
            "--sonar-noise",
            "0.01",
            "--start-jitter",
            "0.1",
            "--target-jitter",
            "0.1",
            "--obstacle-jitter",
            "0.05",
            "--threads",
            "2",
            "--no-progress",
        ])
        .arg("--csv")
        .arg(dir.join("whole.csv"))
        .arg("--json")
        .arg(dir.join("whole.jsonl"))
        .output()
        .unwrap();
    assert!(
        whole.status.success(),
        "{}",
        String::from_utf8_lossy(&whole.stderr)
    );
    let read = |name: &str| std::fs::read(dir.join(name)).unwrap();
    let merged_csv = csv_without_wall_time(&read("batch.csv"));
    assert_eq!(merged_csv.len(), 1 + 2 * 2 * 2);
    assert_eq!(merged_csv, csv_without_wall_time(&read("whole.csv")));
    assert_eq!(
        json_without_wall_time(&read("batch.jsonl")),
        json_without_wall_time(&read("whole.jsonl"))
    );

    // With one task's files gone, the merge job fails and names the missing shard.
    std::fs::remove_file(shards.join("batch-1.csv")).unwrap();
    let output = script("merge.sbatch", None);
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("missing shards 1 of 3"), "{stderr}");
    // A task started without the array variables says which one is unset.
    let output = script("batch-array.sbatch", None);
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("SLURM_ARRAY_TASK_ID"), "{stderr}");
}
