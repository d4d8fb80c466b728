//! Which parameters of each term kind are places on the variable's axis, as opposed to
//! widths, slopes, exponents, directions or coefficients. The designer draws a handle at each
//! place and the tuner moves places as ordered values; both read this one table, so a new kind
//! is classified once (the match below has no fallback arm).

use super::Shape;

/// Which of a shape's parameters ([`Shape::params`] order) are places on its variable's axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AxisPlaces {
    /// Every parameter is a place, and they are vertices in non-decreasing order (a
    /// triangle's `a <= b <= c`): moving one must stop at its neighbours.
    Ordered,
    /// Every parameter is a place, in no fixed order (a ramp's start and end, a singleton).
    Unordered,
    /// Only these parameters are places; the others are widths, slopes or directions.
    Only(&'static [usize]),
    /// The x of every `(x, y)` pair: the even parameters (Discrete).
    PairXs,
    /// No parameter is a place (Linear coefficients).
    Nothing,
}

impl AxisPlaces {
    /// Whether every parameter is a place, so the term can be moved as ordered values alone.
    pub fn all(self) -> bool {
        matches!(self, AxisPlaces::Ordered | AxisPlaces::Unordered)
    }

    /// The indices of the places among `count` parameters, in parameter order.
    pub fn indices(self, count: usize) -> Vec<usize> {
        match self {
            AxisPlaces::Ordered | AxisPlaces::Unordered => (0..count).collect(),
            AxisPlaces::Only(indices) => indices.iter().copied().filter(|&k| k < count).collect(),
            AxisPlaces::PairXs => (0..count / 2).map(|k| 2 * k).collect(),
            AxisPlaces::Nothing => Vec::new(),
        }
    }
}

impl Shape {
    /// Which of this shape's parameters are places on the axis (see [`AxisPlaces`]).
    pub fn axis_places(&self) -> AxisPlaces {
        match self {
            Shape::Triangle { .. }
            | Shape::Trapezoid { .. }
            | Shape::Rectangle { .. }
            | Shape::SShape { .. }
            | Shape::ZShape { .. }
            | Shape::PiShape(_) => AxisPlaces::Ordered,
            Shape::Ramp { .. } | Shape::Concave { .. } | Shape::Constant { .. } => {
                AxisPlaces::Unordered
            }
            Shape::Gaussian { .. }
            | Shape::Bell { .. }
            | Shape::Cosine { .. }
            | Shape::Spike { .. }
            | Shape::Sigmoid { .. }
            | Shape::Binary { .. } => AxisPlaces::Only(&[0]),
            Shape::GaussianProduct(_) => AxisPlaces::Only(&[0, 2]),
            Shape::SigmoidDifference(_) | Shape::SigmoidProduct(_) => AxisPlaces::Only(&[0, 3]),
            Shape::Discrete { .. } => AxisPlaces::PairXs,
            Shape::Linear { .. } => AxisPlaces::Nothing,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The three lists the table replaces, as they were written before it: the tuner's
    /// `tunable` (space.rs), the designer's `ordered_positions` and the handle indices of its
    /// `handles` (terms.rs).
    fn old_tunable(kind: &str) -> bool {
        matches!(
            kind,
            "Triangle"
                | "Trapezoid"
                | "Rectangle"
                | "Ramp"
                | "SShape"
                | "ZShape"
                | "PiShape"
                | "Concave"
                | "Gaussian"
                | "Constant"
        )
    }

    fn old_ordered_positions(kind: &str) -> bool {
        matches!(
            kind,
            "Triangle" | "Trapezoid" | "Rectangle" | "SShape" | "ZShape" | "PiShape"
        )
    }

    fn old_handle_indices(kind: &str, count: usize) -> Vec<usize> {
        match kind {
            "Triangle" | "Trapezoid" | "Rectangle" | "Ramp" | "SShape" | "ZShape" | "Concave"
            | "PiShape" | "Constant" => (0..count).collect(),
            "Gaussian" | "Bell" | "Cosine" | "Spike" | "Sigmoid" | "Binary" => vec![0],
            "GaussianProduct" => vec![0, 2],
            "SigmoidDifference" | "SigmoidProduct" => vec![0, 3],
            "Discrete" => (0..count / 2).map(|k| 2 * k).collect(),
            _ => Vec::new(),
        }
    }

    #[test]
    fn table_gives_what_the_old_lists_gave_for_every_kind() {
        let base = Shape::Triangle {
            a: 2.0,
            b: 4.0,
            c: 7.0,
        };
        for &kind in Shape::kinds() {
            let shape = if kind == "Linear" {
                Shape::Linear {
                    coefficients: vec![1.0, 2.0, 3.0],
                }
            } else {
                base.with_kind(kind, (0.0, 10.0)).unwrap()
            };
            let places = shape.axis_places();
            let count = shape.params().len();
            // The tuner moves terms whose parameters are all places, and the Gaussian, whose
            // mean is a place and whose sigma has its own coordinate.
            let tunable = places.all() || matches!(shape, Shape::Gaussian { .. });
            assert_eq!(tunable, old_tunable(kind), "{kind}: tuner");
            assert_eq!(
                places == AxisPlaces::Ordered,
                old_ordered_positions(kind),
                "{kind}: ordered"
            );
            assert_eq!(
                places.indices(count),
                old_handle_indices(kind, count),
                "{kind}: handles"
            );
        }
    }
}
