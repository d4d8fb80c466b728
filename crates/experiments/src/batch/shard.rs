//! Splitting one batch across machines and joining the pieces again.
//!
//! The **work list** of a batch is every run in the order of its rows: scenario, then method,
//! then seed, so run (s, m, seed) sits at position `(s · M + m) · S + (seed − first seed)` for M
//! methods and S seeds. Shard `K/N` (0 ≤ K < N) runs the positions `p` with `p mod N = K`:
//! every shard gets the same number of runs, give or take one, and a share of every scenario
//! and method, so the shards take about the same time. Which runs a shard holds depends only on
//! the work list and `K/N`, never on threads or machines, and every run is the same run as in
//! the unsharded batch (its layout is a function of the scenario and the seed), so the shards'
//! rows, put back in work-list order, are exactly the unsharded batch's rows.
//!
//! A sharded `batch` (or `suite`) writes a [`ShardManifest`] beside each output file
//! (`FILE.shard.json`): the shard, the row count and the work list (scenario labels and
//! digests, methods, seeds, jitter, reference). [`merge_shards`] reads the shards' files and
//! manifests, refuses a set that is incomplete, repeats a shard or mixes batches, and returns
//! the rows in the order of the unsharded run. The output files themselves are unchanged, so
//! every reader of a batch CSV or JSON Lines file reads a shard's file too.

use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::jitter::Jitter;
use super::runner::{BatchConfig, BatchScenario};
use fuzzynav_nav::Method;

/// One slice of a batch: the runs at work-list positions `p` with `p mod count = index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Shard {
    /// K, from 0 (like `SLURM_ARRAY_TASK_ID` with `--array=0-…` and `JOB_COMPLETION_INDEX`).
    pub index: u64,
    /// N, the number of shards (at least 1).
    pub count: u64,
}

/// Why a shard specification was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("shard '{text}': {reason}")]
pub struct ShardError {
    /// What was given.
    pub text: String,
    /// What is wrong with it.
    pub reason: String,
}

impl Shard {
    /// The whole batch: one shard of one.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` of `count`; refuses `count = 0` and `index ≥ count`.
    pub fn new(index: u64, count: u64) -> Result<Self, ShardError> {
        let text = format!("{index}/{count}");
        if count == 0 {
            return Err(ShardError {
                text,
                reason: "the shard count N must be at least 1".into(),
            });
        }
        if index >= count {
            return Err(ShardError {
                text,
                reason: format!(
                    "the shard index K must be in 0..{count} (shards count from 0, as \
                     JOB_COMPLETION_INDEX and SLURM_ARRAY_TASK_ID with --array=0-{})",
                    count - 1
                ),
            });
        }
        Ok(Self { index, count })
    }

    /// Whether the run at work-list `position` belongs to this shard.
    pub fn contains(&self, position: u64) -> bool {
        position % self.count == self.index
    }
}

impl Default for Shard {
    /// The whole batch.
    fn default() -> Self {
        Self::WHOLE
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = ShardError;

    /// Parses `K/N`, e.g. `0/8` (what `--shard "$SLURM_ARRAY_TASK_ID/8"` expands to).
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let error = |reason: String| ShardError {
            text: text.to_string(),
            reason,
        };
        let (index, count) = text
            .split_once('/')
            .ok_or_else(|| error("expected K/N, e.g. 0/8 for the first of 8 shards".into()))?;
        let number = |part: &str, what: &str| {
            let part = part.trim();
            if part.is_empty() {
                return Err(error(format!(
                    "the shard {what} is empty (an unset variable such as \
                     SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT or JOB_COMPLETION_INDEX?)"
                )));
            }
            part.parse::<u64>()
                .map_err(|e| error(format!("the shard {what} '{part}' is not a number: {e}")))
        };
        let index = number(index, "index K")?;
        let count = number(count, "count N")?;
        Shard::new(index, count).map_err(|e| error(e.reason))
    }
}

/// A scenario of the work list: its label (the `scenario` column) and a digest of its
/// definition, so shards of batches over differently edited files are told apart.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct WorkScenario {
    /// The `scenario` column of its rows.
    pub label: String,
    /// FNV-1a (64 bits, hex) of the scenario's RON text (and of its controllers' FLL when
    /// they are not the batch's own).
    pub(crate) digest: String,
}

