//! `fuzzynav fis …`: export, evaluate and benchmark fuzzy inference systems (FLL or MATLAB
//! `.fis` files, told apart by extension, else by content).

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, bail};

use super::render::{SizeError, parse_wxh};
use crate::fuzzy::Engine;
use crate::nav::ControllerKind;
use crate::nav::controller_files::ControllerFormat;

/// Arguments of `fuzzynav fis`: tools for FLL and `.fis` controllers.
#[derive(Debug, clap::Args)]
pub struct FisArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: FisCommand,
}

/// The `fis` subcommands.
#[derive(Debug, clap::Subcommand)]
pub enum FisCommand {
    /// Write a controller as FLL or .fis (a built-in one, or convert an FLL / .fis file).
    Export {
        /// Built-in controller (the embedded default definition).
        #[arg(
            long,
            value_parser = super::values::controller_kind(),
            conflicts_with = "input",
            required_unless_present = "input"
        )]
        controller: Option<ControllerKind>,
        /// FLL or .fis file to import and re-export.
        #[arg(long)]
        input: Option<PathBuf>,
        /// Output file (stdout if omitted).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Format to write; by default the output file's extension (.fis or .fll), else FLL.
        #[arg(long, value_parser = super::values::controller_format())]
        format: Option<ControllerFormat>,
    },
    /// Evaluate an FLL or .fis engine on every row of a CSV of inputs (header = input names).
    Eval {
        /// The FLL or .fis file.
        fll: PathBuf,
        /// CSV of inputs.
        inputs: PathBuf,
        /// Use fuzzylite-style sampling instead of exact integration.
        #[arg(long)]
        sampled: bool,
        /// Reproduce another tool's arithmetic: `fuzzylite` samples at the declared
        /// resolution and ignores activations below 1e-6, as fuzzylite 6 does.
        #[arg(long, value_enum, conflicts_with = "sampled")]
        compat: Option<Compat>,
    },
    /// Measure inferences per second of an FLL or .fis engine.
    Bench {
        /// The FLL or .fis file.
        fll: PathBuf,
        /// Minimum measuring time in seconds.
        #[arg(long, default_value_t = 2.0)]
        seconds: f64,
        /// Use fuzzylite-style sampling instead of exact integration.
        #[arg(long)]
        sampled: bool,
    },
    /// Draw the control surface: one output over two inputs, as a PNG heat map with
    /// contours, or as CSV rows `x,y,output`.
    Surface(SurfaceArgs),
}

/// Arguments of `fuzzynav fis surface`.
#[derive(Debug, clap::Args)]
pub struct SurfaceArgs {
    /// The controller file.
    pub file: PathBuf,
    /// The input on the horizontal axis.
    #[arg(long)]
    pub x: String,
    /// The input on the vertical axis.
    #[arg(long)]
    pub y: String,
    /// The output drawn (the first output if omitted).
    #[arg(long)]
    pub z: Option<String>,
    /// Where another input is held, as NAME=VALUE (repeatable; the middle of its range if
    /// not given).
    #[arg(long = "at", value_name = "NAME=VALUE")]
    pub at: Vec<String>,
    /// Samples along x and y, both ends of each range included.
    #[arg(long, default_value = "101x101", value_name = "WxH")]
    pub size: String,
    /// The PNG's size in pixels.
    #[arg(long, default_value = "900x700", value_name = "WxH")]
    pub image: String,
    /// The file written: `.png` draws the chart, `.csv` writes the samples.
    #[arg(short, long)]
    pub output: PathBuf,
}

/// Another tool whose arithmetic `fis eval --compat` reproduces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Compat {
    /// fuzzylite 6: its 1e-6 activation floor and sampled defuzzification.
    Fuzzylite,
}

/// Imports an FLL or .fis file, whichever it is (by extension, else by content); errors name
/// the file and the line.
pub fn import(path: &std::path::Path) -> anyhow::Result<Engine> {
    Ok(crate::nav::controller_files::read_engine(path)?)
}

fn load(path: &std::path::Path, sampled: bool) -> anyhow::Result<Engine> {
    let e = import(path)?;
    Ok(if sampled {
        e.with_integration(crate::fuzzy::Integration::Sampled)
    } else {
        e
    })
}

