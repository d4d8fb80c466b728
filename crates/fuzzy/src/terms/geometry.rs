//! Where a term lives: its support and core, and the same term as another type
//! ([`Shape::with_kind`]), for a designer that changes a term's type in place.

use super::{Shape, ShapeError};

/// The membership below which the infinite tails of curved terms (Gaussian, Bell, sigmoids,
/// ...) count as outside their support; [`Shape::with_kind`] gives curved terms this value at
/// the old support's edges, so converting back and forth keeps the place.
pub const TAIL_LEVEL: f64 = 0.01;

/// `sqrt(2 ln(1 / TAIL_LEVEL))`: a Gaussian is at `TAIL_LEVEL` this many sigmas from its mean.
fn gauss_reach() -> f64 {
    (2.0 * (1.0 / TAIL_LEVEL).ln()).sqrt()
}

/// `ln(1 / TAIL_LEVEL - 1)`: a logistic is at `TAIL_LEVEL` this many `1 / slope` from its
/// inflection.
fn logit_reach() -> f64 {
    (1.0 / TAIL_LEVEL - 1.0).ln()
}

/// First and last grid x on `range` where `keep` holds for the membership (fallback for
/// shapes without a closed form); `None` if nowhere.
fn scan(shape: &Shape, range: (f64, f64), keep: impl Fn(f64) -> bool) -> Option<(f64, f64)> {
    const N: usize = 2000;
    let (lo, hi) = range;
    let mut first = None;
    let mut last = None;
    for k in 0..=N {
        let x = lo + (hi - lo) * (k as f64 / N as f64);
        if keep(shape.membership(x)) {
            first.get_or_insert(x);
            last = Some(x);
        }
    }
    first.zip(last)
}

fn clip(i: (f64, f64), range: (f64, f64)) -> (f64, f64) {
    let a = i.0.clamp(range.0, range.1);
    let b = i.1.clamp(range.0, range.1);
    (a.min(b), b.max(a))
}

impl Shape {
    /// Where the membership is above zero, clipped to `range`. For curved terms with infinite
    /// tails (Gaussian, Bell, Sigmoid, ...) the tails end where the membership falls below
    /// [`TAIL_LEVEL`]; why: a support that is always the whole range says nothing about where
    /// the term is. `Constant` and `Linear` cover the whole range.
    pub fn support(&self, range: (f64, f64)) -> (f64, f64) {
        let inf = f64::INFINITY;
        let s = match *self {
            Shape::Triangle { a, c, .. } => (a, c),
            Shape::Trapezoid { a, d, .. } => (a, d),
            Shape::Rectangle { start, end } => (start, end),
            Shape::Ramp { start, end }
            | Shape::Binary {
                start,
                direction: end,
            } => {
                if end > start {
                    (start, inf)
                } else {
                    (-inf, start)
                }
            }
            Shape::Cosine { center, width } => (center - 0.5 * width, center + 0.5 * width),
            Shape::PiShape(pi) => (pi.bottom_left, pi.bottom_right),
            Shape::SShape { start, .. } => (start, inf),
            Shape::ZShape { end, .. } => (-inf, end),
            Shape::Gaussian { mean, sigma } => {
                let r = sigma * gauss_reach();
                (mean - r, mean + r)
            }
            Shape::GaussianProduct(g) => (
                g.mean_a - g.sigma_a * gauss_reach(),
                g.mean_b + g.sigma_b * gauss_reach(),
            ),
            Shape::Bell {
                center,
                width,
                slope,
            } => {
                let r = width.abs() * (1.0 / TAIL_LEVEL - 1.0).powf(0.5 / slope);
                (center - r, center + r)
            }
            Shape::Spike { center, width } => {
                let r = width.abs() * (1.0 / TAIL_LEVEL).ln() / 10.0;
                (center - r, center + r)
            }
            Shape::Sigmoid { inflection, slope } => {
                if slope > 0.0 {
                    (inflection - logit_reach() / slope, inf)
                } else if slope < 0.0 {
                    (-inf, inflection - logit_reach() / slope)
                } else {
                    (-inf, inf)
                }
            }
            Shape::Concave { inflection, end } => {
                if inflection <= end {
                    (
                        2.0 * end - inflection - (end - inflection) / TAIL_LEVEL,
                        inf,
                    )
                } else {
                    (
                        -inf,
                        (inflection - end) / TAIL_LEVEL - inflection + 2.0 * end,
                    )
                }
            }
            Shape::Discrete { ref points } => {
                let first = points.iter().position(|p| p.1 > 0.0);
                let last = points.iter().rposition(|p| p.1 > 0.0);
                match (first, last) {
                    (Some(i), Some(j)) => (
                        if i == 0 { -inf } else { points[i - 1].0 },
                        if j + 1 == points.len() {
                            inf
                        } else {
                            points[j + 1].0
                        },
                    ),
                    _ => (range.0, range.0),
                }
            }
            Shape::SigmoidDifference(_) | Shape::SigmoidProduct(_) => {
                scan(self, range, |m| m >= TAIL_LEVEL).unwrap_or((range.0, range.0))
            }
            Shape::Constant { .. } | Shape::Linear { .. } => (-inf, inf),
        };
        clip(s, range)
    }