/// What a batch runs, in the order of its rows: enough to place any row at its work-list
/// position and to tell whether two shards belong to the same batch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorkList {
    /// Scenarios in row order.
    pub scenarios: Vec<WorkScenario>,
    /// Methods in row order.
    pub methods: Vec<Method>,
    /// Run seeds (half-open).
    pub seeds: std::ops::Range<u64>,
    /// The per-run randomisation (it changes every row).
    pub jitter: Jitter,
    /// Whether the shortest-path reference was computed.
    pub reference: bool,
}

impl WorkList {
    /// The work list of `scenarios` run with `config` (its shard and threads play no part).
    pub fn of(scenarios: &[BatchScenario], config: &BatchConfig) -> Self {
        Self {
            scenarios: scenarios
                .iter()
                .map(|s| {
                    // Runs with other controllers are other work: their FLL joins the digest.
                    let mut text = s.scenario.to_ron_string();
                    if let Some(controllers) = &s.controllers {
                        for kind in fuzzynav_nav::ControllerKind::ALL {
                            text.push_str(&controllers.get(kind).to_fll());
                        }
                    }
                    WorkScenario {
                        label: s.label.clone(),
                        digest: format!("{:016x}", fnv1a(text.as_bytes())),
                    }
                })
                .collect(),
            methods: config.methods.clone(),
            seeds: config.seeds.clone(),
            jitter: config.jitter,
            reference: config.reference,
        }
    }

    /// Runs in the whole batch (skipped layouts included).
    pub fn len(&self) -> u64 {
        self.scenarios.len() as u64 * self.methods.len() as u64 * self.seed_count()
    }

    /// Whether the batch has no runs at all.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn seed_count(&self) -> u64 {
        self.seeds.end.saturating_sub(self.seeds.start)
    }

    /// The work-list position of run (scenario index, method index, seed); the seed must be in
    /// range.
    pub fn position(&self, scenario: usize, method: usize, seed: u64) -> u64 {
        (scenario as u64 * self.methods.len() as u64 + method as u64) * self.seed_count()
            + (seed - self.seeds.start)
    }

    /// A lookup from (label, method, seed) to the position, `None` for a run not in the list.
    fn locator(&self) -> impl Fn(&str, Method, u64) -> Option<u64> + '_ {
        let scenarios: HashMap<&str, usize> = self
            .scenarios
            .iter()
            .enumerate()
            .map(|(i, s)| (s.label.as_str(), i))
            .collect();
        move |label, method, seed| {
            let scenario = *scenarios.get(label)?;
            let method = self.methods.iter().position(|m| *m == method)?;
            self.seeds
                .contains(&seed)
                .then(|| self.position(scenario, method, seed))
        }
    }
}

/// FNV-1a, 64 bits: a digest that is the same on every platform and Rust version.
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &byte in bytes {
        hash ^= u64::from(byte);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

/// The kind of file a manifest describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OutputFormat {
    /// CSV with a header row (`batch --csv`, `suite --csv`).
    Csv,
    /// One JSON object per line (`batch --json`).
    JsonLines,
}

impl fmt::Display for OutputFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            OutputFormat::Csv => "CSV",
            OutputFormat::JsonLines => "JSON Lines",
        })
    }
}

/// The `format` field of every manifest.
pub(crate) const MANIFEST_FORMAT: &str = "fuzzynav-shard";
/// The manifest layout version this build writes and reads.
pub(crate) const MANIFEST_VERSION: u32 = 1;

/// What `merge` needs to know about one shard's output file, written beside it as
/// `FILE.shard.json` so the file itself stays a plain batch file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardManifest {
    /// Always [`MANIFEST_FORMAT`]: marks the file as ours.
    pub format: String,
    /// [`MANIFEST_VERSION`] of the writer.
    pub version: u32,
    /// The fuzzynav version that ran the shard (the controllers and methods are built in).
    pub fuzzynav: String,
    /// `batch` or `suite`: the command that wrote the file.
    pub command: String,
    /// CSV or JSON Lines.
    pub output: OutputFormat,
    /// Which shard the file holds.
    pub shard: Shard,
    /// Rows (runs) in the file, so a truncated file is caught.
    pub rows: u64,
    /// The whole batch's work list.
    pub work: WorkList,
}

