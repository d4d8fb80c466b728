//! Terms (membership functions) and their exact piecewise-linear form.

use std::fmt;

/// The shape of a membership function. Kept as plain data so a controller definition is
/// immutable and comparable; `membership` is the single source of truth for its value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Rises from `a` to 1 at `b`, falls to 0 at `c`. `a = b` or `b = c` makes a shoulder;
    /// `a = -inf` / `c = inf` keep the value 1 towards that side (as fuzzylite does).
    Triangle { a: f64, b: f64, c: f64 },
    /// Rises from `a` to 1 at `b`, flat to `c`, falls to 0 at `d`. `a = b` or `c = d` (or an
    /// infinite outer vertex) make a shoulder.
    Trapezoid { a: f64, b: f64, c: f64, d: f64 },
    /// 1 on `[start, end]`, 0 elsewhere.
    Rectangle { start: f64, end: f64 },
    /// `exp(-(x - mean)^2 / (2 sigma^2))`. Not piecewise linear: outputs that use it are sampled.
    Gaussian { mean: f64, sigma: f64 },
    /// fuzzylite's `Constant`: the value `value` everywhere. As an output term of a
    /// weighted-average output it is the singleton (centre) `value`.
    Constant { value: f64 },
    /// 0 at `start`, 1 at `end` (either direction), saturating beyond.
    Ramp { start: f64, end: f64 },
}

/// A named membership function; the name is what rules refer to.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// Name used in rules; matches `[A-Za-z_][A-Za-z0-9_]*`.
    pub name: String,
    /// The membership function.
    pub shape: Shape,
}

impl Term {
    /// Builds a term; validation happens when it is put into an engine (it needs the range).
    pub fn new(name: impl Into<String>, shape: Shape) -> Term {
        Term {
            name: name.into(),
            shape,
        }
    }

    /// Membership degree of `x` (see [`Shape::membership`]).
    pub fn membership(&self, x: f64) -> f64 {
        self.shape.membership(x)
    }
}

/// `(points, left tail value, right tail value)` of a piecewise-linear shape.
pub(crate) type PlPoints = (Vec<(f64, f64)>, f64, f64);

impl Shape {
    /// Membership degree of `x`, following fuzzylite 6 formulas but with exact comparisons.
    /// A NaN `x` gives 0 so that a missing input fires no rule.
    pub fn membership(&self, x: f64) -> f64 {
        if x.is_nan() {
            return 0.0;
        }
        match *self {
            Shape::Triangle { a, b, c } => {
                if x < a || x > c {
                    0.0
                } else if x == b {
                    1.0
                } else if x < b {
                    if a == f64::NEG_INFINITY {
                        1.0
                    } else {
                        (x - a) / (b - a)
                    }
                } else if c == f64::INFINITY {
                    1.0
                } else {
                    (c - x) / (c - b)
                }
            }
            Shape::Trapezoid { a, b, c, d } => {
                if x < a || x > d {
                    0.0
                } else if x < b {
                    if a == f64::NEG_INFINITY {
                        1.0
                    } else {
                        ((x - a) / (b - a)).min(1.0)
                    }
                } else if x <= c || d == f64::INFINITY {
                    1.0
                } else if x < d {
                    (d - x) / (d - c)
                } else {
                    0.0
                }
            }
            Shape::Rectangle { start, end } => {
                if x >= start && x <= end {
                    1.0
                } else {
                    0.0
                }
            }
            Shape::Gaussian { mean, sigma } => {
                let z = x - mean;
                (-(z * z) / (2.0 * sigma * sigma)).exp()
            }
            Shape::Constant { value } => value,
            Shape::Ramp { start, end } => {
                if start == end {
                    0.0
                } else if start < end {
                    if x <= start {
                        0.0
                    } else if x >= end {
                        1.0
                    } else {
                        (x - start) / (end - start)
                    }
                } else if x >= start {
                    0.0
                } else if x <= end {
                    1.0
                } else {
                    (start - x) / (start - end)
                }
            }
        }
    }

