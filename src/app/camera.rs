//! The 2-D view of the central area: which world point is at the centre and how many screen
//! points one metre spans. World y points up, screen y points down. Pure maths so the editor's
//! pointer conversions and the tests share it.

use crate::sim::DVec2;

/// Closest and farthest zoom (screen points per metre).
pub const ZOOM_RANGE: (f64, f64) = (5.0, 2000.0);

/// Pan and zoom of the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// The world point (m) at the centre of the view.
    pub centre: DVec2,
    /// Screen points per metre.
    pub points_per_metre: f64,
}

impl Default for Camera {
    /// The paper's 12 × 8 m arena at 60 points per metre.
    fn default() -> Self {
        Camera {
            centre: DVec2::new(6.0, 4.0),
            points_per_metre: 60.0,
        }
    }
}

/// A screen rectangle in points: `min` top-left, `size` width and height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Viewport {
    /// Top-left corner (points).
    pub min: DVec2,
    /// Width and height (points).
    pub size: DVec2,
}

impl Viewport {
    fn centre(&self) -> DVec2 {
        self.min + self.size * 0.5
    }
}

impl Camera {
    /// Where world point `point_in_world` (m) lands on screen (points).
    pub fn screen_from_world(&self, viewport: Viewport, point_in_world: DVec2) -> DVec2 {
        let offset = (point_in_world - self.centre) * self.points_per_metre;
        viewport.centre() + DVec2::new(offset.x, -offset.y)
    }

    /// The world point (m) under screen point `point_on_screen`.
    pub fn world_from_screen(&self, viewport: Viewport, point_on_screen: DVec2) -> DVec2 {
        let offset = point_on_screen - viewport.centre();
        self.centre + DVec2::new(offset.x, -offset.y) / self.points_per_metre
    }

    /// Moves the view by a pointer drag of `delta_on_screen` points (the world follows).
    pub fn pan(&mut self, delta_on_screen: DVec2) {
        self.centre -= DVec2::new(delta_on_screen.x, -delta_on_screen.y) / self.points_per_metre;
    }

    /// Zooms by `factor` keeping the world point under `anchor_on_screen` where it is.
    pub fn zoom_at(&mut self, viewport: Viewport, anchor_on_screen: DVec2, factor: f64) {
        if !(factor.is_finite() && factor > 0.0) {
            return;
        }
        let anchor_in_world = self.world_from_screen(viewport, anchor_on_screen);
        self.points_per_metre = (self.points_per_metre * factor).clamp(ZOOM_RANGE.0, ZOOM_RANGE.1);
        let moved = self.world_from_screen(viewport, anchor_on_screen);
        self.centre += anchor_in_world - moved;
    }

    /// Shows the world box `[min, max]` whole, with a small margin.
    pub fn fit(&mut self, viewport: Viewport, min: DVec2, max: DVec2) {
        let size = (max - min).max(DVec2::splat(1e-3));
        let scale = (viewport.size / size).min_element() * 0.95;
        if scale.is_finite() && scale > 0.0 {
            self.points_per_metre = scale.clamp(ZOOM_RANGE.0, ZOOM_RANGE.1);
        }
        self.centre = (min + max) * 0.5;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const VIEW: Viewport = Viewport {
        min: DVec2::new(100.0, 50.0),
        size: DVec2::new(800.0, 600.0),
    };

    #[test]
    fn screen_and_world_round_trip_with_y_up() {
        let camera = Camera::default();
        let p = DVec2::new(3.5, 7.25);
        let s = camera.screen_from_world(VIEW, p);
        assert!((camera.world_from_screen(VIEW, s) - p).length() < 1e-12);
        let higher = camera.screen_from_world(VIEW, p + DVec2::Y);
        assert!(higher.y < s.y, "world up must be screen up");
    }

    #[test]
    fn zoom_keeps_the_point_under_the_cursor() {
        let mut camera = Camera::default();
        let cursor = DVec2::new(300.0, 200.0);
        let before = camera.world_from_screen(VIEW, cursor);
        camera.zoom_at(VIEW, cursor, 1.7);
        assert!((camera.world_from_screen(VIEW, cursor) - before).length() < 1e-9);
        assert!((camera.points_per_metre - 102.0).abs() < 1e-9);
    }

    #[test]
    fn pan_moves_the_world_with_the_pointer() {
        let mut camera = Camera::default();
        let p = DVec2::new(2.0, 2.0);
        let before = camera.screen_from_world(VIEW, p);
        camera.pan(DVec2::new(30.0, -10.0));
        let after = camera.screen_from_world(VIEW, p);
        assert!((after - before - DVec2::new(30.0, -10.0)).length() < 1e-9);
    }

    #[test]
    fn fit_shows_the_whole_box() {
        let mut camera = Camera::default();
        camera.fit(VIEW, DVec2::ZERO, DVec2::new(12.0, 8.0));
        for corner in [DVec2::ZERO, DVec2::new(12.0, 8.0)] {
            let s = camera.screen_from_world(VIEW, corner);
            assert!(s.x >= VIEW.min.x && s.x <= VIEW.min.x + VIEW.size.x);
            assert!(s.y >= VIEW.min.y && s.y <= VIEW.min.y + VIEW.size.y);
        }
    }
}