impl ShardManifest {
    /// The manifest of a shard's output file written by `command` with `rows` rows.
    pub fn new(
        command: &str,
        output: OutputFormat,
        shard: Shard,
        rows: usize,
        work: WorkList,
    ) -> Self {
        Self {
            format: MANIFEST_FORMAT.to_string(),
            version: MANIFEST_VERSION,
            fuzzynav: env!("CARGO_PKG_VERSION").to_string(),
            command: command.to_string(),
            output,
            shard,
            rows: rows as u64,
            work,
        }
    }

    /// The manifest as pretty JSON (what [`write_manifest`] writes).
    pub(crate) fn to_json(&self) -> String {
        // Plain data with string keys: serialising it cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default() + "\n"
    }
}

/// Where the manifest of `output` lives: `output` with `.shard.json` appended.
pub fn manifest_path(output: &Path) -> PathBuf {
    let mut name = output.as_os_str().to_owned();
    name.push(".shard.json");
    PathBuf::from(name)
}

/// Writes the manifest of `output` beside it, atomically.
pub fn write_manifest(output: &Path, manifest: &ShardManifest) -> Result<(), MergeError> {
    let path = manifest_path(output);
    fuzzynav_files::write_atomically(&path, manifest.to_json().as_bytes())
        .map_err(|source| MergeError::Write { path, source })
}

/// Why shards could not be merged. Every variant names the file at fault.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// Nothing to merge.
    #[error("no shard files given")]
    NoInputs,
    /// A file or its manifest could not be read.
    #[error("{}", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A shard file has no manifest beside it.
    #[error(
        "{}: no manifest {} beside it; only the files of `batch --shard K/N` or \
         `suite --shard K/N` can be merged",
        path.display(),
        manifest.display()
    )]
    NoManifest { path: PathBuf, manifest: PathBuf },
    /// A manifest is not one this build understands.
    #[error("{}: {reason}", path.display())]
    BadManifest { path: PathBuf, reason: String },
    /// Two shards do not belong to the same batch.
    #[error("{} and {} are shards of different batches: {what} differ", first.display(), other.display())]
    Mismatch {
        first: PathBuf,
        other: PathBuf,
        what: String,
    },
    /// The same shard was given twice.
    #[error("shard {shard} given twice: {} and {}", first.display(), second.display())]
    DuplicateShard {
        shard: Shard,
        first: PathBuf,
        second: PathBuf,
    },
    /// Some shards of the set are missing.
    #[error("missing shards {missing} of {count} (given: {given})")]
    MissingShards {
        missing: String,
        count: u64,
        given: String,
    },
    /// A row of a shard file is unreadable, foreign to the batch or in the wrong shard.
    #[error("{} line {line}: {reason}", path.display())]
    BadRow {
        path: PathBuf,
        line: u64,
        reason: String,
    },
    /// A shard file holds a different number of rows than its manifest says.
    #[error("{}: {found} rows, its manifest says {expected} (a truncated or rewritten file?)", path.display())]
    RowCount {
        path: PathBuf,
        found: u64,
        expected: u64,
    },
    /// The merged (or a manifest) file could not be written.
    #[error("{}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: fuzzynav_files::WriteError,
    },
}

/// The shards joined: the file's bytes, exactly as the unsharded run writes them.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// CSV or JSON Lines.
    pub output: OutputFormat,
    /// The command that wrote the shards.
    pub command: String,
    /// The merged file's content.
    pub bytes: Vec<u8>,
    /// Rows in it.
    pub rows: u64,
    /// Shards joined (N).
    pub shards: u64,
    /// Runs in the whole work list (rows + runs skipped for their layout).
    pub work_runs: u64,
}

/// Reads the manifest of `path`.
pub(crate) fn read_manifest(path: &Path) -> Result<ShardManifest, MergeError> {
    let manifest = manifest_path(path);
    let text = match std::fs::read_to_string(&manifest) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(MergeError::NoManifest {
                path: path.to_path_buf(),
                manifest,
            });
        }
        Err(source) => {
            return Err(MergeError::Read {
                path: manifest,
                source,
            });
        }
    };
    let bad = |reason: String| MergeError::BadManifest {
        path: manifest.clone(),
        reason,
    };
    let value: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| bad(format!("not JSON: {e}")))?;
    if value.get("format").and_then(|f| f.as_str()) != Some(MANIFEST_FORMAT) {
        return Err(bad(format!(
            "not a shard manifest (no \"format\": \"{MANIFEST_FORMAT}\")"
        )));
    }
    let version = value.get("version").and_then(|v| v.as_u64());
    if version != Some(u64::from(MANIFEST_VERSION)) {
        return Err(bad(format!(
            "manifest version {} where this fuzzynav reads version {MANIFEST_VERSION}",
            version.map_or_else(|| "(none)".to_string(), |v| v.to_string())
        )));
    }
    let parsed: ShardManifest =
        serde_json::from_value(value).map_err(|e| bad(format!("field {e}")))?;
    if parsed.shard.count == 0 || parsed.shard.index >= parsed.shard.count {
        return Err(bad(format!("shard {} is not a valid K/N", parsed.shard)));
    }
    if parsed.work.seeds.is_empty() {
        return Err(bad("the seed range is empty".into()));
    }
    Ok(parsed)
}

