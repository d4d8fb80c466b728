//! Load a controller written in fuzzylite's FLL or MATLAB's .fis format and evaluate it.
//!
//! ```sh
//! # the bundled motion controller of fuzzynav, every input at the middle of its range
//! cargo run -p fuzzynav-fuzzy --example evaluate
//! # your own file, some inputs set by name (the others stay at the middle of their range)
//! cargo run -p fuzzynav-fuzzy --example evaluate -- my.fis behaviour=0.2 d_it=4
//! ```
//!
//! It prints each input, each output's value and the rules that fired, strongest first.

use std::error::Error;
use std::path::Path;
use std::process::ExitCode;

use fuzzynav_fuzzy::Engine;

/// The bundled example: fuzzynav's motion controller (behaviour value, distance and angle to
/// the target, front clearance → wheel speeds), exported as .fis.
const BUNDLED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/motion.fis");

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1).peekable();
    let path = match args.peek() {
        Some(first) if !first.contains('=') => args.next().unwrap_or_default(),
        _ => BUNDLED.to_string(),
    };
    let text = std::fs::read_to_string(&path).map_err(|e| format!("cannot read {path}: {e}"))?;
    // The format follows the extension: `.fis` is MATLAB's, anything else is FLL.
    let engine = if Path::new(&path).extension().is_some_and(|e| e == "fis") {
        Engine::from_fis(&text).map_err(|e| format!("{path}: {e}"))?
    } else {
        Engine::from_fll(&text).map_err(|e| format!("{path}: {e}"))?
    };

    let mut inputs: Vec<f64> = engine
        .inputs()
        .iter()
        .map(|v| 0.5 * (v.range().0 + v.range().1))
        .collect();
    for arg in args {
        let (name, value) = arg
            .split_once('=')
            .ok_or_else(|| format!("`{arg}`: give inputs as name=value"))?;
        let index = engine
            .input_index(name)
            .ok_or_else(|| format!("`{name}` is not an input of {}", engine.name()))?;
        inputs[index] = value
            .parse()
            .map_err(|e| format!("`{arg}`: {value} is not a number ({e})"))?;
    }

    // Evaluation reuses one scratch buffer and allocates nothing: the way to call it in a loop.
    let mut scratch = engine.scratch();
    let mut outputs = vec![0.0; engine.outputs().len()];
    engine.evaluate(&inputs, &mut outputs, &mut scratch);

    println!("engine {} ({path})", engine.name());
    for (variable, value) in engine.inputs().iter().zip(&inputs) {
        println!("  input  {:<14} = {value}", variable.name());
    }
    for (variable, value) in engine.outputs().iter().zip(&outputs) {
        println!("  output {:<14} = {value}", variable.name());
    }

    // Why: the firing strength of every rule that fired.
    let explanation = engine.explain(&inputs);
    let mut fired: Vec<(f64, String)> = engine
        .rules()
        .iter()
        .zip(&explanation.activations)
        .filter(|(_, a)| **a > 0.0)
        .map(|(rule, a)| (*a, rule.to_string()))
        .collect();
    fired.sort_by(|a, b| b.0.total_cmp(&a.0));
    println!("  {} of {} rules fired:", fired.len(), engine.rules().len());
    for (activation, rule) in fired {
        println!("    {activation:.4}  {rule}");
    }
    Ok(())
}
