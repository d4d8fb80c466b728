//! The closed forms of the quadrature: the area and first moment of one raised cosine or one
//! scaled Gaussian on an interval, and where two Gaussian contributions cross. An interval
//! where one such contribution remains is integrated without nodes, and such a crossing is
//! found without a root search, both exactly.

/// A Gaussian contribution on an interval: clipped at a level, or a scaled Gaussian
/// `(scale, mean, sigma)`.
#[derive(Debug, Clone, Copy)]
pub(super) enum GaussForm {
    Level(f64),
    Scaled(f64, f64, f64),
}

/// Where two Gaussian contributions cross inside `(a, b)`, in closed form: a level meets a
/// scaled Gaussian at `m ± sigma sqrt(2 ln(s / level))`; two scaled Gaussians where their
/// logarithms (quadratics) are equal. The smallest root inside, `None` when none is.
pub(super) fn gauss_crossing(p: GaussForm, q: GaussForm, a: f64, b: f64) -> Option<f64> {
    // Crossings within a hair of the ends are the ends themselves (no split there).
    let hair = 1e-12 * (b - a);
    let inside = |x: f64| x > a + hair && x < b - hair;
    let pick = |r: [f64; 2]| r.into_iter().filter(|&x| inside(x)).min_by(f64::total_cmp);
    match (p, q) {
        (GaussForm::Level(_), GaussForm::Level(_)) => None,
        (GaussForm::Level(h), GaussForm::Scaled(s, m, sg))
        | (GaussForm::Scaled(s, m, sg), GaussForm::Level(h)) => {
            let l = 2.0 * (s / h).ln();
            if l.is_nan() || l < 0.0 {
                return None;
            }
            let r = sg * l.sqrt();
            pick([m - r, m + r])
        }
        (GaussForm::Scaled(s1, m1, g1), GaussForm::Scaled(s2, m2, g2)) => {
            // ln s1 - (x - m1)^2 / (2 g1^2) = ln s2 - (x - m2)^2 / (2 g2^2)
            let (w1, w2) = (0.5 / (g1 * g1), 0.5 / (g2 * g2));
            let qa = w2 - w1;
            let qb = 2.0 * (w1 * m1 - w2 * m2);
            let qc = w2 * m2 * m2 - w1 * m1 * m1 - (s2 / s1).ln();
            if qa.abs() <= 1e-12 * (w1 + w2) {
                if qb == 0.0 {
                    return None;
                }
                let x = -qc / qb;
                return inside(x).then_some(x);
            }
            let disc = qb * qb - 4.0 * qa * qc;
            if disc.is_nan() || disc < 0.0 {
                return None;
            }
            // The stable pair of roots.
            let t = -0.5 * (qb + qb.signum() * disc.sqrt());
            let r1 = t / qa;
            let r2 = if t != 0.0 { qc / t } else { r1 };
            pick([r1, r2])
        }
    }
}

/// Area and first moment about `xm` of `s * 0.5 (1 + cos(2 pi (x - c) / width))` on
/// `[u, v]`, zero where `[u, v]` lies outside the support (knots sit at its ends); differences
/// of sines and cosines in product form, so that a narrow piece keeps its precision.
pub(super) fn cosine_piece(s: f64, c: f64, width: f64, u: f64, v: f64, xm: f64) -> (f64, f64) {
    let mid = 0.5 * (u + v);
    if mid < c - 0.5 * width || mid > c + 0.5 * width {
        return (0.0, 0.0);
    }
    let k = 2.0 * std::f64::consts::PI / width;
    let (a, b) = (k * (u - c), k * (v - c));
    let (half_sum, half_diff) = (0.5 * (a + b), 0.5 * (b - a));
    let sin_diff = 2.0 * half_sum.cos() * half_diff.sin();
    let cos_diff = -2.0 * half_sum.sin() * half_diff.sin();
    let w = v - u;
    let area = 0.5 * s * (w + sin_diff / k);
    // int (x - xm) cos(k (x - c)) = [(x - xm) sin / k + cos / k^2]
    let lin = ((v - xm) * b.sin() - (u - xm) * a.sin()) / k + cos_diff / (k * k);
    let moment = 0.5 * s * (w * (mid - xm) + lin);
    (area, moment)
}

/// Area and first moment about `xm` of `s * exp(-(x - m)^2 / (2 sigma^2))` on `[u, v]`,
/// with erfc on the tails so that the difference keeps its relative precision.
pub(super) fn gauss_piece(s: f64, m: f64, sigma: f64, u: f64, v: f64, xm: f64) -> (f64, f64) {
    let k = sigma * std::f64::consts::SQRT_2;
    let a = (u - m) / k;
    let b = (v - m) / k;
    let d = if a >= 0.0 {
        libm::erfc(a) - libm::erfc(b)
    } else if b <= 0.0 {
        libm::erfc(-b) - libm::erfc(-a)
    } else {
        libm::erf(b) - libm::erf(a)
    };
    let area = s * sigma * (0.5 * std::f64::consts::PI).sqrt() * d;
    let moment = (m - xm) * area + s * sigma * sigma * ((-a * a).exp() - (-b * b).exp());
    (area, moment)
}