/// The first difference between two shards' manifests that makes them different batches.
fn difference(a: &ShardManifest, b: &ShardManifest) -> Option<String> {
    let what = if a.output != b.output {
        format!("the output formats ({} and {})", a.output, b.output)
    } else if a.command != b.command {
        format!("the commands ({} and {})", a.command, b.command)
    } else if a.fuzzynav != b.fuzzynav {
        format!("the fuzzynav versions ({} and {})", a.fuzzynav, b.fuzzynav)
    } else if a.shard.count != b.shard.count {
        format!("the shard counts ({} and {})", a.shard.count, b.shard.count)
    } else if a.work.scenarios.len() != b.work.scenarios.len() {
        format!(
            "the scenario counts ({} and {})",
            a.work.scenarios.len(),
            b.work.scenarios.len()
        )
    } else if let Some((x, y)) = a
        .work
        .scenarios
        .iter()
        .zip(&b.work.scenarios)
        .find(|(x, y)| x != y)
    {
        if x.label == y.label {
            format!("the definitions of scenario '{}'", x.label)
        } else {
            format!("the scenarios ('{}' and '{}')", x.label, y.label)
        }
    } else if a.work.methods != b.work.methods {
        "the methods".to_string()
    } else if a.work.seeds != b.work.seeds {
        format!(
            "the seeds ({}..{} and {}..{})",
            a.work.seeds.start, a.work.seeds.end, b.work.seeds.start, b.work.seeds.end
        )
    } else if a.work.jitter != b.work.jitter {
        "the jitter or sonar noise settings".to_string()
    } else if a.work.reference != b.work.reference {
        "the reference settings (--no-reference)".to_string()
    } else {
        return None;
    };
    Some(what)
}

/// One shard file with its manifest.
struct ShardFile {
    path: PathBuf,
    manifest: ShardManifest,
}