    /// The FLL class name of this shape.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Triangle { .. } => "Triangle",
            Shape::Trapezoid { .. } => "Trapezoid",
            Shape::Rectangle { .. } => "Rectangle",
            Shape::Gaussian { .. } => "Gaussian",
            Shape::Constant { .. } => "Constant",
            Shape::Ramp { .. } => "Ramp",
        }
    }

    /// The parameters in FLL order.
    pub fn params(&self) -> Vec<f64> {
        match *self {
            Shape::Triangle { a, b, c } => vec![a, b, c],
            Shape::Trapezoid { a, b, c, d } => vec![a, b, c, d],
            Shape::Rectangle { start, end } => vec![start, end],
            Shape::Gaussian { mean, sigma } => vec![mean, sigma],
            Shape::Constant { value } => vec![value],
            Shape::Ramp { start, end } => vec![start, end],
        }
    }

    /// Builds a shape from its FLL class name and parameters; why: one place knows the arity.
    pub fn from_kind(kind: &str, p: &[f64]) -> Result<Shape, String> {
        let want = match kind {
            "Triangle" => 3,
            "Trapezoid" => 4,
            "Rectangle" | "Gaussian" | "Ramp" => 2,
            "Constant" => 1,
            _ => {
                return Err(format!(
                    "unsupported term type '{kind}' (supported: Triangle, Trapezoid, Rectangle, Gaussian, Constant, Ramp)"
                ));
            }
        };
        if p.len() != want {
            let extra = if p.len() == want + 1 {
                " (a trailing height parameter is not supported)"
            } else {
                ""
            };
            return Err(format!(
                "{kind} takes {want} parameters, got {}{extra}",
                p.len()
            ));
        }
        Ok(match kind {
            "Triangle" => Shape::Triangle {
                a: p[0],
                b: p[1],
                c: p[2],
            },
            "Trapezoid" => Shape::Trapezoid {
                a: p[0],
                b: p[1],
                c: p[2],
                d: p[3],
            },
            "Rectangle" => Shape::Rectangle {
                start: p[0],
                end: p[1],
            },
            "Gaussian" => Shape::Gaussian {
                mean: p[0],
                sigma: p[1],
            },
            "Ramp" => Shape::Ramp {
                start: p[0],
                end: p[1],
            },
            _ => Shape::Constant { value: p[0] },
        })
    }

    /// Checks the parameters (ordered vertices, positive sigma, no NaN) and that the term lies
    /// inside or touches `range`. Returns a human-readable reason on failure.
    pub fn validate(&self, range: (f64, f64)) -> Result<(), String> {
        let (lo, hi) = range;
        let p = self.params();
        if p.iter().any(|v| v.is_nan()) {
            return Err(format!("{} parameters must not be NaN", self.kind()));
        }
        let finite = |v: f64, what: &str| -> Result<(), String> {
            if v.is_finite() {
                Ok(())
            } else {
                Err(format!("{} {what} must be finite", self.kind()))
            }
        };
        let (s_lo, s_hi) = match *self {
            Shape::Triangle { a, b, c } => {
                finite(b, "vertex b")?;
                if a == f64::INFINITY || c == f64::NEG_INFINITY {
                    return Err("Triangle vertices out of order".into());
                }
                if !(a <= b && b <= c) {
                    return Err(format!(
                        "Triangle vertices must be ordered a <= b <= c, got {a} {b} {c}"
                    ));
                }
                if a >= c {
                    return Err(format!("Triangle has zero width ({a} {b} {c})"));
                }
                (a, c)
            }
            Shape::Trapezoid { a, b, c, d } => {
                finite(b, "vertex b")?;
                finite(c, "vertex c")?;
                if !(a <= b && b <= c && c <= d) {
                    return Err(format!(
                        "Trapezoid vertices must be ordered a <= b <= c <= d, got {a} {b} {c} {d}"
                    ));
                }
                if a >= d {
                    return Err(format!("Trapezoid has zero width ({a} {b} {c} {d})"));
                }
                (a, d)
            }
            Shape::Rectangle { start, end } => {
                finite(start, "start")?;
                finite(end, "end")?;
                if start >= end {
                    return Err(format!("Rectangle needs start < end, got {start} {end}"));
                }
                (start, end)
            }
            Shape::Gaussian { mean, sigma } => {
                finite(mean, "mean")?;
                if !(sigma > 0.0 && sigma.is_finite()) {
                    return Err(format!("Gaussian sigma must be positive, got {sigma}"));
                }
                (mean, mean)
            }
            Shape::Constant { value } => {
                finite(value, "value")?;
                return Ok(());
            }
            Shape::Ramp { start, end } => {
                finite(start, "start")?;
                finite(end, "end")?;
                if start == end {
                    return Err(format!("Ramp needs start != end, got {start} {end}"));
                }
                if start < end {
                    (start, f64::INFINITY)
                } else {
                    (f64::NEG_INFINITY, start)
                }
            }
        };
        if s_hi < lo || s_lo > hi {
            return Err(format!(
                "{} {} lies outside the range [{lo}, {hi}]",
                self.kind(),
                fmt_params(&p)
            ));
        }
        Ok(())
    }

    /// The piecewise-linear description `(points, left tail, right tail)`, or `None` for a
    /// Gaussian. Two points with the same x encode a jump (left value first).
    pub(crate) fn pl_points(&self) -> Option<PlPoints> {
        let mut pts = Vec::new();
        let (lt, rt) = match *self {
            Shape::Triangle { a, b, c } => {
                if a.is_finite() {
                    pts.push((a, 0.0));
                }
                pts.push((b, 1.0));
                if c.is_finite() {
                    pts.push((c, 0.0));
                }
                (
                    if a.is_finite() { 0.0 } else { 1.0 },
                    if c.is_finite() { 0.0 } else { 1.0 },
                )
            }
            Shape::Trapezoid { a, b, c, d } => {
                if a.is_finite() {
                    pts.push((a, 0.0));
                }
                pts.push((b, 1.0));
                pts.push((c, 1.0));
                if d.is_finite() {
                    pts.push((d, 0.0));
                }
                (
                    if a.is_finite() { 0.0 } else { 1.0 },
                    if d.is_finite() { 0.0 } else { 1.0 },
                )
            }
            Shape::Rectangle { start, end } => {
                pts.extend([(start, 0.0), (start, 1.0), (end, 1.0), (end, 0.0)]);
                (0.0, 0.0)
            }
            Shape::Ramp { start, end } => {
                if start < end {
                    pts.extend([(start, 0.0), (end, 1.0)]);
                    (0.0, 1.0)
                } else {
                    pts.extend([(end, 1.0), (start, 0.0)]);
                    (1.0, 0.0)
                }
            }
            Shape::Constant { value } => (value, value),
            Shape::Gaussian { .. } => return None,
        };
        Some((pts, lt, rt))
    }
}