    /// Where the membership reaches its maximum (1 for most terms; a point for peaked
    /// terms), clipped to `range`. For saturating curved terms (sigmoids, Concave) the core
    /// starts where the membership reaches `1 - TAIL_LEVEL`.
    pub fn core(&self, range: (f64, f64)) -> (f64, f64) {
        let inf = f64::INFINITY;
        let c = match *self {
            Shape::Triangle { b, .. } => (b, b),
            Shape::Trapezoid { b, c, .. } => (b, c),
            Shape::Rectangle { start, end } => (start, end),
            Shape::Ramp { start, end } => {
                if end > start {
                    (end, inf)
                } else {
                    (-inf, end)
                }
            }
            Shape::Binary { .. } => self.support(range),
            Shape::Cosine { center, .. }
            | Shape::Bell { center, .. }
            | Shape::Spike { center, .. } => (center, center),
            Shape::Gaussian { mean, .. } => (mean, mean),
            Shape::PiShape(pi) => (pi.top_left, pi.top_right),
            Shape::SShape { end, .. } => (end, inf),
            Shape::ZShape { start, .. } => (-inf, start),
            Shape::GaussianProduct(g) => {
                if g.mean_a <= g.mean_b {
                    (g.mean_a, g.mean_b)
                } else {
                    let m = 0.5 * (g.mean_a + g.mean_b);
                    (m, m)
                }
            }
            Shape::Sigmoid { inflection, slope } => {
                if slope > 0.0 {
                    (inflection + logit_reach() / slope, inf)
                } else if slope < 0.0 {
                    (-inf, inflection + logit_reach() / slope)
                } else {
                    (-inf, inf)
                }
            }
            Shape::Concave { inflection, end } => {
                if inflection <= end {
                    (end, inf)
                } else {
                    (-inf, end)
                }
            }
            Shape::Discrete { ref points } => {
                let top = points.iter().fold(f64::NEG_INFINITY, |m, p| m.max(p.1));
                let first = points.iter().position(|p| p.1 == top);
                let last = points.iter().rposition(|p| p.1 == top);
                match (first, last) {
                    (Some(i), Some(j)) => (
                        if i == 0 { -inf } else { points[i].0 },
                        if j + 1 == points.len() {
                            inf
                        } else {
                            points[j].0
                        },
                    ),
                    _ => (range.0, range.1),
                }
            }
            Shape::SigmoidDifference(_) | Shape::SigmoidProduct(_) => {
                let top = scan_max(self, range);
                scan(self, range, |m| m >= top - 1e-12).unwrap_or(range)
            }
            Shape::Constant { .. } | Shape::Linear { .. } => (-inf, inf),
        };
        clip(c, range)
    }

