//! `.fis` membership functions: MATLAB's and fuzzylite's names and parameter orders, and the
//! engine's shapes they stand for.

use super::super::terms::{Shape, ShapeError, Term};
use super::read::numbers;
use super::{FisError, err};

/// The `.fis` membership-function name and parameter order of a shape (MATLAB's for the
/// kinds MATLAB has, fuzzylite's `rampmf` etc. for the others).
pub(super) fn mf_of(shape: &Shape) -> Option<(&'static str, Vec<f64>)> {
    Some(match *shape {
        Shape::Triangle { a, b, c } => ("trimf", vec![a, b, c]),
        Shape::Trapezoid { a, b, c, d } => ("trapmf", vec![a, b, c, d]),
        Shape::Gaussian { mean, sigma } => ("gaussmf", vec![sigma, mean]),
        Shape::GaussianProduct(g) => ("gauss2mf", vec![g.sigma_a, g.mean_a, g.sigma_b, g.mean_b]),
        Shape::Bell {
            center,
            width,
            slope,
        } => ("gbellmf", vec![width, slope, center]),
        Shape::Sigmoid { inflection, slope } => ("sigmf", vec![slope, inflection]),
        Shape::SigmoidDifference(s) => ("dsigmf", vec![s.rising, s.left, s.falling, s.right]),
        Shape::SigmoidProduct(s) => ("psigmf", vec![s.rising, s.left, s.falling, s.right]),
        Shape::SShape { start, end } => ("smf", vec![start, end]),
        Shape::ZShape { start, end } => ("zmf", vec![start, end]),
        Shape::PiShape(pi) => (
            "pimf",
            vec![pi.bottom_left, pi.top_left, pi.top_right, pi.bottom_right],
        ),
        Shape::Constant { value } => ("constant", vec![value]),
        Shape::Linear { ref coefficients } => ("linear", coefficients.clone()),
        Shape::Ramp { start, end } => ("rampmf", vec![start, end]),
        Shape::Rectangle { start, end } => ("rectmf", vec![start, end]),
        Shape::Spike { center, width } => ("spikemf", vec![center, width]),
        Shape::Binary { start, direction } => ("binarymf", vec![start, direction]),
        Shape::Concave { inflection, end } => ("concavemf", vec![inflection, end]),
        Shape::Cosine { center, width } => ("cosinemf", vec![center, width]),
        Shape::Discrete { ref points } => (
            "discretemf",
            points.iter().flat_map(|&(x, y)| [x, y]).collect(),
        ),
    })
}

/// Why a `.fis` membership function has no shape; its text becomes the message of the
/// [`FisError`] that places it on its line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub(super) enum MfError {
    /// A name neither MATLAB nor fuzzylite uses.
    #[error(
        "unsupported membership function '{mf}' (supported: trimf, trapmf, gaussmf, gauss2mf, gbellmf, sigmf, dsigmf, psigmf, smf, zmf, pimf, constant, linear, rampmf, rectmf, spikemf, binarymf, concavemf, cosinemf, discretemf)"
    )]
    Unsupported {
        /// The name as written.
        mf: String,
    },
    /// A function whose parameters are reordered, given the wrong number of them.
    #[error("{mf} takes {expected} parameters, got {actual}")]
    Arity {
        /// The `.fis` name.
        mf: String,
        /// How many it takes.
        expected: usize,
        /// How many were given.
        actual: usize,
    },
    /// The parameters make no valid term of the kind the name stands for.
    #[error("{mf}: {shape}")]
    Shape {
        /// The `.fis` name.
        mf: String,
        /// What the term's kind refused.
        shape: ShapeError,
    },
}

/// The shape of a `.fis` membership function, or what is wrong with it.
pub(super) fn shape_of(mf: &str, p: &[f64]) -> Result<Shape, MfError> {
    let (kind, params): (&str, Vec<f64>) = match mf {
        "trimf" => ("Triangle", p.to_vec()),
        "trapmf" => ("Trapezoid", p.to_vec()),
        "gaussmf" => ("Gaussian", swap2(p, 2, mf)?),
        "gauss2mf" => {
            need(p, 4, mf)?;
            ("GaussianProduct", vec![p[1], p[0], p[3], p[2]])
        }
        "gbellmf" => {
            need(p, 3, mf)?;
            ("Bell", vec![p[2], p[0], p[1]])
        }
        "sigmf" => ("Sigmoid", swap2(p, 2, mf)?),
        "dsigmf" | "psigmf" => {
            need(p, 4, mf)?;
            let kind = if mf == "dsigmf" {
                "SigmoidDifference"
            } else {
                "SigmoidProduct"
            };
            (kind, vec![p[1], p[0], p[2], p[3]])
        }
        "smf" => ("SShape", p.to_vec()),
        "zmf" => ("ZShape", p.to_vec()),
        "pimf" => ("PiShape", p.to_vec()),
        "constant" => ("Constant", p.to_vec()),
        "linear" => ("Linear", p.to_vec()),
        "rampmf" => ("Ramp", p.to_vec()),
        "rectmf" => ("Rectangle", p.to_vec()),
        "spikemf" => ("Spike", p.to_vec()),
        "binarymf" => ("Binary", p.to_vec()),
        "concavemf" => ("Concave", p.to_vec()),
        "cosinemf" => ("Cosine", p.to_vec()),
        "discretemf" => ("Discrete", p.to_vec()),
        other => {
            return Err(MfError::Unsupported { mf: other.into() });
        }
    };
    Shape::from_kind(kind, &params).map_err(|shape| MfError::Shape {
        mf: mf.into(),
        shape,
    })
}

fn need(p: &[f64], n: usize, mf: &str) -> Result<(), MfError> {
    if p.len() == n {
        Ok(())
    } else {
        Err(MfError::Arity {
            mf: mf.into(),
            expected: n,
            actual: p.len(),
        })
    }
}

fn swap2(p: &[f64], n: usize, mf: &str) -> Result<Vec<f64>, MfError> {
    need(p, n, mf)?;
    Ok(vec![p[1], p[0]])
}

/// A variable name made valid (`[A-Za-z_][A-Za-z0-9_]*`): other characters become `_`, as
/// a name must survive in rule text.
pub(super) fn valid(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if !s.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        s.insert(0, '_');
    }
    s
}

/// `'name':'type',[params]`.
pub(super) fn parse_mf(value: &str, line: usize, key: &str) -> Result<Term, FisError> {
    let bad = |m: &str| err(line, key, m.to_string());
    let rest = value
        .strip_prefix('\'')
        .ok_or_else(|| bad("expected 'name':'type',[parameters]"))?;
    let (name, rest) = rest
        .split_once('\'')
        .ok_or_else(|| bad("unterminated name"))?;
    let rest = rest
        .trim_start()
        .strip_prefix(':')
        .ok_or_else(|| bad("expected ':' after the name"))?
        .trim_start();
    let rest = rest
        .strip_prefix('\'')
        .ok_or_else(|| bad("expected a quoted type"))?;
    let (mf, rest) = rest
        .split_once('\'')
        .ok_or_else(|| bad("unterminated type"))?;
    let rest = rest
        .trim_start()
        .strip_prefix(',')
        .ok_or_else(|| bad("expected ',' after the type"))?;
    let params = numbers(rest, line, key)?;
    let shape = shape_of(mf, &params).map_err(|m| err(line, key, m.to_string()))?;
    Ok(Term::new(valid(name), shape))
}