/// One linear piece `y0` at `x0` to `y1` at `x1` of a piecewise-linear function (open interval).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Left end.
    pub x0: f64,
    /// Right end.
    pub x1: f64,
    /// Right limit of the value at `x0`.
    pub y0: f64,
    /// Left limit of the value at `x1`.
    pub y1: f64,
}

impl Segment {
    /// Value of the segment's line at `x`.
    #[inline]
    pub fn at(&self, x: f64) -> f64 {
        if x == self.x0 {
            self.y0
        } else if x == self.x1 {
            self.y1
        } else {
            self.y0 + (self.y1 - self.y0) * ((x - self.x0) / (self.x1 - self.x0))
        }
    }
}

/// Piecewise-linear segments of `shape` covering `[lo, hi]`, or `None` if not piecewise linear.
pub(crate) fn segments(shape: &Shape, lo: f64, hi: f64) -> Option<Vec<Segment>> {
    let (pts, lt, rt) = shape.pl_points()?;
    let right_limit = |x: f64| -> f64 {
        match pts.iter().rposition(|p| p.0 <= x) {
            None => lt,
            Some(i) if i + 1 == pts.len() => rt,
            Some(i) => {
                let (x0, y0) = pts[i];
                let (x1, y1) = pts[i + 1];
                y0 + (y1 - y0) * ((x - x0) / (x1 - x0))
            }
        }
    };
    let left_limit = |x: f64| -> f64 {
        match pts.iter().position(|p| p.0 >= x) {
            None => rt,
            Some(0) => lt,
            Some(j) => {
                let (x0, y0) = pts[j - 1];
                let (x1, y1) = pts[j];
                y0 + (y1 - y0) * ((x - x0) / (x1 - x0))
            }
        }
    };
    let mut knots = vec![lo];
    for &(x, _) in &pts {
        if x > lo && x < hi && knots.last().is_some_and(|&k| k < x) {
            knots.push(x);
        }
    }
    if hi > lo {
        knots.push(hi);
    }
    let mut segs = Vec::with_capacity(knots.len());
    for w in knots.windows(2) {
        segs.push(Segment {
            x0: w[0],
            x1: w[1],
            y0: right_limit(w[0]),
            y1: left_limit(w[1]),
        });
    }
    Some(segs)
}

/// Writes parameters separated by spaces with shortest round-trip formatting.
pub(crate) fn fmt_params(p: &[f64]) -> String {
    p.iter().map(|v| fmt_num(*v)).collect::<Vec<_>>().join(" ")
}

/// Shortest round-trip float formatting with fuzzylite's spelling of NaN and infinities.
pub fn fmt_num(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v == f64::INFINITY {
        "inf".into()
    } else if v == f64::NEG_INFINITY {
        "-inf".into()
    } else {
        format!("{v}")
    }
}

impl fmt::Display for Term {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} {} {}",
            self.name,
            self.shape.kind(),
            fmt_params(&self.shape.params())
        )
    }
}