/// Runs a `fis` subcommand.
pub fn run(args: &FisArgs) -> anyhow::Result<()> {
    match &args.command {
        FisCommand::Export {
            controller,
            input,
            output,
            format,
        } => {
            let engine = match (controller, input) {
                (Some(kind), _) => Engine::from_fll(kind.default_fll())
                    .with_context(|| format!("built-in controller '{}'", kind.name()))?,
                (None, Some(path)) => load(path, false)?,
                (None, None) => bail!("give --controller NAME or --input FILE.fll"),
            };
            let format = format
                .or_else(|| output.as_deref().and_then(ControllerFormat::of_path))
                .unwrap_or(ControllerFormat::Fll);
            let fll = match format {
                ControllerFormat::Fll => engine.to_fll(),
                ControllerFormat::Fis => engine.to_fis()?,
            };
            match output {
                Some(p) => crate::files::write_atomically(p, fll.as_bytes())
                    .with_context(|| format!("writing {}", p.display()))?,
                None => super::print_out(&fll)?,
            }
            Ok(())
        }
        FisCommand::Eval {
            fll,
            inputs,
            sampled,
            compat,
        } => {
            let mut engine = load(fll, *sampled)?;
            if *compat == Some(Compat::Fuzzylite) {
                engine = engine.with_integration(crate::fuzzy::Integration::Fuzzylite);
            }
            let file = std::fs::File::open(inputs)
                .with_context(|| format!("reading {}", inputs.display()))?;
            eval_csv(&engine, file, std::io::stdout().lock())
        }
        FisCommand::Bench {
            fll,
            seconds,
            sampled,
        } => {
            let engine = load(fll, *sampled)?;
            let n_in = engine.inputs().len();
            // A fixed pseudo-random grid of inputs inside the ranges, prepared up front.
            let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
            let pool = 4096;
            let mut xs = Vec::with_capacity(pool * n_in);
            for _ in 0..pool {
                for v in engine.inputs() {
                    state = state
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    let u = (state >> 11) as f64 / (1u64 << 53) as f64;
                    let (lo, hi) = v.range();
                    xs.push(lo + u * (hi - lo));
                }
            }
            let mut y = vec![0.0; engine.outputs().len()];
            let mut scratch = engine.scratch();
            let mut sink = 0.0;
            let start = Instant::now();
            let mut count: u64 = 0;
            loop {
                for k in 0..pool {
                    engine.evaluate(&xs[k * n_in..(k + 1) * n_in], &mut y, &mut scratch);
                    sink += y.first().copied().unwrap_or(0.0);
                }
                count += pool as u64;
                if start.elapsed().as_secs_f64() >= *seconds {
                    break;
                }
            }
            let dt = start.elapsed().as_secs_f64();
            super::print_out(&format!(
                "{}: {} inferences in {:.3} s = {:.0} inferences/s ({}; checksum {})\n",
                engine.name(),
                count,
                dt,
                count as f64 / dt,
                if *sampled { "sampled" } else { "exact" },
                std::hint::black_box(sink)
            ))?;
            Ok(())
        }
        FisCommand::Surface(surface_args) => surface(surface_args),
    }
}

/// `fis surface`: resolves the names, computes the surface and writes it.
fn surface(args: &SurfaceArgs) -> anyhow::Result<()> {
    use crate::plot::surface_chart::write_surface_png;
    use fuzzynav_fuzzy::surface::{Surface, SurfaceSpec};
    let engine = load(&args.file, false)?;
    let input = |name: &str| {
        engine.input_index(name).with_context(|| {
            let names: Vec<&str> = engine.inputs().iter().map(|v| v.name()).collect();
            format!("no input '{name}' (the inputs are {})", names.join(", "))
        })
    };
    let (x, y) = (input(&args.x)?, input(&args.y)?);
    let output = match &args.z {
        Some(name) => engine.output_index(name).with_context(|| {
            let names: Vec<&str> = engine.outputs().iter().map(|v| v.name()).collect();
            format!("no output '{name}' (the outputs are {})", names.join(", "))
        })?,
        None => 0,
    };
    let mut held: Vec<f64> = engine
        .inputs()
        .iter()
        .map(|v| 0.5 * (v.range().0 + v.range().1))
        .collect();
    for item in &args.at {
        let (name, value) = item
            .split_once('=')
            .with_context(|| format!("--at '{item}' is not NAME=VALUE"))?;
        let value: f64 = value
            .trim()
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .with_context(|| format!("--at '{item}': '{value}' is not a number"))?;
        held[input(name.trim())?] = value;
    }
    let samples = surface_size(&args.size).map_err(|e| anyhow::anyhow!("--size: {e}"))?;
    let image = surface_size(&args.image).map_err(|e| anyhow::anyhow!("--image: {e}"))?;
    let spec = SurfaceSpec {
        output,
        x,
        y,
        held,
        samples,
    };
    let surface = Surface::compute(&engine, &spec)?;
    let extension = args
        .output
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match extension.as_deref() {
        Some("png") => {
            let title = format!("{}: {}", engine.name(), surface.names[2]);
            write_surface_png(&surface, &args.output, image, &title)
                .with_context(|| format!("writing {}", args.output.display()))?;
        }
        Some("csv") => {
            let mut text = Vec::new();
            surface.write_csv(&mut text)?;
            crate::files::write_atomically(&args.output, &text)
                .with_context(|| format!("writing {}", args.output.display()))?;
        }
        _ => bail!(
            "{}: the surface is written as .png or .csv",
            args.output.display()
        ),
    }
    Ok(())
}

