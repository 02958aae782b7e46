//! The two RTI standards a shading map is compared with, per pixel and channel a linear
//! combination of functions of the light direction fitted by least squares over a whole dome:
//! - the polynomial texture map (Malzbender, Gelb, Wolters, SIGGRAPH 2001): a biquadratic in the
//!   light's (l_u, l_v), six coefficients;
//! - hemispherical harmonics (Gautron, Krivanek, Pattanaik, Bouatouch, EGSR 2004): the
//!   spherical harmonics of the hemisphere shifted onto the whole sphere (cos theta -> 2 cos
//!   theta - 1), orders 3 and 4 (9 and 16 coefficients), as RTI viewers store them.
//!
//! Only the functions' span matters to a least-squares fit, so the harmonics' normalization
//! constants are left out.

use glam::{DVec3, Vec3};
use rayon::prelude::*;

use crate::capture::{CapturedImage, LightDirection};
use crate::dense_solve::invert;
use crate::error::{Error, Result};
use crate::linear_image::LinearImage;

/// Which functions of the light a [`LightBasisMap`] combines.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LightBasis {
    /// The PTM's l_u^2, l_v^2, l_u l_v, l_u, l_v, 1.
    Polynomial,
    /// Hemispherical harmonics of bands 0 to `order` - 1: order^2 functions.
    Hemispherical { order: usize },
}

impl LightBasis {
    /// How many coefficients per texel and channel.
    pub fn count(self) -> usize {
        match self {
            LightBasis::Polynomial => 6,
            LightBasis::Hemispherical { order } => order * order,
        }
    }

    /// The name the evaluation's tables use.
    pub fn name(self) -> String {
        match self {
            LightBasis::Polynomial => "PTM".into(),
            LightBasis::Hemispherical { order } => format!("HSH {}", order * order),
        }
    }

    /// The functions' values for `light`.
    pub fn terms(self, light: LightDirection) -> Vec<f64> {
        let vector = light.to_vector().as_dvec3();
        match self {
            LightBasis::Polynomial => {
                let (u, v) = (vector.x, vector.y);
                vec![u * u, v * v, u * v, u, v, 1.0]
            }
            LightBasis::Hemispherical { order } => {
                // The hemisphere's cos theta in [0, 1] stretched over the sphere's [-1, 1].
                let x = (2.0 * vector.z.clamp(0.0, 1.0) - 1.0).clamp(-1.0, 1.0);
                let azimuth = vector.y.atan2(vector.x);
                let mut terms = Vec::with_capacity(order * order);
                for band in 0..order {
                    for m in -(band as i64)..=band as i64 {
                        let legendre = associated_legendre(band, m.unsigned_abs() as usize, x);
                        let around = match m {
                            0 => 1.0,
                            m if m > 0 => (m as f64 * azimuth).cos(),
                            m => (-m as f64 * azimuth).sin(),
                        };
                        terms.push(legendre * around);
                    }
                }
                terms
            }
        }
    }
}

/// P_l^m(x) by the standard recurrences (without the Condon-Shortley phase, which a fit does
/// not see): P_m^m from (1 - x^2)^(m/2), then upward in l.
fn associated_legendre(l: usize, m: usize, x: f64) -> f64 {
    let root = (1.0 - x * x).max(0.0).sqrt();
    let mut p_mm = 1.0;
    for k in 0..m {
        p_mm *= (2 * k + 1) as f64 * root;
    }
    if l == m {
        return p_mm;
    }
    let mut p_previous = p_mm;
    let mut p_current = x * (2 * m + 1) as f64 * p_mm;
    for band in m + 2..=l {
        let next = (x * (2 * band - 1) as f64 * p_current - (band + m - 1) as f64 * p_previous)
            / (band - m) as f64;
        p_previous = p_current;
        p_current = next;
    }
    p_current
}

/// Coefficients of `basis` per texel and channel.
#[derive(Debug, Clone)]
pub struct LightBasisMap {
    pub basis: LightBasis,
    pub width: u32,
    pub height: u32,
    coefficients: Vec<Vec<DVec3>>,
}

impl LightBasisMap {
    /// Fits the map to the training images by least squares. Every texel shares the lights, so
    /// the normal matrix is inverted once; it needs lights that fix every coefficient (a single
    /// arc of elevations does not: its azimuthal terms are undetermined).
    pub fn fit(training: &[&CapturedImage], basis: LightBasis) -> Result<Self> {
        let count = basis.count();
        let rows: Vec<Vec<f64>> = training.iter().map(|i| basis.terms(i.light)).collect();
        let mut normal = vec![vec![0.0f64; count]; count];
        for terms in &rows {
            for (row, a) in normal.iter_mut().zip(terms) {
                for (cell, b) in row.iter_mut().zip(terms) {
                    *cell += a * b;
                }
            }
        }
        let inverse = invert(normal).ok_or_else(|| {
            Error::parameter(
                "light basis lights",
                format!("{} lights for the {}", training.len(), basis.name()),
                format!(
                    "at least {count} lights spread over the dome (an arc alone fixes too few \
                     terms)"
                ),
            )
        })?;
        // Each function's weight per training image: the pseudo-inverse's rows.
        let weights: Vec<Vec<f64>> = rows
            .iter()
            .map(|terms| {
                inverse
                    .iter()
                    .map(|row| row.iter().zip(terms).map(|(a, b)| a * b).sum())
                    .collect()
            })
            .collect();
        let (width, height) = (training[0].image.width, training[0].image.height);
        let coefficients = (0..width as usize * height as usize)
            .into_par_iter()
            .map(|texel| {
                let mut sums = vec![DVec3::ZERO; count];
                for (image, weight) in training.iter().zip(&weights) {
                    let value = image.image.pixels[texel].as_dvec3();
                    for (sum, w) in sums.iter_mut().zip(weight) {
                        *sum += value * *w;
                    }
                }
                sums
            })
            .collect();
        Ok(Self {
            basis,
            width,
            height,
            coefficients,
        })
    }

