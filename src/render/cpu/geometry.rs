//! Ray intersection with the two preview objects, with texture coordinates and a tangent frame.

use std::f32::consts::PI;

use glam::{Vec2, Vec3};

use crate::render::scene::SceneKind;

/// A ray hit: where, the shading frame (tangent, bitangent, normal), texture coordinates.
#[derive(Debug, Clone, Copy)]
pub struct SurfaceHit {
    pub position: Vec3,
    pub tangent: Vec3,
    pub bitangent: Vec3,
    pub normal: Vec3,
    pub uv: Vec2,
}

impl SurfaceHit {
    /// A world direction in the local frame (z along the normal).
    pub fn to_local(&self, direction: Vec3) -> Vec3 {
        Vec3::new(
            direction.dot(self.tangent),
            direction.dot(self.bitangent),
            direction.dot(self.normal),
        )
    }
}

/// The first hit of the ray `origin + t * direction` (t > 0) with the scene's object.
pub fn intersect(
    scene: SceneKind,
    origin: Vec3,
    direction: Vec3,
    uv_repeat: f32,
) -> Option<SurfaceHit> {
    match scene {
        SceneKind::Sphere => intersect_sphere(origin, direction, uv_repeat),
        SceneKind::Plane => intersect_plane(origin, direction, uv_repeat),
    }
}

/// The unit sphere at the origin. u runs once around the equator (longitude), v from the north
/// pole to the south pole; v repeats half as often, so texels are square at the equator. The
/// middle of the image (u = 0.5) faces the default camera (+z) at every repeat, so a map that
/// does not tile shows its edges, and u's jump, at the back (longitude 180), not down the
/// front.
fn intersect_sphere(origin: Vec3, direction: Vec3, uv_repeat: f32) -> Option<SurfaceHit> {
    // |o + t d|^2 = 1 with |d| = 1: t^2 + 2 (o . d) t + |o|^2 - 1 = 0.
    let half_b = origin.dot(direction);
    let c = origin.length_squared() - 1.0;
    let discriminant = half_b * half_b - c;
    if discriminant < 0.0 {
        return None;
    }
    let root = discriminant.sqrt();
    let t = if -half_b - root > 0.0 {
        -half_b - root
    } else {
        -half_b + root
    };
    if t <= 0.0 {
        return None;
    }
    let normal = (origin + t * direction).normalize();
    let longitude = normal.x.atan2(normal.z);
    let colatitude = normal.y.clamp(-1.0, 1.0).acos();
    // d(position)/d(longitude), normalized: (cos, 0, -sin) of the longitude, from the normal
    // without trigonometry. Undefined exactly at the poles, where any horizontal tangent serves
    // an isotropic BRDF: (1, 0, 0), as atan2(0, 0) = 0 gives.
    let horizontal = (normal.x * normal.x + normal.z * normal.z).sqrt();
    let tangent = if horizontal > 0.0 {
        Vec3::new(normal.z / horizontal, 0.0, -normal.x / horizontal)
    } else {
        Vec3::X
    };
    let bitangent = normal.cross(tangent);
    Some(SurfaceHit {
        position: normal,
        tangent,
        bitangent,
        normal,
        uv: Vec2::new(
            longitude / (2.0 * PI) * uv_repeat + 0.5,
            colatitude / PI * uv_repeat * 0.5,
        ),
    })
}

/// The square [-1, 1]^2 in the y = 0 plane, normal +y, u along +x, v along +z.
fn intersect_plane(origin: Vec3, direction: Vec3, uv_repeat: f32) -> Option<SurfaceHit> {
    if direction.y.abs() < 1e-8 {
        return None;
    }
    let t = -origin.y / direction.y;
    if t <= 0.0 {
        return None;
    }
    let position = origin + t * direction;
    if position.x.abs() > 1.0 || position.z.abs() > 1.0 {
        return None;
    }
    Some(SurfaceHit {
        position,
        tangent: Vec3::X,
        bitangent: Vec3::NEG_Z,
        normal: Vec3::Y,
        uv: Vec2::new((position.x + 1.0) * 0.5, (position.z + 1.0) * 0.5) * uv_repeat,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_frames_are_orthonormal_and_right_handed() {
        for (x, y) in [(0.0, 0.0), (0.7, 0.1), (-0.3, 0.9), (0.0, 0.9999)] {
            let hit = intersect(SceneKind::Sphere, Vec3::new(x, y, 5.0), Vec3::NEG_Z, 1.0).unwrap();
            assert!((hit.tangent.length() - 1.0).abs() < 1e-5);
            assert!(hit.tangent.dot(hit.normal).abs() < 1e-5);
            assert!((hit.tangent.cross(hit.bitangent) - hit.normal).length() < 1e-4);
            assert!(hit.uv.is_finite());
        }
        assert!(intersect(
            SceneKind::Sphere,
            Vec3::new(1.01, 0.0, 5.0),
            Vec3::NEG_Z,
            1.0
        )
        .is_none());
    }

    #[test]
    fn the_plane_is_hit_inside_its_square_only() {
        let down = Vec3::new(0.0, -1.0, 0.0);
        let hit = intersect(SceneKind::Plane, Vec3::new(0.5, 2.0, -0.5), down, 2.0).unwrap();
        assert!((hit.uv - Vec2::new(1.5, 0.5)).length() < 1e-6);
        assert!(intersect(SceneKind::Plane, Vec3::new(1.5, 2.0, 0.0), down, 1.0).is_none());
        assert!(intersect(SceneKind::Plane, Vec3::new(0.0, 2.0, 0.0), Vec3::X, 1.0).is_none());
    }
}