/// Checks that `inputs` are every shard of one batch, once each, and returns them by index.
fn check_set(inputs: &[PathBuf]) -> Result<Vec<ShardFile>, MergeError> {
    let first = inputs.first().ok_or(MergeError::NoInputs)?;
    let mut files: Vec<ShardFile> = Vec::with_capacity(inputs.len());
    for path in inputs {
        let manifest = read_manifest(path)?;
        if let Some(what) = files
            .first()
            .and_then(|f| difference(&f.manifest, &manifest))
        {
            return Err(MergeError::Mismatch {
                first: first.clone(),
                other: path.clone(),
                what,
            });
        }
        if let Some(earlier) = files.iter().find(|f| f.manifest.shard == manifest.shard) {
            return Err(MergeError::DuplicateShard {
                shard: manifest.shard,
                first: earlier.path.clone(),
                second: path.clone(),
            });
        }
        files.push(ShardFile {
            path: path.clone(),
            manifest,
        });
    }
    let count = files[0].manifest.shard.count;
    files.sort_by_key(|f| f.manifest.shard.index);
    let given: Vec<u64> = files.iter().map(|f| f.manifest.shard.index).collect();
    let missing: Vec<String> = (0..count)
        .filter(|k| given.binary_search(k).is_err())
        .map(|k| k.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(MergeError::MissingShards {
            missing: missing.join(", "),
            count,
            given: given
                .iter()
                .map(u64::to_string)
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    Ok(files)
}

/// A row of a shard file at its work-list position.
struct PlacedRow<T> {
    position: u64,
    row: T,
}

/// Places one row's key (scenario label, method name, seed text) in the work list, checking
/// that it belongs to the file's shard.
fn place(
    locate: &impl Fn(&str, Method, u64) -> Option<u64>,
    file: &ShardFile,
    line: u64,
    (scenario, method, seed): (&str, &str, &str),
) -> Result<u64, MergeError> {
    let bad = |reason: String| MergeError::BadRow {
        path: file.path.clone(),
        line,
        reason,
    };
    let method_value = Method::EVERY
        .into_iter()
        .find(|m| m.name() == method)
        .ok_or_else(|| bad(format!("method '{method}' is not a method")))?;
    let seed_value: u64 = seed
        .parse()
        .map_err(|e| bad(format!("seed '{seed}' is not a seed: {e}")))?;
    let position = locate(scenario, method_value, seed_value).ok_or_else(|| {
        bad(format!(
            "run ({scenario}, {method}, seed {seed}) is not in the batch's work list"
        ))
    })?;
    let shard = file.manifest.shard;
    if !shard.contains(position) {
        return Err(bad(format!(
            "run ({scenario}, {method}, seed {seed}) belongs to shard {}/{}, not {shard}",
            position % shard.count,
            shard.count
        )));
    }
    Ok(position)
}

/// Sorts the placed rows into work-list order, refusing a run that occurs twice.
fn order<T>(mut rows: Vec<(PathBuf, u64, PlacedRow<T>)>) -> Result<Vec<PlacedRow<T>>, MergeError> {
    rows.sort_by_key(|(_, _, r)| r.position);
    for pair in rows.windows(2) {
        if pair[0].2.position == pair[1].2.position {
            return Err(MergeError::BadRow {
                path: pair[1].0.clone(),
                line: pair[1].1,
                reason: format!("the same run as {} line {}", pair[0].0.display(), pair[0].1),
            });
        }
    }
    Ok(rows.into_iter().map(|(_, _, r)| r).collect())
}

fn check_rows(file: &ShardFile, found: u64) -> Result<(), MergeError> {
    if found != file.manifest.rows {
        return Err(MergeError::RowCount {
            path: file.path.clone(),
            found,
            expected: file.manifest.rows,
        });
    }
    Ok(())
}

/// Joins the output files of every shard of one batch (CSV or JSON Lines, each with its
/// manifest) into the rows, in the order, of the unsharded run. Refuses an incomplete set, a
/// repeated shard, shards of different batches, rows that belong elsewhere and files whose
/// row count disagrees with their manifest.
pub fn merge_shards(inputs: &[PathBuf]) -> Result<Merged, MergeError> {
    let files = check_set(inputs)?;
    let manifest = &files[0].manifest;
    let locate = manifest.work.locator();
    let bytes = match manifest.output {
        OutputFormat::Csv => merge_csv(&files, &locate)?,
        OutputFormat::JsonLines => merge_json_lines(&files, &locate)?,
    };
    Ok(Merged {
        output: manifest.output,
        command: manifest.command.clone(),
        rows: files.iter().map(|f| f.manifest.rows).sum(),
        shards: manifest.shard.count,
        work_runs: manifest.work.len(),
        bytes,
    })
}

fn merge_csv(
    files: &[ShardFile],
    locate: &impl Fn(&str, Method, u64) -> Option<u64>,
) -> Result<Vec<u8>, MergeError> {
    let mut header: Option<(PathBuf, csv::StringRecord)> = None;
    let mut placed = Vec::new();
    for file in files {
        let read_error = |e: csv::Error| MergeError::BadRow {
            path: file.path.clone(),
            line: e.position().map_or(0, |p| p.line()),
            reason: e.to_string(),
        };
        let mut reader = csv::Reader::from_path(&file.path).map_err(|e| match e.into_kind() {
            csv::ErrorKind::Io(source) => MergeError::Read {
                path: file.path.clone(),
                source,
            },
            other => MergeError::BadRow {
                path: file.path.clone(),
                line: 1,
                reason: format!("{other:?}"),
            },
        })?;
        let this_header = reader.headers().map_err(read_error)?.clone();
        match &header {
            Some((first, h)) if *h != this_header => {
                return Err(MergeError::Mismatch {
                    first: first.clone(),
                    other: file.path.clone(),
                    what: "the CSV headers".into(),
                });
            }
            Some(_) => {}
            None => header = Some((file.path.clone(), this_header.clone())),
        }
        let column = |name: &str| {
            this_header
                .iter()
                .position(|c| c == name)
                .ok_or_else(|| MergeError::BadRow {
                    path: file.path.clone(),
                    line: 1,
                    reason: format!("the header has no '{name}' column"),
                })
        };
        let columns = (column("scenario")?, column("method")?, column("seed")?);
        let mut found = 0;
        for record in reader.records() {
            let record = record.map_err(read_error)?;
            let line = record.position().map_or(0, |p| p.line());
            let key = (
                record.get(columns.0).unwrap_or_default(),
                record.get(columns.1).unwrap_or_default(),
                record.get(columns.2).unwrap_or_default(),
            );
            let position = place(locate, file, line, key)?;
            placed.push((
                file.path.clone(),
                line,
                PlacedRow {
                    position,
                    row: record,
                },
            ));
            found += 1;
        }
        check_rows(file, found)?;
    }
    let mut out = Vec::new();
    {
        let mut writer = csv::Writer::from_writer(&mut out);
        let write_error = |e: csv::Error| MergeError::BadRow {
            path: files[0].path.clone(),
            line: 0,
            reason: format!("cannot re-encode a row: {e}"),
        };
        if let Some((_, h)) = &header {
            writer.write_record(h).map_err(write_error)?;
        }
        for placed in order(placed)? {
            writer.write_record(&placed.row).map_err(write_error)?;
        }
        writer.flush().map_err(|source| MergeError::Read {
            path: files[0].path.clone(),
            source,
        })?;
    }
    Ok(out)
}

/// The fields of a JSON Lines row that place it in the work list.
#[derive(Deserialize)]
struct RowKey {
    scenario: String,
    method: String,
    seed: u64,
}

fn merge_json_lines(
    files: &[ShardFile],
    locate: &impl Fn(&str, Method, u64) -> Option<u64>,
) -> Result<Vec<u8>, MergeError> {
    let mut placed = Vec::new();
    for file in files {
        let text = std::fs::read_to_string(&file.path).map_err(|source| MergeError::Read {
            path: file.path.clone(),
            source,
        })?;
        let mut found = 0;
        for (number, line) in text.lines().enumerate() {
            let line_number = number as u64 + 1;
            if line.trim().is_empty() {
                continue;
            }
            let key: RowKey = serde_json::from_str(line).map_err(|e| MergeError::BadRow {
                path: file.path.clone(),
                line: line_number,
                reason: format!("not a batch row: {e}"),
            })?;
            let seed = key.seed.to_string();
            let position = place(
                locate,
                file,
                line_number,
                (&key.scenario, &key.method, &seed),
            )?;
            placed.push((
                file.path.clone(),
                line_number,
                PlacedRow {
                    position,
                    row: line.to_string(),
                },
            ));
            found += 1;
        }
        check_rows(file, found)?;
    }
    let mut out = Vec::new();
    for placed in order(placed)? {
        out.extend_from_slice(placed.row.as_bytes());
        out.push(b'\n');
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_specs_parse_and_bad_ones_say_why() {
        assert_eq!("2/8".parse(), Ok(Shard { index: 2, count: 8 }));
        assert_eq!(" 0 / 1 ".parse(), Ok(Shard::WHOLE));
        let reason = |text: &str| text.parse::<Shard>().unwrap_err().to_string();
        assert!(reason("8/8").contains("0..8"), "{}", reason("8/8"));
        assert!(reason("0/0").contains("at least 1"));
        assert!(reason("/8").contains("SLURM_ARRAY_TASK_ID"));
        assert!(reason("3").contains("K/N"));
        assert!(reason("a/3").contains("not a number"));
    }

    #[test]
    fn shards_are_a_balanced_partition_of_the_positions() {
        for count in 1..7_u64 {
            let sizes: Vec<usize> = (0..count)
                .map(|index| {
                    let shard = Shard::new(index, count).unwrap();
                    (0..100).filter(|&p| shard.contains(p)).count()
                })
                .collect();
            assert_eq!(sizes.iter().sum::<usize>(), 100);
            let (min, max) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
            assert!(max - min <= 1, "{count}: {sizes:?}");
            for p in 0..100 {
                let owners = (0..count)
                    .filter(|&k| Shard::new(k, count).unwrap().contains(p))
                    .count();
                assert_eq!(owners, 1);
            }
        }
    }

    #[test]
    fn manifest_path_appends_to_the_file_name() {
        assert_eq!(
            manifest_path(Path::new("out/shard-3.csv")),
            PathBuf::from("out/shard-3.csv.shard.json")
        );
    }
}
