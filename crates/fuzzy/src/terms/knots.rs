//! Breakpoints and level crossings of terms, for the quadrature of curved output sets: between
//! consecutive knots a term's membership is smooth (analytic) and monotone, except for the two
//! sigmoid combinations, whose extremum has no closed form ([`Shape::monotone_between_knots`]).

use super::Shape;

/// Finds `x` in `[a, b]` with `f(x) = 0` given `f(a)` and `f(b)` of opposite signs (Illinois
/// variant of regula falsi, bisection when it stalls); precise to a few ulps.
pub(crate) fn root(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let mut fa = f(a);
    let mut fb = f(b);
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let mut side = 0i8;
    for i in 0..100 {
        let width = b - a;
        if width.abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs()) + f64::MIN_POSITIVE {
            break;
        }
        let mut x = (a * fb - b * fa) / (fb - fa);
        // Every fourth step, and whenever the secant leaves the bracket, bisect.
        if !(x > a.min(b) && x < a.max(b)) || i % 4 == 3 {
            x = 0.5 * (a + b);
        }
        let fx = f(x);
        if fx == 0.0 {
            return x;
        }
        if (fx < 0.0) == (fb < 0.0) {
            b = x;
            fb = fx;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = x;
            fa = fx;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    0.5 * (a + b)
}

impl Shape {
    /// Appends the points strictly inside `(lo, hi)` where the membership (or its first or
    /// second derivative) is not smooth, and its extrema, so that between consecutive knots
    /// it is analytic and (for [`Shape::monotone_between_knots`] shapes) monotone.
    pub(crate) fn knots(&self, lo: f64, hi: f64, out: &mut Vec<f64>) {
        let mut push = |x: f64| {
            if x > lo && x < hi {
                out.push(x);
            }
        };
        match *self {
            Shape::Triangle { a, b, c } => [a, b, c].into_iter().for_each(&mut push),
            Shape::Trapezoid { a, b, c, d } => [a, b, c, d].into_iter().for_each(&mut push),
            Shape::Rectangle { start, end } | Shape::Ramp { start, end } => {
                push(start);
                push(end);
            }
            Shape::Binary { start, .. } => push(start),
            Shape::Discrete { ref points } => points.iter().for_each(|p| push(p.0)),
            // The flanks' inflection points too: a narrow bell beside another term's slope
            // can put a dip and a peak of their aggregate inside one scan interval of a wide
            // piece, where the maximum search would miss the peak.
            Shape::Gaussian { mean, sigma } => {
                push(mean);
                push(mean - sigma);
                push(mean + sigma);
            }
            Shape::Bell { center, width, .. } => {
                push(center);
                push(center - width);
                push(center + width);
            }
            Shape::Spike { center, .. } => push(center),
            Shape::Cosine { center, width } => {
                push(center - 0.5 * width);
                push(center);
                push(center + 0.5 * width);
            }
            Shape::PiShape(pi) => {
                for x in [
                    pi.bottom_left,
                    0.5 * (pi.bottom_left + pi.top_left),
                    pi.top_left,
                    pi.top_right,
                    0.5 * (pi.top_right + pi.bottom_right),
                    pi.bottom_right,
                ] {
                    push(x);
                }
            }
            Shape::SShape { start, end } | Shape::ZShape { start, end } => {
                push(start);
                push(0.5 * (start + end));
                push(end);
            }
            Shape::GaussianProduct(g) => {
                push(g.mean_a);
                push(g.mean_b);
                push(g.mean_a - g.sigma_a);
                push(g.mean_b + g.sigma_b);
                if g.mean_a > g.mean_b {
                    let (va, vb) = (g.sigma_a * g.sigma_a, g.sigma_b * g.sigma_b);
                    push((g.mean_a * vb + g.mean_b * va) / (va + vb));
                }
            }
            Shape::Concave { end, .. } => push(end),
            Shape::SigmoidDifference(s) => {
                // |a - b| has a kink where the two logistics are equal; the logistics'
                // inflections bound its steep flanks.
                if s.rising != s.falling {
                    push((s.rising * s.left - s.falling * s.right) / (s.rising - s.falling));
                }
                push(s.left);
                push(s.right);
            }
            Shape::Sigmoid { inflection, .. } => push(inflection),
            Shape::SigmoidProduct(s) => {
                push(s.left);
                push(s.right);
            }
            Shape::Constant { .. } | Shape::Linear { .. } => {}
        }
    }

    /// Whether the membership is monotone between consecutive [`knots`](Shape::knots).
    pub(crate) fn monotone_between_knots(&self) -> bool {
        !matches!(self, Shape::SigmoidDifference(_) | Shape::SigmoidProduct(_))
    }

    /// Appends the points strictly inside `(lo, hi)` where the membership crosses `level`.
    /// `knots` are this shape's sorted knots on the range (from [`Shape::knots`], with `lo`
    /// and `hi`). Closed form for the Gaussian; a bracketing root search on each monotone
    /// piece otherwise (16 sub-pieces for the shapes that are not monotone between knots).
    /// Closed forms also for the Bell, Sigmoid and Cosine.
    pub(crate) fn crossings(&self, level: f64, knots: &[f64], out: &mut Vec<f64>) {
        if !(level > 0.0 && level < 1.0) {
            return;
        }
        let (Some(&lo), Some(&hi)) = (knots.first(), knots.last()) else {
            return;
        };
        // Closed forms where the membership inverts simply; a root search otherwise.
        let closed: Option<[f64; 2]> = match *self {
            Shape::Gaussian { mean, sigma } => {
                let r = sigma * (-2.0 * level.ln()).sqrt();
                Some([mean - r, mean + r])
            }
            Shape::Bell {
                center,
                width,
                slope,
            } => {
                let r = width.abs() * (1.0 / level - 1.0).powf(0.5 / slope);
                Some([center - r, center + r])
            }
            Shape::Sigmoid { inflection, slope } => {
                let x = inflection - (1.0 / level - 1.0).ln() / slope;
                Some([x, f64::NAN])
            }
            Shape::Cosine { center, width } => {
                let r = (2.0 * level - 1.0).acos() * width / (2.0 * std::f64::consts::PI);
                Some([center - r, center + r])
            }
            _ => None,
        };
        if let Some(xs) = closed {
            for x in xs {
                if x > lo && x < hi {
                    out.push(x);
                }
            }
            return;
        }
        let pieces = if self.monotone_between_knots() { 1 } else { 16 };
        let g = |x: f64| self.membership(x) - level;
        for w in knots.windows(2) {
            let (a, b) = (w[0], w[1]);
            let mut x0 = a;
            let mut g0 = g(a);
            for k in 1..=pieces {
                let x1 = if k == pieces {
                    b
                } else {
                    a + (b - a) * (k as f64 / pieces as f64)
                };
                let g1 = g(x1);
                if (g0 < 0.0 && g1 > 0.0) || (g0 > 0.0 && g1 < 0.0) {
                    let x = root(g, x0, x1);
                    if x > lo && x < hi {
                        out.push(x);
                    }
                }
                x0 = x1;
                g0 = g1;
            }
        }
    }
}
