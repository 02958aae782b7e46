//! A periodic height field with albedo: the ground truth a procedural sample is made of.

use glam::Vec3;

/// Heights (in texels, so slopes and shadows need no extra scale) and linear albedo per texel,
/// periodic in both directions.
#[derive(Debug, Clone)]
pub struct Mesostructure {
    pub width: u32,
    pub height: u32,
    pub heights: Vec<f32>,
    pub albedo: Vec<Vec3>,
    /// Share of light reflected by a glossy lobe on top of the albedo.
    pub gloss: Vec<f32>,
}

impl Mesostructure {
    /// A `size` x `size` surface from each texel's (height, albedo, gloss), row by row.
    pub fn from_texels(size: u32, texel: impl Fn(u32, u32) -> (f32, Vec3, f32)) -> Self {
        let count = size as usize * size as usize;
        let (mut heights, mut albedo, mut gloss) = (
            Vec::with_capacity(count),
            Vec::with_capacity(count),
            Vec::with_capacity(count),
        );
        for y in 0..size {
            for x in 0..size {
                let (h, a, g) = texel(x, y);
                heights.push(h);
                albedo.push(a);
                gloss.push(g);
            }
        }
        Self {
            width: size,
            height: size,
            heights,
            albedo,
            gloss,
        }
    }

    /// Height at integer coordinates, wrapping around.
    pub fn height_at(&self, x: i64, y: i64) -> f32 {
        let x = x.rem_euclid(self.width as i64) as usize;
        let y = y.rem_euclid(self.height as i64) as usize;
        self.heights[y * self.width as usize + x]
    }

    /// Height at real coordinates, bilinear, wrapping around.
    pub fn height_bilinear(&self, x: f32, y: f32) -> f32 {
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let top = self.height_at(x0, y0) * (1.0 - fx) + self.height_at(x0 + 1, y0) * fx;
        let bottom = self.height_at(x0, y0 + 1) * (1.0 - fx) + self.height_at(x0 + 1, y0 + 1) * fx;
        top * (1.0 - fy) + bottom * fy
    }

    /// The surface normal from central differences (z up, image y down).
    pub fn normal_at(&self, x: i64, y: i64) -> Vec3 {
        let dx = (self.height_at(x + 1, y) - self.height_at(x - 1, y)) * 0.5;
        let dy = (self.height_at(x, y + 1) - self.height_at(x, y - 1)) * 0.5;
        Vec3::new(-dx, dy, 1.0).normalize()
    }

    /// The highest point, bounding how far a shadow ray must march.
    pub fn max_height(&self) -> f32 {
        self.heights.iter().cloned().fold(0.0, f32::max)
    }
}
