//! The control surface of a fuzzy controller: one output over two inputs, the other inputs
//! held at given values. The designer panel draws it as a heat map with contours under the
//! robot's live operating point, and `fuzzynav fis surface` writes it as PNG (drawn by
//! `plot::surface_chart`) or CSV; both read the same [`Surface`], so the window and the file
//! always agree. Pure computation over [`crate::fuzzy`]: nothing here draws.

use std::io::Write;

use crate::Engine;

/// What to compute: which output over which two inputs, and where the others are held.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceSpec {
    /// Output index.
    pub output: usize,
    /// Input index on the horizontal axis.
    pub x: usize,
    /// Input index on the vertical axis.
    pub y: usize,
    /// A value for every input in engine order; the entries of `x` and `y` are ignored.
    pub held: Vec<f64>,
    /// Samples along x and y (each at least 2): the grid includes both ends of each range.
    pub samples: (usize, usize),
}

/// Why a surface could not be computed or written as CSV.
#[derive(Debug, thiserror::Error)]
pub enum SurfaceError {
    /// The spec names a variable the engine does not have, or is otherwise unusable.
    #[error("{0}")]
    Spec(String),
    /// Writing CSV to a stream failed.
    #[error("writing the surface: {0}")]
    Io(#[from] std::io::Error),
}

/// The sampled surface. `values[j * nx + i]` is the output at `x_i`, `y_j`, where `j = 0` is
/// the bottom of the y range. A sample where no rule fired and the output has no default is
/// NaN; drawing shows it as grey and contours skip it.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    /// Names of the x input, the y input and the output.
    pub names: [String; 3],
    /// Range of the x input.
    pub x_range: (f64, f64),
    /// Range of the y input.
    pub y_range: (f64, f64),
    /// Range of the output (the colour scale spans it, so edits compare frame to frame).
    pub z_range: (f64, f64),
    /// Samples along x and y.
    pub samples: (usize, usize),
    /// Output values, row-major from the bottom row.
    pub values: Vec<f64>,
}

/// One contour level as line segments in input coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct Contour {
    /// The output value the line follows.
    pub level: f64,
    /// Segments `[[x0, y0], [x1, y1]]`.
    pub segments: Vec<[[f64; 2]; 2]>,
}

impl Surface {
    /// Evaluates the engine over the grid.
    pub fn compute(engine: &Engine, spec: &SurfaceSpec) -> Result<Surface, SurfaceError> {
        let inputs = engine.inputs();
        let output = engine
            .outputs()
            .get(spec.output)
            .ok_or_else(|| SurfaceError::Spec(format!("no output {}", spec.output)))?;
        let (xv, yv) = match (inputs.get(spec.x), inputs.get(spec.y)) {
            (Some(x), Some(y)) if spec.x != spec.y => (x, y),
            _ => {
                return Err(SurfaceError::Spec(
                    "the surface needs two different inputs".into(),
                ));
            }
        };
        let (nx, ny) = spec.samples;
        if nx < 2 || ny < 2 {
            return Err(SurfaceError::Spec(
                "the surface needs at least 2 samples per axis".into(),
            ));
        }
        let mut row: Vec<f64> = (0..inputs.len())
            .map(|k| spec.held.get(k).copied().unwrap_or(f64::NAN))
            .collect();
        let mut out = vec![0.0; engine.outputs().len()];
        let mut scratch = engine.scratch();
        let mut values = Vec::with_capacity(nx * ny);
        let (x_range, y_range) = (xv.range(), yv.range());
        for j in 0..ny {
            row[spec.y] = lerp(y_range, j, ny);
            for i in 0..nx {
                row[spec.x] = lerp(x_range, i, nx);
                engine.evaluate(&row, &mut out, &mut scratch);
                let v = out[spec.output];
                values.push(if v.is_finite() { v } else { f64::NAN });
            }
        }
        Ok(Surface {
            names: [
                xv.name().to_owned(),
                yv.name().to_owned(),
                output.name().to_owned(),
            ],
            x_range,
            y_range,
            z_range: output.range(),
            samples: (nx, ny),
            values,
        })
    }

