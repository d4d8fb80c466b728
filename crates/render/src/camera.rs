//! The 2D camera: which part of the world is shown in which part of the target. The one camera
//! of the product: the renderer draws through it in device pixels, the window pans, zooms and
//! picks through it in egui points, and [`Camera::scaled`] turns one into the other.
//!
//! World coordinates are metres with +y up; screen coordinates are pixels (or points) from the
//! target's top-left corner with +y down. The camera is a uniform scale (`pixels_per_metre`)
//! about a world centre, so lines extruded by a fixed number of pixels stay readable at any
//! zoom.

use glam::DVec2;

/// Smallest and largest zoom the camera accepts (pixels per metre), so a runaway scroll wheel
/// can never produce a degenerate (zero or infinite) transform.
pub(crate) const ZOOM_LIMITS: (f64, f64) = (1.0, 100_000.0);

/// A pan-and-zoom view of the world onto a rectangular viewport.
///
/// ```
/// use fuzzynav_render::Camera;
/// use glam::DVec2;
///
/// // The paper's 12x8 m arena on a 1280x800 image with 20 px free on each side.
/// let mut camera = Camera::fit(DVec2::ZERO, DVec2::new(12.0, 8.0), DVec2::new(1280.0, 800.0), 20.0);
/// let corner = camera.screen_from_world(DVec2::new(0.0, 8.0)); // top-left of the arena
/// assert!((corner.y - 20.0).abs() < 1e-9);
/// // Zooming at a pixel keeps the world point under it in place.
/// let under_cursor = camera.world_from_screen(DVec2::new(400.0, 300.0));
/// camera.zoom_at(DVec2::new(400.0, 300.0), 2.0);
/// assert!((camera.world_from_screen(DVec2::new(400.0, 300.0)) - under_cursor).length() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// The world point shown at the centre of the viewport (m).
    pub center_in_world: DVec2,
    /// Scale from metres to pixels.
    pub pixels_per_metre: f64,
    /// Top-left corner of the viewport inside the render target (px). Zero for a full target.
    pub viewport_origin: DVec2,
    /// Width and height of the viewport (px).
    pub viewport_size: DVec2,
}

impl Camera {
    /// A camera that shows the world box `[min, max]` as large as possible inside a viewport of
    /// `viewport_size` pixels, keeping `margin_px` free on every side; the usual start view.
    pub fn fit(min: DVec2, max: DVec2, viewport_size: DVec2, margin_px: f64) -> Self {
        Self::fit_with_insets(min, max, viewport_size, [margin_px; 4])
    }

    /// Like [`Camera::fit`] with a separate free space on each side, `[left, top, right,
    /// bottom]` in pixels (e.g. a taller bottom inset keeps the legend strip clear).
    pub(crate) fn fit_with_insets(
        min: DVec2,
        max: DVec2,
        viewport_size: DVec2,
        insets: [f64; 4],
    ) -> Self {
        let [left, top, right, bottom] = insets;
        let extent = (max - min).max(DVec2::splat(1e-6));
        let usable =
            (viewport_size - DVec2::new(left + right, top + bottom)).max(DVec2::splat(1.0));
        let pixels_per_metre = (usable.x / extent.x)
            .min(usable.y / extent.y)
            .clamp(ZOOM_LIMITS.0, ZOOM_LIMITS.1);
        // Put the box centre at the centre of the usable rectangle.
        let usable_center_in_screen = DVec2::new(left + usable.x * 0.5, top + usable.y * 0.5);
        let shift = usable_center_in_screen - viewport_size * 0.5;
        let box_center = (min + max) * 0.5;
        Self {
            center_in_world: box_center - DVec2::new(shift.x, -shift.y) / pixels_per_metre,
            pixels_per_metre,
            viewport_origin: DVec2::ZERO,
            viewport_size,
        }
    }

    /// A camera centred on `center_in_world` at a given zoom, e.g. a close-up on the robot.
    pub fn centered(center_in_world: DVec2, pixels_per_metre: f64, viewport_size: DVec2) -> Self {
        Self {
            center_in_world,
            pixels_per_metre: pixels_per_metre.clamp(ZOOM_LIMITS.0, ZOOM_LIMITS.1),
            viewport_origin: DVec2::ZERO,
            viewport_size,
        }
    }

    /// Maps a world point (m, +y up) to a target pixel (px, +y down, viewport offset included).
    pub fn screen_from_world(&self, point_in_world: DVec2) -> DVec2 {
        let relative = (point_in_world - self.center_in_world) * self.pixels_per_metre;
        self.viewport_origin + self.viewport_size * 0.5 + DVec2::new(relative.x, -relative.y)
    }

    /// The inverse of [`Camera::screen_from_world`]: which world point is under a pixel.
    pub fn world_from_screen(&self, point_in_screen: DVec2) -> DVec2 {
        let relative = point_in_screen - self.viewport_origin - self.viewport_size * 0.5;
        self.center_in_world + DVec2::new(relative.x, -relative.y) / self.pixels_per_metre
    }

    /// Moves the view by a drag of `delta` screen units: the world follows the pointer.
    pub fn pan(&mut self, delta: DVec2) {
        self.center_in_world -= DVec2::new(delta.x, -delta.y) / self.pixels_per_metre;
    }

    /// Puts the viewport at `origin` with `size` (screen units), keeping centre and zoom: the
    /// window's scene rectangle moves and resizes with its panels.
    pub fn set_viewport(&mut self, origin: DVec2, size: DVec2) {
        self.viewport_origin = origin;
        self.viewport_size = size;
    }