/// A `WxH` of `fis surface` (samples or pixels), 2 to 4096 a side.
fn surface_size<T: std::str::FromStr + PartialOrd + From<u16>>(
    text: &str,
) -> Result<(T, T), String> {
    parse_wxh(text, T::from(2)..=T::from(4096)).map_err(|e| match e {
        SizeError::NotWxH => format!("size '{text}' is not WxH (for example 101x101)"),
        SizeError::Side(_) => {
            format!("size '{text}': each side must be a whole number from 2 to 4096")
        }
    })
}

/// Rows `fis eval` reads before evaluating them in parallel.
const EVAL_BLOCK: usize = 4096;

/// Rows evaluated per parallel task (one scratch each).
const EVAL_TASK: usize = 256;

/// Evaluates the rows `xs` (engine input order, one row after the other) into `ys` (engine
/// output order), in parallel over chunks of rows; the same values as one row at a time.
fn evaluate_rows(engine: &Engine, xs: &[f64], ys: &mut [f64]) {
    use rayon::prelude::*;
    let (n_in, n_out) = (engine.inputs().len(), engine.outputs().len());
    if n_out == 0 {
        return;
    }
    ys.par_chunks_mut(EVAL_TASK * n_out)
        .enumerate()
        .for_each(|(task, y)| {
            let mut scratch = engine.scratch();
            for (k, out) in y.chunks_mut(n_out).enumerate() {
                let r = task * EVAL_TASK + k;
                engine.evaluate(&xs[r * n_in..(r + 1) * n_in], out, &mut scratch);
            }
        });
}

/// Reads CSV row `row` (0-based, after the header) into the end of `xs` in engine input
/// order (missing inputs NaN); `false` at the end of the file.
fn read_row<R: std::io::Read>(
    rdr: &mut csv::Reader<R>,
    rec: &mut csv::StringRecord,
    map: &[usize],
    row: usize,
    n_in: usize,
    xs: &mut Vec<f64>,
) -> anyhow::Result<bool> {
    if !rdr
        .read_record(rec)
        .with_context(|| format!("CSV row {}", row + 2))?
    {
        return Ok(false);
    }
    let start = xs.len();
    xs.resize(start + n_in, f64::NAN);
    for (col, field) in rec.iter().enumerate() {
        let Some(&i) = map.get(col) else {
            xs.truncate(start);
            bail!("CSV row {}: more fields than header columns", row + 2)
        };
        match field.trim().parse::<f64>() {
            Ok(v) => xs[start + i] = v,
            Err(e) => {
                xs.truncate(start);
                return Err(anyhow::Error::from(e).context(format!(
                    "CSV row {}: '{}' is not a number",
                    row + 2,
                    field
                )));
            }
        }
    }
    Ok(true)
}

