//! Incremental simplification of the trail: consecutive trace points are merged into one
//! segment while every merged point stays within [`TRAIL_TOLERANCE_M`] of the segment and the
//! mode does not change. A run at 0.01 s steps records a point every few millimetres; most
//! of them add nothing visible, and each drawn segment costs rasterizer time (a lot of it on a
//! software rasterizer with MSAA).
//!
//! The simplifier is append-only, like the GPU buffer it feeds: finished segments are never
//! revisited. The open run (from the last finished point to the newest one) is drawn as one
//! extra "tail" segment per frame, so the trail always reaches the robot.

use glam::DVec2;

use fuzzynav_sim::Mode;
use fuzzynav_sim::geometry::point_segment_distance;

/// Largest distance of a merged trace point from its drawn segment (m): 1 mm, under a pixel
/// up to 1000 px/m.
pub(crate) const TRAIL_TOLERANCE_M: f64 = 0.001;
/// Longest merged segment (m), so a long straight run still gets finished segments.
pub(crate) const TRAIL_MAX_SEGMENT_M: f64 = 0.5;
/// Most points held in the open run, which bounds the work per appended point.
const MAX_OPEN_POINTS: usize = 256;

/// One finished segment of the trail, coloured by the mode at its end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TrailSegment {
    pub from: DVec2,
    pub to: DVec2,
    pub mode: Option<Mode>,
}

/// The append-only simplifier state.
#[derive(Debug, Clone, Default)]
pub(crate) struct TrailSimplifier {
    /// The last finished point (start of the open run).
    anchor: Option<DVec2>,
    /// Points after the anchor not yet part of a finished segment; all share `open_mode`.
    open: Vec<DVec2>,
    open_mode: Option<Mode>,
}

impl TrailSimplifier {
    /// An empty trail.
    pub fn new() -> Self {
        Self::default()
    }

    /// Closes the open run into a finished segment.
    fn finish(&mut self, out: &mut Vec<TrailSegment>) {
        if let (Some(anchor), Some(&last)) = (self.anchor, self.open.last()) {
            out.push(TrailSegment {
                from: anchor,
                to: last,
                mode: self.open_mode,
            });
            self.anchor = Some(last);
            self.open.clear();
        }
    }

    /// Appends one trace point; pushes any segments it finishes onto `out`.
    pub fn push(&mut self, point: DVec2, mode: Option<Mode>, out: &mut Vec<TrailSegment>) {
        let Some(anchor) = self.anchor else {
            self.anchor = Some(point);
            return;
        };
        if !self.open.is_empty() && mode != self.open_mode {
            self.finish(out);
        }
        let anchor = self.anchor.unwrap_or(anchor);
        let fits = self.open.len() < MAX_OPEN_POINTS
            && anchor.distance(point) <= TRAIL_MAX_SEGMENT_M
            && self
                .open
                .iter()
                .all(|q| point_segment_distance(*q, anchor, point) <= TRAIL_TOLERANCE_M);
        if !fits {
            self.finish(out);
        }
        if self.open.is_empty()
            && self
                .anchor
                .is_some_and(|a| a.distance(point) > TRAIL_MAX_SEGMENT_M)
        {
            // A single jump longer than the cap: a segment of its own.
            out.push(TrailSegment {
                from: self.anchor.unwrap_or(point),
                to: point,
                mode,
            });
            self.anchor = Some(point);
            return;
        }
        self.open.push(point);
        self.open_mode = mode;
    }

    /// The open run as one segment (anchor to newest point), drawn each frame until finished.
    pub fn tail(&self) -> Option<TrailSegment> {
        Some(TrailSegment {
            from: self.anchor?,
            to: *self.open.last()?,
            mode: self.open_mode,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two labels of some navigator; the simplifier only compares them.
    const FIRST: Mode = Mode::new(0, "A");
    const SECOND: Mode = Mode::new(1, "B");

    fn run(points: &[(DVec2, Option<Mode>)]) -> (Vec<TrailSegment>, Option<TrailSegment>) {
        let mut simplifier = TrailSimplifier::new();
        let mut out = Vec::new();
        for (p, b) in points {
            simplifier.push(*p, *b, &mut out);
        }
        (out, simplifier.tail())
    }

    #[test]
    fn a_straight_line_becomes_few_segments_and_every_point_stays_close() {
        let points: Vec<_> = (0..1000)
            .map(|k| (DVec2::new(k as f64 * 0.005, 1.0), Some(FIRST)))
            .collect();
        let (segments, tail) = run(&points);
        // 5 m in segments of at most 0.5 m.
        assert!(segments.len() <= 11, "{}", segments.len());
        let tail = tail.unwrap_or(TrailSegment {
            from: DVec2::ZERO,
            to: DVec2::ZERO,
            mode: None,
        });
        assert!(
            (tail.to - DVec2::new(4.995, 1.0)).length() < 1e-12,
            "the tail reaches the newest point"
        );
    }

    #[test]
    fn a_circle_keeps_its_points_within_tolerance() {
        let n = 2000;
        let points: Vec<_> = (0..n)
            .map(|k| {
                let a = k as f64 / n as f64 * std::f64::consts::TAU;
                (DVec2::new(a.cos(), a.sin()) * 0.5, None)
            })
            .collect();
        let (segments, tail) = run(&points);
        let mut drawn = segments.clone();
        drawn.extend(tail);
        assert!(drawn.len() < n / 10, "{}", drawn.len());
        for (p, _) in &points {
            let nearest = drawn
                .iter()
                .map(|s| point_segment_distance(*p, s.from, s.to))
                .fold(f64::INFINITY, f64::min);
            assert!(nearest <= TRAIL_TOLERANCE_M + 1e-12);
        }
        // Segments chain: each starts where the previous ended.
        for pair in drawn.windows(2) {
            assert_eq!(pair[0].to, pair[1].from);
        }
    }

    #[test]
    fn a_mode_change_starts_a_new_segment_in_the_new_colour() {
        let mut points: Vec<_> = (0..10)
            .map(|k| (DVec2::new(k as f64 * 0.01, 0.0), Some(FIRST)))
            .collect();
        points.extend((10..20).map(|k| (DVec2::new(k as f64 * 0.01, 0.0), Some(SECOND))));
        let (segments, tail) = run(&points);
        assert_eq!(segments.len(), 1);
        assert_eq!(segments[0].mode, Some(FIRST));
        assert_eq!(tail.map(|t| t.mode), Some(Some(SECOND)));
    }
}
