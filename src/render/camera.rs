//! The camera both renderers share (paper section 4's offline and real-time renders must agree):
//! its frame from the scene settings, the ray through a film position, and the fixed sample
//! pattern inside a pixel. The GPU renderer uploads the same frame as uniforms.

use glam::{Vec2, Vec3};

use crate::render::scene::{Projection, RenderSettings};

/// Camera position and axes, and how film positions map to rays (the GPU renderer takes the
/// same frame as uniforms).
pub(crate) struct CameraFrame {
    pub(crate) eye: Vec3,
    pub(crate) forward: Vec3,
    pub(crate) right: Vec3,
    pub(crate) up: Vec3,
    /// World units per pixel on the image plane through the origin (orthographic) or at unit
    /// distance (perspective).
    pub(crate) pixel_size: f32,
    pub(crate) centre: Vec2,
    pub(crate) perspective: bool,
}

impl CameraFrame {
    pub(crate) fn new(settings: &RenderSettings) -> Self {
        let camera = &settings.camera;
        let toward_camera = camera.direction();
        let forward = -toward_camera;
        // Looking straight down, world up is degenerate: use -z as the image's up then.
        let world_up = if forward.cross(Vec3::Y).length_squared() < 1e-8 {
            Vec3::NEG_Z
        } else {
            Vec3::Y
        };
        let right = forward.cross(world_up).normalize();
        let up = right.cross(forward);
        let short_side = settings.width.min(settings.height) as f32;
        let (eye, pixel_size, perspective) = match camera.projection {
            Projection::Orthographic => (
                toward_camera * 10.0,
                2.0 * camera.half_extent / short_side,
                false,
            ),
            Projection::Perspective { vertical_fov_deg } => {
                let half_angle = vertical_fov_deg.to_radians() * 0.5;
                // A sphere of radius `half_extent` at this distance spans the field of view.
                let distance = camera.half_extent / half_angle.sin();
                (
                    toward_camera * distance,
                    2.0 * half_angle.tan() / short_side,
                    true,
                )
            }
        };
        Self {
            eye,
            forward,
            right,
            up,
            pixel_size,
            centre: Vec2::new(settings.width as f32, settings.height as f32) * 0.5,
            perspective,
        }
    }

    /// The ray through a film position (in pixels, top-left origin).
    pub(crate) fn ray(&self, film: Vec2) -> (Vec3, Vec3) {
        let offset = (film - self.centre) * self.pixel_size;
        let across = self.right * offset.x - self.up * offset.y;
        if self.perspective {
            (self.eye, (self.forward + across).normalize())
        } else {
            (self.eye + across, self.forward)
        }
    }
}

/// Sample positions inside a pixel: the R2 low-discrepancy sequence (Roberts 2018), fixed, so
/// renders are reproducible; one sample sits at the pixel centre.
pub(crate) fn sample_offsets(count: u32) -> Vec<Vec2> {
    if count == 1 {
        return vec![Vec2::splat(0.5)];
    }
    // 1 / g and 1 / g^2 for the plastic number g, the generalized golden ratio in 2D.
    const ALPHA: Vec2 = Vec2::new(0.754_877_7, 0.569_840_3);
    (0..count)
        .map(|i| (Vec2::splat(0.5) + ALPHA * i as f32).fract())
        .collect()
}
