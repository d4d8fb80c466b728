//! TEMPORARY until the engine branch lands: the kinds of today's six shapes.
use super::term::Shape;
impl Shape {
    /// Kinds.
    pub fn kinds() -> &'static [&'static str] {
        &[
            "Triangle",
            "Trapezoid",
            "Rectangle",
            "Gaussian",
            "Ramp",
            "Constant",
        ]
    }
    /// Same support, other kind.
    pub fn with_kind(&self, kind: &str, range: (f64, f64)) -> Result<Shape, String> {
        let p = self.params();
        let (lo, hi) = (
            p.iter()
                .copied()
                .filter(|v| v.is_finite())
                .fold(f64::INFINITY, f64::min)
                .max(range.0),
            p.iter()
                .copied()
                .filter(|v| v.is_finite())
                .fold(f64::NEG_INFINITY, f64::max)
                .min(range.1),
        );
        let m = 0.5 * (lo + hi);
        match kind {
            "Triangle" => Shape::from_kind(kind, &[lo, m, hi]),
            "Trapezoid" => {
                Shape::from_kind(kind, &[lo, lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0, hi])
            }
            "Rectangle" => Shape::from_kind(kind, &[lo, hi]),
            "Gaussian" => Shape::from_kind(kind, &[m, (hi - lo) / 6.0]),
            "Ramp" => Shape::from_kind(kind, &[lo, hi]),
            "Constant" => Shape::from_kind(kind, &[m]),
            _ => Err(format!("unknown kind {kind}")),
        }
    }
}