    /// The sample at column `i`, row `j` (from the bottom).
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.values[j * self.samples.0 + i]
    }

    /// The x coordinate of column `i`.
    pub fn x_of(&self, i: usize) -> f64 {
        lerp(self.x_range, i, self.samples.0)
    }

    /// The y coordinate of row `j`.
    pub fn y_of(&self, j: usize) -> f64 {
        lerp(self.y_range, j, self.samples.1)
    }

    /// `count` evenly spaced levels strictly inside the output range.
    pub fn levels(&self, count: usize) -> Vec<f64> {
        let (lo, hi) = self.z_range;
        (1..=count)
            .map(|k| lo + (hi - lo) * k as f64 / (count + 1) as f64)
            .collect()
    }

    /// Contour lines by marching squares over the sample grid, linear along each cell edge.
    /// Cells with a NaN corner are skipped.
    pub fn contours(&self, levels: &[f64]) -> Vec<Contour> {
        let (nx, ny) = self.samples;
        levels
            .iter()
            .map(|&level| {
                let mut segments = Vec::new();
                for j in 0..ny - 1 {
                    for i in 0..nx - 1 {
                        self.cell_segments(i, j, level, &mut segments);
                    }
                }
                Contour { level, segments }
            })
            .collect()
    }

    fn cell_segments(&self, i: usize, j: usize, level: f64, out: &mut Vec<[[f64; 2]; 2]>) {
        // Corners counter-clockwise from the bottom left.
        let corner = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
        let v = corner.map(|(a, b)| self.at(a, b));
        if v.iter().any(|x| x.is_nan()) {
            return;
        }
        let p = corner.map(|(a, b)| [self.x_of(a), self.y_of(b)]);
        // The points where the level crosses each edge (edge k joins corner k and k + 1).
        let mut crossings: Vec<[f64; 2]> = Vec::with_capacity(4);
        for k in 0..4 {
            let (a, b) = (v[k], v[(k + 1) % 4]);
            if (a < level) != (b < level) {
                let t = (level - a) / (b - a);
                let (pa, pb) = (p[k], p[(k + 1) % 4]);
                crossings.push([pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1])]);
            }
        }
        match crossings.len() {
            2 => out.push([crossings[0], crossings[1]]),
            4 => {
                // A saddle: the centre's value decides which corners connect.
                let centre = 0.25 * (v[0] + v[1] + v[2] + v[3]);
                if (centre < level) == (v[0] < level) {
                    out.push([crossings[0], crossings[3]]);
                    out.push([crossings[1], crossings[2]]);
                } else {
                    out.push([crossings[0], crossings[1]]);
                    out.push([crossings[2], crossings[3]]);
                }
            }
            _ => {}
        }
    }

    /// The colour of `value` on the output's scale (viridis); grey for NaN.
    pub fn colour(&self, value: f64) -> [u8; 3] {
        if value.is_nan() {
            return [128, 128, 128];
        }
        let (lo, hi) = self.z_range;
        viridis(((value - lo) / (hi - lo)).clamp(0.0, 1.0))
    }

    /// One RGBA texel per sample, top row first (as images are stored), for a texture that
    /// the window stretches over the plot area.
    pub fn rgba(&self) -> Vec<u8> {
        let (nx, ny) = self.samples;
        let mut pixels = Vec::with_capacity(nx * ny * 4);
        for j in (0..ny).rev() {
            for i in 0..nx {
                let [r, g, b] = self.colour(self.at(i, j));
                pixels.extend_from_slice(&[r, g, b, 255]);
            }
        }
        pixels
    }

    /// Writes `x,y,output` rows with a header naming the variables.
    pub fn write_csv(&self, mut w: impl Write) -> Result<(), SurfaceError> {
        writeln!(w, "{},{},{}", self.names[0], self.names[1], self.names[2])?;
        let (nx, ny) = self.samples;
        for j in 0..ny {
            for i in 0..nx {
                writeln!(w, "{},{},{}", self.x_of(i), self.y_of(j), self.at(i, j))?;
            }
        }
        Ok(())
    }
}