    /// The image the map predicts under `light`; negative values (a fit's undershoot) read
    /// black.
    pub fn predict(&self, light: LightDirection) -> LinearImage {
        let terms = self.basis.terms(light);
        let mut image = LinearImage::new(self.width, self.height);
        for (pixel, sums) in image.pixels.iter_mut().zip(&self.coefficients) {
            let value: DVec3 = sums.iter().zip(&terms).map(|(s, t)| *s * *t).sum();
            *pixel = value.as_vec3().max(Vec3::ZERO);
        }
        image
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evaluation::test_images::{captured, light};

    /// A dome of `rings` elevations times `around` azimuths.
    fn dome(
        rings: &[f32],
        around: usize,
        truth: impl Fn(LightDirection) -> Vec3,
    ) -> Vec<CapturedImage> {
        rings
            .iter()
            .enumerate()
            .flat_map(|(ring, &e)| {
                (0..around)
                    .map(|k| {
                        let azimuth = (k as f32 + 0.5 * (ring % 2) as f32) * 360.0 / around as f32;
                        captured(light(e, azimuth), &truth)
                    })
                    .collect::<Vec<_>>()
            })
            .collect()
    }

    #[test]
    fn a_ptm_reproduces_a_biquadratic_exactly() {
        // Radiance that is itself a biquadratic in (l_u, l_v): the fit must recover it at a
        // light it never saw.
        let truth = |light: LightDirection| {
            let v = light.to_vector();
            Vec3::splat(0.3 + 0.2 * v.x - 0.1 * v.y + 0.15 * v.x * v.x + 0.05 * v.x * v.y)
        };
        let images = dome(&[20.0, 45.0, 70.0], 5, truth);
        let training: Vec<&CapturedImage> = images.iter().collect();
        let ptm = LightBasisMap::fit(&training, LightBasis::Polynomial).unwrap();
        let unseen = light(33.0, 100.0);
        let predicted = ptm.predict(unseen).pixels[4];
        assert!((predicted - truth(unseen)).abs().max_element() < 1e-5);
    }

    #[test]
    fn hemispherical_harmonics_reproduce_their_own_span_and_more_with_order() {
        // A lobe that no PTM holds exactly: the fourth order gives it back closer than the
        // third, and both closer than the PTM, at lights the fit never saw.
        let truth = |light: LightDirection| {
            let v = light.to_vector();
            Vec3::splat(0.1 + (v.z * 0.8 + v.x * 0.6).max(0.0).powi(3))
        };
        let images = dome(&[10.0, 25.0, 40.0, 55.0, 70.0, 85.0], 12, truth);
        let training: Vec<&CapturedImage> = images.iter().collect();
        let error = |basis: LightBasis| {
            let map = LightBasisMap::fit(&training, basis).unwrap();
            [(17.0, 50.0), (48.0, 200.0), (63.0, 300.0), (80.0, 10.0)]
                .iter()
                .map(|&(e, a)| {
                    (map.predict(light(e, a)).pixels[0] - truth(light(e, a)))
                        .x
                        .abs()
                })
                .fold(0.0f32, f32::max)
        };
        let (ptm, nine, sixteen) = (
            error(LightBasis::Polynomial),
            error(LightBasis::Hemispherical { order: 3 }),
            error(LightBasis::Hemispherical { order: 4 }),
        );
        assert!(
            sixteen < nine && sixteen < ptm,
            "PTM {ptm}, HSH 9 {nine}, HSH 16 {sixteen}"
        );
        // A combination of the fourth order's own functions is given back exactly, at a light
        // the fit never saw.
        let basis = LightBasis::Hemispherical { order: 4 };
        let own = move |light: LightDirection| {
            let sum: f64 = basis
                .terms(light)
                .iter()
                .enumerate()
                .map(|(k, t)| {
                    t * if k == 0 {
                        2.0
                    } else {
                        0.1 / ((k + 1) * (k + 1)) as f64
                    }
                })
                .sum();
            Vec3::splat(sum as f32)
        };
        let images = dome(&[10.0, 25.0, 40.0, 55.0, 70.0, 85.0], 12, own);
        let training: Vec<&CapturedImage> = images.iter().collect();
        let map = LightBasisMap::fit(&training, basis).unwrap();
        let unseen = light(33.0, 100.0);
        let (predicted, truth) = (map.predict(unseen).pixels[0], own(unseen));
        assert!(truth.x > 0.0, "{truth}");
        assert!(
            (predicted - truth).abs().max_element() < 1e-4,
            "{predicted} against {truth}"
        );
    }

    #[test]
    fn an_arc_alone_is_refused() {
        // Lights at one azimuth only: l_v is 0 throughout, so its terms are undetermined.
        let images: Vec<CapturedImage> =
            [10.0, 30.0, 50.0, 70.0, 80.0, 85.0, 88.0, 89.0, 60.0, 20.0]
                .map(|e| captured(light(e, 0.0), |_| Vec3::ONE))
                .into_iter()
                .collect();
        let training: Vec<&CapturedImage> = images.iter().collect();
        for basis in [
            LightBasis::Polynomial,
            LightBasis::Hemispherical { order: 3 },
        ] {
            let error = LightBasisMap::fit(&training, basis)
                .unwrap_err()
                .to_string();
            assert!(error.contains("spread over the dome"), "{error}");
        }
    }
}