    /// Shows the world box `[min, max]` whole in the current viewport at 95 % of its size
    /// (the window's Fit), centred.
    pub fn frame(&mut self, min: DVec2, max: DVec2) {
        let size = (max - min).max(DVec2::splat(1e-3));
        let scale = (self.viewport_size / size).min_element() * 0.95;
        if scale.is_finite() && scale > 0.0 {
            self.pixels_per_metre = scale.clamp(ZOOM_LIMITS.0, ZOOM_LIMITS.1);
        }
        self.center_in_world = (min + max) * 0.5;
    }

    /// The same view with every screen length multiplied by `factor`: the window's camera is
    /// in egui points, and `scaled(pixels_per_point)` is the renderer's pixel camera.
    pub fn scaled(&self, factor: f64) -> Camera {
        Camera {
            center_in_world: self.center_in_world,
            pixels_per_metre: self.pixels_per_metre * factor,
            viewport_origin: self.viewport_origin * factor,
            viewport_size: self.viewport_size * factor,
        }
    }

    /// Multiplies the zoom by `factor` keeping the world point under `anchor_in_screen` fixed,
    /// as a scroll wheel over the scene should.
    pub fn zoom_at(&mut self, anchor_in_screen: DVec2, factor: f64) {
        if !factor.is_finite() || factor <= 0.0 {
            return;
        }
        let anchor_in_world = self.world_from_screen(anchor_in_screen);
        self.pixels_per_metre =
            (self.pixels_per_metre * factor).clamp(ZOOM_LIMITS.0, ZOOM_LIMITS.1);
        let moved_in_screen = self.screen_from_world(anchor_in_world);
        self.pan(anchor_in_screen - moved_in_screen);
    }

    /// The world box visible in the viewport, `(min, max)`.
    pub(crate) fn visible_world(&self) -> (DVec2, DVec2) {
        let half = self.viewport_size * 0.5 / self.pixels_per_metre;
        (self.center_in_world - half, self.center_in_world + half)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn screen_and_world_are_inverse() {
        let camera = Camera::fit(
            DVec2::ZERO,
            DVec2::new(12.0, 8.0),
            DVec2::new(1280.0, 800.0),
            20.0,
        );
        for p in [
            DVec2::new(0.0, 0.0),
            DVec2::new(12.0, 8.0),
            DVec2::new(3.3, -1.5),
        ] {
            let back = camera.world_from_screen(camera.screen_from_world(p));
            assert!((back - p).length() < 1e-9);
        }
        // +y world is up on screen.
        let low = camera.screen_from_world(DVec2::new(6.0, 0.0));
        let high = camera.screen_from_world(DVec2::new(6.0, 8.0));
        assert!(high.y < low.y);
    }

    #[test]
    fn fit_keeps_the_margin() {
        let camera = Camera::fit(
            DVec2::ZERO,
            DVec2::new(12.0, 8.0),
            DVec2::new(1280.0, 800.0),
            20.0,
        );
        let top_left = camera.screen_from_world(DVec2::new(0.0, 8.0));
        let bottom_right = camera.screen_from_world(DVec2::new(12.0, 0.0));
        assert!(top_left.x >= 19.999 && top_left.y >= 19.999);
        assert!(bottom_right.x <= 1260.001 && bottom_right.y <= 780.001);
        // The limiting axis touches the margin exactly.
        assert!((top_left.y - 20.0).abs() < 1e-9);
    }

    #[test]
    fn zoom_keeps_the_anchor_fixed() {
        let mut camera = Camera::fit(
            DVec2::ZERO,
            DVec2::new(12.0, 8.0),
            DVec2::new(1280.0, 800.0),
            20.0,
        );
        let anchor = DVec2::new(300.0, 200.0);
        let before = camera.world_from_screen(anchor);
        camera.zoom_at(anchor, 2.5);
        let after = camera.world_from_screen(anchor);
        assert!((before - after).length() < 1e-9);
        camera.pan(DVec2::new(10.0, 0.0));
        assert!(
            (camera.world_from_screen(anchor + DVec2::new(10.0, 0.0)) - before).length() < 1e-9
        );
    }

    #[test]
    fn frame_shows_the_whole_box_inside_a_moved_viewport() {
        let mut camera = Camera::centered(DVec2::new(6.0, 4.0), 60.0, DVec2::ZERO);
        camera.set_viewport(DVec2::new(100.0, 50.0), DVec2::new(800.0, 600.0));
        camera.frame(DVec2::ZERO, DVec2::new(12.0, 8.0));
        for corner in [DVec2::ZERO, DVec2::new(12.0, 8.0)] {
            let s = camera.screen_from_world(corner);
            assert!(s.x >= 100.0 && s.x <= 900.0, "{s}");
            assert!(s.y >= 50.0 && s.y <= 650.0, "{s}");
        }
        assert!((camera.pixels_per_metre - 800.0 / 12.0 * 0.95).abs() < 1e-9);
    }

    #[test]
    fn a_scaled_camera_lands_every_point_at_the_scaled_position() {
        let mut camera = Camera::centered(DVec2::new(2.0, 3.0), 50.0, DVec2::new(640.0, 400.0));
        camera.set_viewport(DVec2::new(230.0, 30.0), DVec2::new(640.0, 400.0));
        let pixels = camera.scaled(1.5);
        for p in [DVec2::ZERO, DVec2::new(5.0, -1.0)] {
            let a = camera.screen_from_world(p) * 1.5;
            assert!((pixels.screen_from_world(p) - a).length() < 1e-9);
        }
    }
}