/// The `k`-th of `n` evenly spaced points from one end of `range` to the other.
fn lerp(range: (f64, f64), k: usize, n: usize) -> f64 {
    if k + 1 == n {
        return range.1;
    }
    range.0 + (range.1 - range.0) * k as f64 / (n - 1) as f64
}

/// Matplotlib's viridis at nine stops, linearly interpolated: perceptually even and readable
/// in grey and by most colour-blind readers.
fn viridis(t: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 9] = [
        [68.0, 1.0, 84.0],
        [71.0, 45.0, 123.0],
        [59.0, 82.0, 139.0],
        [44.0, 114.0, 142.0],
        [33.0, 145.0, 140.0],
        [40.0, 174.0, 128.0],
        [94.0, 201.0, 98.0],
        [173.0, 220.0, 48.0],
        [253.0, 231.0, 37.0],
    ];
    let s = t * (STOPS.len() - 1) as f64;
    let k = (s.floor() as usize).min(STOPS.len() - 2);
    let f = s - k as f64;
    let mut rgb = [0u8; 3];
    for (c, out) in rgb.iter_mut().enumerate() {
        *out = (STOPS[k][c] + f * (STOPS[k + 1][c] - STOPS[k][c])).round() as u8;
    }
    rgb
}

#[cfg(test)]
mod tests {
    use super::*;

    fn engine() -> Engine {
        use crate::test_support::{input, output};
        crate::test_support::engine(
            "plane",
            &[
                input("a", "0 1", &["lo Ramp 1 0", "hi Ramp 0 1"]),
                input("b", "0 2", &["lo Ramp 2 0", "hi Ramp 0 2"]),
                input("c", "0 1", &["mid Triangle 0 0.5 1"]),
                output(
                    "z",
                    "WeightedAverage",
                    &["zero Constant 0", "one Constant 1"],
                ),
            ],
            &[
                "if a is lo and c is mid then z is zero",
                "if a is hi and c is mid then z is one",
            ],
        )
    }

    fn spec(held_c: f64) -> SurfaceSpec {
        SurfaceSpec {
            output: 0,
            x: 0,
            y: 1,
            held: vec![0.0, 0.0, held_c],
            samples: (11, 5),
        }
    }

    #[test]
    fn the_surface_follows_the_x_input_and_covers_both_range_ends() {
        let s = Surface::compute(&engine(), &spec(0.5)).unwrap();
        assert_eq!(s.values.len(), 55);
        assert_eq!(s.x_of(10), 1.0);
        assert_eq!(s.y_of(4), 2.0);
        // z = a exactly with these two singletons.
        for j in 0..5 {
            for i in 0..11 {
                assert!((s.at(i, j) - s.x_of(i)).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn a_held_input_where_no_rule_fires_gives_nan_drawn_grey() {
        let s = Surface::compute(&engine(), &spec(0.0)).unwrap();
        assert!(s.values.iter().all(|v| v.is_nan()));
        assert_eq!(s.colour(s.at(0, 0)), [128, 128, 128]);
        assert!(s.contours(&[0.5])[0].segments.is_empty());
    }

    #[test]
    fn a_contour_of_a_plane_is_the_straight_line_at_its_level() {
        let s = Surface::compute(&engine(), &spec(0.5)).unwrap();
        let c = &s.contours(&[0.35])[0];
        assert_eq!(c.segments.len(), 4, "one segment per row of cells");
        for seg in &c.segments {
            for p in seg {
                assert!((p[0] - 0.35).abs() < 1e-12, "{p:?}");
            }
        }
    }

    #[test]
    fn bad_specs_are_refused() {
        let mut bad = spec(0.5);
        bad.y = 0;
        assert!(Surface::compute(&engine(), &bad).is_err());
        bad = spec(0.5);
        bad.output = 3;
        assert!(Surface::compute(&engine(), &bad).is_err());
    }

    #[test]
    fn the_colour_scale_spans_the_output_range() {
        let s = Surface::compute(&engine(), &spec(0.5)).unwrap();
        assert_eq!(s.colour(0.0), [68, 1, 84]);
        assert_eq!(s.colour(1.0), [253, 231, 37]);
        assert_eq!(s.rgba().len(), 11 * 5 * 4);
    }
}