    /// The same term as another type `kind`, keeping its place: the new term is zero (or
    /// [`TAIL_LEVEL`] for curved kinds) at the old [`support`](Shape::support)'s edges and 1
    /// on the old [`core`](Shape::core) (its middle for peaked kinds). A rising or falling
    /// kind (Ramp, SShape, Sigmoid, ...) faces the side where the old core lies and keeps the
    /// support's edge on the other side; a symmetric kind (Gaussian, Bell, Cosine, Spike)
    /// is centred on the core and reaches the edge farther from it. `Constant`
    /// becomes the core's middle (the singleton of a weighted-average output). `Linear`
    /// cannot be made from a membership function.
    pub fn with_kind(&self, kind: &str, range: (f64, f64)) -> Result<Shape, ShapeError> {
        let (lo, hi) = range;
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(ShapeError::BadRange { range });
        }
        if kind == self.kind() {
            return Ok(self.clone());
        }
        let (mut s0, mut s1) = self.support(range);
        let (p0, p1) = self.core(range);
        let c = 0.5 * (p0 + p1);
        if s1 - s0 <= 1e-9 * (hi - lo) {
            // A term that only touches the range: give it a little room around its core.
            let half = 0.05 * (hi - lo);
            s0 = (c - half).max(lo);
            s1 = (c + half).min(hi);
        }
        let (p0, p1) = (p0.clamp(s0, s1), p1.clamp(s0, s1));
        let width = s1 - s0;
        let min_edge = 1e-3 * width;
        let left_edge = (p0 - s0).max(min_edge);
        let right_edge = (s1 - p1).max(min_edge);
        let reach = (c - s0).max(s1 - c).max(min_edge);
        // The old core lies right of the support's middle: rising kinds rise to it.
        let rising = c - s0 >= s1 - c;
        let g = gauss_reach();
        let l = logit_reach();
        let p = |v: &[f64]| v.to_vec();
        let params: Vec<f64> = match kind {
            "Triangle" => p(&[s0, c, s1]),
            "Trapezoid" | "PiShape" => p(&[s0, p0, p1, s1]),
            "Rectangle" => p(&[s0, s1]),
            "Ramp" => {
                if rising {
                    p(&[s0, if p0 > s0 { p0 } else { s1 }])
                } else {
                    p(&[s1, if p1 < s1 { p1 } else { s0 }])
                }
            }
            "Binary" => {
                if rising {
                    p(&[s0, f64::INFINITY])
                } else {
                    p(&[s1, f64::NEG_INFINITY])
                }
            }
            "Discrete" => {
                let mut pts: Vec<(f64, f64)> = Vec::new();
                for (x, y) in [(s0, 0.0), (p0, 1.0), (p1, 1.0), (s1, 0.0)] {
                    if pts.last().is_none_or(|q| x > q.0) {
                        pts.push((x, y));
                    }
                }
                pts.iter().flat_map(|&(x, y)| [x, y]).collect()
            }
            "Gaussian" => p(&[c, reach / g]),
            "GaussianProduct" => p(&[p0, left_edge / g, p1, right_edge / g]),
            "Bell" => {
                let slope = 2.0;
                p(&[c, reach / (1.0 / TAIL_LEVEL - 1.0).powf(0.5 / slope), slope])
            }
            "Cosine" => p(&[c, 2.0 * reach]),
            "Spike" => p(&[c, 10.0 * reach / (1.0 / TAIL_LEVEL).ln()]),
            "SShape" => p(&[s0, if p0 > s0 { p0 } else { s1 }]),
            "ZShape" => p(&[if p1 < s1 { p1 } else { s0 }, s1]),
            "Sigmoid" => {
                if rising {
                    let end = if p0 > s0 { p0 } else { s1 };
                    p(&[0.5 * (s0 + end), 2.0 * l / (end - s0)])
                } else {
                    let start = if p1 < s1 { p1 } else { s0 };
                    p(&[0.5 * (start + s1), -2.0 * l / (s1 - start)])
                }
            }
            "SigmoidDifference" | "SigmoidProduct" => {
                let sign = if kind == "SigmoidDifference" {
                    1.0
                } else {
                    -1.0
                };
                p(&[
                    p0 - 0.5 * left_edge,
                    2.0 * l / left_edge,
                    sign * 2.0 * l / right_edge,
                    p1 + 0.5 * right_edge,
                ])
            }
            "Concave" => {
                if rising {
                    let end = if p0 > s0 { p0 } else { s1 };
                    p(&[(98.0 * end + s0) / 99.0, end])
                } else {
                    let end = if p1 < s1 { p1 } else { s0 };
                    p(&[(98.0 * end + s1) / 99.0, end])
                }
            }
            "Constant" => p(&[c]),
            "Linear" => {
                return Err(ShapeError::LinearFromMembership);
            }
            other => {
                return Err(match Shape::from_kind(other, &[]) {
                    Err(e) => e,
                    Ok(_) => ShapeError::CannotConvert { kind: other.into() },
                });
            }
        };
        let shape = Shape::from_kind(kind, &params)?;
        shape.validate(range)?;
        Ok(shape)
    }
}

/// The largest membership on a grid over `range`.
fn scan_max(shape: &Shape, range: (f64, f64)) -> f64 {
    const N: usize = 2000;
    let (lo, hi) = range;
    (0..=N)
        .map(|k| shape.membership(lo + (hi - lo) * (k as f64 / N as f64)))
        .fold(0.0, f64::max)
}
