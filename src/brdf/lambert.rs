//! Lambert's perfectly diffuse reflector (Lambert 1760): f_r = albedo / pi.

use std::f32::consts::PI;

/// Diffuse reflection with `albedo` in [0, 1] (the share of light reflected).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lambert {
    pub albedo: f32,
}

impl Default for Lambert {
    fn default() -> Self {
        Self { albedo: 1.0 }
    }
}

impl Lambert {
    pub fn evaluate(&self) -> f32 {
        self.albedo / PI
    }
}