/// Evaluates `engine` on a CSV (header of input names, any order; missing inputs are NaN)
/// and writes a CSV of outputs (header of output names, Rust `{}` floats). Separate from
/// `run` so it can be tested and reused.
pub(crate) fn eval_csv(
    engine: &Engine,
    input: impl std::io::Read,
    out: impl std::io::Write,
) -> anyhow::Result<()> {
    use std::io::Write as _;
    let mut rdr = csv::Reader::from_reader(std::io::BufReader::with_capacity(1 << 16, input));
    let header = rdr.headers()?.clone();
    let mut map = Vec::with_capacity(header.len());
    for h in header.iter() {
        let h = h.trim();
        map.push(
            engine
                .input_index(h)
                .with_context(|| format!("CSV column '{h}' is not an input of the engine"))?,
        );
    }
    let mut out = std::io::BufWriter::with_capacity(1 << 16, out);
    let names: Vec<&str> = engine.outputs().iter().map(|o| o.name()).collect();
    writeln!(out, "{}", names.join(","))?;
    let (n_in, n_out) = (engine.inputs().len(), engine.outputs().len());
    // Rows are read and parsed in order, a block at a time; the block's rows are evaluated in
    // parallel (each row is independent; one scratch per task) and written in input order.
    let mut xs: Vec<f64> = Vec::with_capacity(EVAL_BLOCK * n_in);
    let mut ys: Vec<f64> = vec![f64::NAN; EVAL_BLOCK * n_out];
    let mut rec = csv::StringRecord::new();
    let mut row = 0;
    let mut done = false;
    while !done {
        xs.clear();
        let mut rows_in_block = 0;
        // One record buffer reused for every row; a bad row still lets the rows before it
        // through, as when rows were written one by one.
        let mut failed = None;
        while rows_in_block < EVAL_BLOCK {
            match read_row(&mut rdr, &mut rec, &map, row, n_in, &mut xs) {
                Ok(true) => {
                    rows_in_block += 1;
                    row += 1;
                }
                Ok(false) => {
                    done = true;
                    break;
                }
                Err(e) => {
                    failed = Some(e);
                    break;
                }
            }
        }
        evaluate_rows(engine, &xs, &mut ys[..rows_in_block * n_out]);
        // Written cell by cell into the buffered writer: no string per row.
        for y in ys[..rows_in_block * n_out].chunks(n_out.max(1)) {
            for (k, v) in y.iter().enumerate() {
                if k > 0 {
                    out.write_all(b",")?;
                }
                write!(out, "{v}")?;
            }
            out.write_all(b"\n")?;
        }
        if let Some(e) = failed {
            out.flush()?;
            return Err(e);
        }
    }
    out.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const FLL: &str = "Engine: t
InputVariable: x
  range: 0 1
  term: lo Ramp 1 0
  term: hi Ramp 0 1
OutputVariable: z
  range: 0 10
  aggregation: Maximum
  defuzzifier: WeightedAverage
  term: L Constant 2
  term: H Constant 8
RuleBlock:
  rule: if x is lo then z is L
  rule: if x is hi then z is H
";

    #[test]
    fn surface_sizes_parse_from_2_to_4096() {
        assert_eq!(surface_size::<usize>("64x32"), Ok((64, 32)));
        assert!(surface_size::<usize>("64").is_err());
        assert_eq!(
            surface_size::<u32>("1x9"),
            Err("size '1x9': each side must be a whole number from 2 to 4096".into())
        );
    }

    #[test]
    fn eval_csv_prints_header_and_rows() {
        let e = Engine::from_fll(FLL).unwrap();
        let mut out = Vec::new();
        eval_csv(&e, "x\n0.25\n1\n".as_bytes(), &mut out).unwrap();
        assert_eq!(String::from_utf8(out).unwrap(), "z\n3.5\n8\n");
        let err = eval_csv(&e, "y\n1\n".as_bytes(), Vec::new()).unwrap_err();
        assert!(err.to_string().contains("'y' is not an input"));
    }

    #[test]
    fn export_round_trips_a_file() {
        let dir = std::env::temp_dir().join(format!("fuzzynav-fis-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (a, b) = (dir.join("a.fll"), dir.join("b.fll"));
        std::fs::write(&a, FLL).unwrap();
        let args = FisArgs {
            command: FisCommand::Export {
                controller: None,
                input: Some(a),
                output: Some(b.clone()),
                format: None,
            },
        };
        run(&args).unwrap();
        let back = Engine::from_fll(&std::fs::read_to_string(&b).unwrap()).unwrap();
        assert_eq!(back, Engine::from_fll(FLL).unwrap());
        let builtin = FisArgs {
            command: FisCommand::Export {
                controller: Some(ControllerKind::Behaviour),
                input: None,
                output: Some(b.clone()),
                format: None,
            },
        };
        run(&builtin).unwrap();
        let exported = Engine::from_fll(&std::fs::read_to_string(&b).unwrap()).unwrap();
        assert_eq!(
            exported,
            Engine::from_fll(crate::nav::controllers::BEHAVIOUR_FLL).unwrap()
        );
        // The same controller through .fis and back, by the output's extension.
        let fis = dir.join("behaviour.fis");
        run(&FisArgs {
            command: FisCommand::Export {
                controller: Some(ControllerKind::Behaviour),
                input: None,
                output: Some(fis.clone()),
                format: None,
            },
        })
        .unwrap();
        let text = std::fs::read_to_string(&fis).unwrap();
        assert!(text.starts_with("[System]"), "{text}");
        let back = import(&fis).unwrap();
        assert_eq!(back.rules().len(), exported.rules().len());
        let _ = std::fs::remove_dir_all(dir);
    }
}
