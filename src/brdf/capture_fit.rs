//! The capture's own BRDF (beyond the paper, which leaves rho and f_r to the artist): the
//! photographs measure how bright the material gets at each light elevation, seen from straight
//! above, a_i against theta_i. Eq. 2 reads r = rho * f_r * cos(theta_i) as that brightness, so
//! the BRDF and rho that best give a_i back are the ones the material was photographed with; a
//! render under a photograph's light with them picks the layer of that photograph's brightness.
//!
//! The fit is a diffuse term plus one of the renderer's lobes (modified Phong or Blinn-Phong, an
//! exponent from a grid, the two weights by non-negative least squares), or Lambert alone
//! where a lobe does not earn its keep. Each a_i is weighted by its brightness plus a floor, so
//! the dim, low-light photographs count as much as the bright ones, relatively.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use super::{BlinnPhong, BrdfModel, Lambert, ModifiedPhong};
use crate::capture::LightDirection;

/// A BRDF and rho fitted to a capture's average radiances.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaptureBrdf {
    #[serde(with = "crate::serde_text")]
    pub brdf: BrdfModel,
    /// The shade factor of Eq. 2 that goes with it.
    pub rho: f32,
    /// Where the photographs' brightness depends on the light's azimuth too (a lamp that is
    /// brighter on one side of a dome, a tilted object): r's factor at [`AZIMUTH_GAINS`]
    /// azimuths evenly spaced from 0 (the capture's convention), their mean 1, linear between
    /// them around the circle ([`azimuth_gain`]); empty where the azimuth does not matter or
    /// the lights do not go round.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub azimuth_gains: Vec<f32>,
    /// RMS of a_i - rho * gain * f_r * cos(theta_i) over the photographs, as a fraction of
    /// a_max.
    pub residual: f64,
}

impl CaptureBrdf {
    /// Checks a fit read from a file (a compressed map's metadata): rho in the range every
    /// command takes, no more gains than a fit makes, each positive and finite, a finite
    /// residual. The message says what disagrees.
    pub fn check(&self) -> std::result::Result<(), String> {
        crate::values::check_rho(self.rho).map_err(|e| format!("the capture's BRDF: {e}"))?;
        let gains = &self.azimuth_gains;
        if !(gains.is_empty() || gains.len() == AZIMUTH_GAINS)
            || gains
                .iter()
                .any(|g| !(g.is_finite() && *g > 0.0 && *g <= crate::values::MAX_RHO))
        {
            return Err(format!(
                "the capture's BRDF has {} azimuth gains {gains:?}: expected none or \
                 {AZIMUTH_GAINS} positive finite factors",
                gains.len()
            ));
        }
        if !(self.residual.is_finite() && self.residual >= 0.0) {
            return Err(format!(
                "the capture's BRDF has the residual {}: expected a finite RMS",
                self.residual
            ));
        }
        Ok(())
    }

    /// r = rho * gain * f_r * cos(theta_i) seen from straight above under `light` (capture
    /// angles): the average radiance the fit predicts for a photograph lit so.
    pub fn radiance_under(&self, light: LightDirection) -> f32 {
        let toward = light.to_vector();
        let gain = azimuth_gain(&self.azimuth_gains, light.azimuth_deg);
        self.rho * gain * self.brdf.evaluate(Vec3::Z, toward) * toward.z.max(0.0)
    }
}

/// The floor of the weights' brightness, as a fraction of a_max: below it a photograph counts
/// as if this bright, so a black one cannot take the whole fit.
const WEIGHT_FLOOR: f64 = 0.05;
/// A lobe is kept only where it lowers the weighted residual below this fraction of Lambert's.
const LOBE_GAIN: f64 = 0.9;
/// Lobe exponents tried: geometric from 1 to 2000.
const EXPONENTS: usize = 64;
/// Azimuths of the gains around the circle.
pub const AZIMUTH_GAINS: usize = 8;
/// Azimuth gains are kept only where they lower the weighted residual below this fraction.
const AZIMUTH_GAIN_KEEP: f64 = 0.8;
/// Rounds of (gains, then the BRDF under them).
const GAIN_ROUNDS: usize = 4;

/// One photograph as the fit sees it: its light, a_i and its weight.
#[derive(Debug, Clone, Copy)]
struct Sample {
    light: Vec3,
    azimuth_deg: Option<f32>,
    radiance: f64,
    weight: f64,
}

/// r's factor at `azimuth_deg` from gains at evenly spaced azimuths from 0, linear between the
/// two around it (1 without gains). The renderers multiply r by it.
pub fn azimuth_gain(gains: &[f32], azimuth_deg: f32) -> f32 {
    let count = gains.len();
    if count == 0 || !azimuth_deg.is_finite() {
        return 1.0;
    }
    let position = azimuth_deg.rem_euclid(360.0) / (360.0 / count as f32);
    let lower = (position.floor() as usize).min(count - 1);
    let weight = position - lower as f32;
    gains[lower] + (gains[(lower + 1) % count] - gains[lower]) * weight
}

/// The BRDF and rho of a capture from its photographs' light elevations, azimuths (empty where
/// not known) and average radiances; `None` where nothing can be fitted (no photograph above
/// the horizon, or every one black). With one elevation only, or two, the lobe cannot be told
/// from the diffuse term: Lambert.
pub fn fit_capture_brdf(
    elevations_deg: &[f32],
    azimuths_deg: &[f32],
    radiances: &[f64],
) -> Option<CaptureBrdf> {
    let a_max = radiances
        .iter()
        .copied()
        .filter(|r| r.is_finite())
        .fold(0.0f64, f64::max);
    if a_max <= 0.0 {
        return None;
    }
    let samples: Vec<Sample> = elevations_deg
        .iter()
        .zip(radiances)
        .enumerate()
        .filter(|(_, (e, r))| e.is_finite() && **e > 0.0 && r.is_finite())
        .map(|(index, (&elevation_deg, &radiance))| {
            let light = LightDirection {
                elevation_deg: elevation_deg.min(90.0),
                azimuth_deg: 0.0,
            }
            .to_vector();
            let radiance = radiance.max(0.0);
            Sample {
                light,
                azimuth_deg: azimuths_deg.get(index).copied().filter(|a| a.is_finite()),
                radiance,
                weight: (radiance + WEIGHT_FLOOR * a_max).powi(-2),
            }
        })
        .collect();
    if samples.is_empty() {
        return None;
    }
    let isotropic = fit_isotropic(&samples);
    let mut best = (isotropic, Vec::new());
    if let Some(gains) = fit_with_gains(&samples, isotropic) {
        if gains.0.weighted_error < AZIMUTH_GAIN_KEEP * isotropic.weighted_error {
            best = gains;
        }
    }
    let (fit, gains) = best;
    let rho = fit.diffuse + fit.specular;
    if !(rho.is_finite() && rho > 0.0) {
        return None;
    }
    let brdf = fit
        .model
        .with_weights(fit.diffuse / rho, fit.specular / rho);
    let squared: f64 = samples
        .iter()
        .map(|s| {
            let gain = s.azimuth_deg.map_or(1.0, |a| azimuth_gain(&gains, a)) as f64;
            let predicted = rho * gain * brdf.evaluate(Vec3::Z, s.light) as f64 * s.light.z as f64;
            (s.radiance - predicted).powi(2)
        })
        .sum();
    Some(CaptureBrdf {
        brdf,
        rho: rho as f32,
        azimuth_gains: gains,
        residual: (squared / samples.len() as f64).sqrt() / a_max,
    })
}

/// The best of Lambert and the lobes over the exponent grid, by weighted error.
fn fit_isotropic(samples: &[Sample]) -> WeightFit {
    let lambert = fit_weights(samples, BrdfModel::Lambert(Lambert { albedo: 1.0 }));
    let mut distinct: Vec<f32> = samples.iter().map(|s| s.light.z).collect();
    distinct.sort_by(f32::total_cmp);
    distinct.dedup_by(|a, b| (*a - *b).abs() < 1e-4);
    let mut best = lambert;
    if distinct.len() >= 3 {
        for index in 0..EXPONENTS {
            let exponent = 2000f32.powf(index as f32 / (EXPONENTS - 1) as f32);
            for lobe in [
                BrdfModel::ModifiedPhong(ModifiedPhong {
                    diffuse: 1.0,
                    specular: 1.0,
                    exponent,
                }),
                BrdfModel::BlinnPhong(BlinnPhong {
                    diffuse: 1.0,
                    specular: 1.0,
                    exponent,
                }),
            ] {
                let fit = fit_weights(samples, lobe);
                if fit.weighted_error < best.weighted_error
                    && fit.weighted_error < LOBE_GAIN * lambert.weighted_error
                {
                    best = fit;
                }
            }
        }
    }
    best
}

/// Alternating rounds from the isotropic fit: the gains that best scale its prediction, then
/// the BRDF refitted to the radiances divided by them; `None` where the lights do not reach
/// half the gains' azimuths (an arc, a half dome: the rest would be guesses).
fn fit_with_gains(samples: &[Sample], isotropic: WeightFit) -> Option<(WeightFit, Vec<f32>)> {
    let count = AZIMUTH_GAINS;
    let mut reached = [false; AZIMUTH_GAINS];
    for azimuth in samples.iter().filter_map(|s| s.azimuth_deg) {
        let position = azimuth.rem_euclid(360.0) / (360.0 / count as f32);
        reached[(position.round() as usize) % count] = true;
    }
    if reached.iter().filter(|&&r| r).count() * 2 < count {
        return None;
    }
    let mut fit = isotropic;
    let mut gains = vec![1.0f32; count];
    for _ in 0..GAIN_ROUNDS {
        let predicted = |s: &Sample| {
            let lobes = fit.model.lobes(Vec3::Z, s.light);
            (fit.diffuse * lobes.diffuse as f64 + fit.specular * lobes.specular as f64)
                * s.light.z as f64
        };
        gains = fit_gains(samples, predicted)?;
        // Radiances under the gains: w (a - g p)^2 = w g^2 (a / g - p)^2.
        let adjusted: Vec<Sample> = samples
            .iter()
            .map(|s| {
                let gain = s.azimuth_deg.map_or(1.0, |a| azimuth_gain(&gains, a)) as f64;
                Sample {
                    radiance: s.radiance / gain,
                    weight: s.weight * gain * gain,
                    ..*s
                }
            })
            .collect();
        fit = fit_isotropic(&adjusted);
    }
    Some((fit, gains))
}

/// The gains g_k, mean 1, that minimize sum w_i (a_i - p_i gain(phi_i))^2 with a penalty on
/// neighbours that differ (so an azimuth with few lights borrows from both sides).
fn fit_gains(samples: &[Sample], predicted: impl Fn(&Sample) -> f64) -> Option<Vec<f32>> {
    let count = AZIMUTH_GAINS;
    let mut normal = vec![vec![0.0f64; count]; count];
    let mut right = vec![0.0f64; count];
    for s in samples {
        let Some(azimuth) = s.azimuth_deg else {
            continue;
        };
        let p = predicted(s);
        let position = azimuth.rem_euclid(360.0) / (360.0 / count as f32);
        let lower = (position.floor() as usize).min(count - 1);
        let upper = (lower + 1) % count;
        let weight = (position - lower as f32) as f64;
        let basis = [(lower, 1.0 - weight), (upper, weight)];
        for &(k, bk) in &basis {
            right[k] += s.weight * s.radiance * p * bk;
            for &(l, bl) in &basis {
                normal[k][l] += s.weight * p * p * bk * bl;
            }
        }
    }
    let scale = (0..count).map(|k| normal[k][k]).sum::<f64>() / count as f64;
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    let (smooth, anchor) = (0.1 * scale, 0.01 * scale);
    for k in 0..count {
        let next = (k + 1) % count;
        normal[k][k] += smooth + anchor;
        normal[next][next] += smooth;
        normal[k][next] -= smooth;
        normal[next][k] -= smooth;
        right[k] += anchor;
    }
    let gains = crate::dense_solve::solve(normal, &right)?;
    let mean = gains.iter().sum::<f64>() / count as f64;
    if !(mean.is_finite() && mean > 0.0) || gains.iter().any(|g| !g.is_finite() || *g <= 0.0) {
        return None;
    }
    Some(gains.iter().map(|g| (g / mean) as f32).collect())
}

/// A model's two weights (rho * k_d and rho * k_s, or rho * albedo for Lambert) fitted to the
/// samples, and the weighted squared error left.
#[derive(Debug, Clone, Copy)]
struct WeightFit {
    model: BrdfModel,
    diffuse: f64,
    specular: f64,
    weighted_error: f64,
}

/// Non-negative weighted least squares of a_i against the model's diffuse and specular terms
/// (each at weight 1) times cos(theta_i): the 2x2 normal equations, and where they give a
/// negative weight, the better of the two one-term fits.
fn fit_weights(samples: &[Sample], model: BrdfModel) -> WeightFit {
    let terms: Vec<(f64, f64)> = samples
        .iter()
        .map(|s| {
            let lobes = model.lobes(Vec3::Z, s.light);
            let cos = s.light.z as f64;
            (lobes.diffuse as f64 * cos, lobes.specular as f64 * cos)
        })
        .collect();
    let error = |diffuse: f64, specular: f64| -> f64 {
        samples
            .iter()
            .zip(&terms)
            .map(|(s, (d, l))| s.weight * (s.radiance - diffuse * d - specular * l).powi(2))
            .sum()
    };
    let (mut dd, mut dl, mut ll, mut da, mut la) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (s, (d, l)) in samples.iter().zip(&terms) {
        dd += s.weight * d * d;
        dl += s.weight * d * l;
        ll += s.weight * l * l;
        da += s.weight * d * s.radiance;
        la += s.weight * l * s.radiance;
    }
    let one_term = |numerator: f64, denominator: f64| {
        if denominator > 0.0 {
            (numerator / denominator).max(0.0)
        } else {
            0.0
        }
    };
    let mut candidates = vec![(one_term(da, dd), 0.0), (0.0, one_term(la, ll))];
    let determinant = dd * ll - dl * dl;
    if determinant > 1e-12 * dd * ll {
        let diffuse = (da * ll - la * dl) / determinant;
        let specular = (la * dd - da * dl) / determinant;
        if diffuse >= 0.0 && specular >= 0.0 {
            candidates.push((diffuse, specular));
        }
    }
    let (diffuse, specular, weighted_error) = candidates
        .into_iter()
        .map(|(d, l)| (d, l, error(d, l)))
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .expect("two one-term candidates");
    WeightFit {
        model,
        diffuse,
        specular,
        weighted_error,
    }
}

impl BrdfModel {
    /// The model with its diffuse and specular weights set (Lambert's albedo from the first).
    fn with_weights(&self, diffuse: f64, specular: f64) -> BrdfModel {
        let (diffuse, specular) = (diffuse as f32, specular as f32);
        match *self {
            BrdfModel::Lambert(_) => BrdfModel::Lambert(Lambert { albedo: 1.0 }),
            BrdfModel::ModifiedPhong(m) => BrdfModel::ModifiedPhong(ModifiedPhong {
                diffuse,
                specular,
                ..m
            }),
            BrdfModel::BlinnPhong(m) => BrdfModel::BlinnPhong(BlinnPhong {
                diffuse,
                specular,
                ..m
            }),
            BrdfModel::Ggx(m) => BrdfModel::Ggx(m),
        }
    }
}

/// A BRDF as a user names it: one of the models, or `capture`, the one fitted to the
/// photographs the material was made from (with its rho).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BrdfChoice {
    Capture,
    Model(BrdfModel),
}

impl BrdfChoice {
    /// The model, the rho it brings (`None`: the caller's or the map's own) and the azimuth
    /// gains (empty: none) for `source`; `capture` of a material that does not know its
    /// photographs is an error that says so.
    pub fn resolve(
        &self,
        source: &dyn crate::shading_map::ShadingSource,
    ) -> crate::error::Result<(BrdfModel, Option<f32>, Vec<f32>)> {
        match *self {
            BrdfChoice::Model(model) => Ok((model, None, Vec::new())),
            BrdfChoice::Capture => source
                .capture_brdf()
                .map(|fit| (fit.brdf, Some(fit.rho), fit.azimuth_gains))
                .ok_or_else(|| {
                    crate::error::Error::parameter(
                        "BRDF",
                        "capture",
                        "a material that keeps its photographs' radiances (a map from `build`, \
                         or one compressed from it since the capture's BRDF is stored), or a \
                         named model",
                    )
                }),
        }
    }
}

impl std::fmt::Display for BrdfChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BrdfChoice::Capture => f.write_str("capture"),
            BrdfChoice::Model(model) => model.fmt(f),
        }
    }
}

impl std::str::FromStr for BrdfChoice {
    type Err = crate::error::Error;

    fn from_str(text: &str) -> crate::error::Result<Self> {
        if text.trim().eq_ignore_ascii_case("capture") {
            return Ok(BrdfChoice::Capture);
        }
        text.parse().map(BrdfChoice::Model)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn radiances_of(brdf: BrdfModel, rho: f32, elevations: &[f32]) -> Vec<f64> {
        elevations
            .iter()
            .map(|&e| {
                let light = LightDirection {
                    elevation_deg: e,
                    azimuth_deg: 0.0,
                }
                .to_vector();
                (rho * brdf.evaluate(Vec3::Z, light) * light.z) as f64
            })
            .collect()
    }

    const ELEVATIONS: [f32; 9] = [5.0, 15.0, 25.0, 35.0, 45.0, 55.0, 65.0, 75.0, 85.0];

    #[test]
    fn a_lambertian_capture_fits_lambert_and_its_rho() {
        let radiances = radiances_of(
            BrdfModel::Lambert(Lambert { albedo: 1.0 }),
            0.7,
            &ELEVATIONS,
        );
        let fit = fit_capture_brdf(&ELEVATIONS, &[], &radiances).unwrap();
        assert_eq!(fit.brdf.name(), "lambert");
        assert!((fit.rho - 0.7).abs() < 1e-4, "{fit:?}");
        assert!(fit.residual < 1e-5, "{fit:?}");
    }

    #[test]
    fn a_shiny_capture_fits_a_lobe_that_gives_its_radiances_back() {
        let truth: BrdfModel = "phong:exponent=30,diffuse=0.5,specular=0.5"
            .parse()
            .unwrap();
        let radiances = radiances_of(truth, 2.0, &ELEVATIONS);
        let fit = fit_capture_brdf(&ELEVATIONS, &[], &radiances).unwrap();
        assert_ne!(fit.brdf.name(), "lambert", "{fit:?}");
        assert!(fit.residual < 0.02, "{fit:?}");
        fit.brdf.validate().unwrap();
        let lambert = fit_capture_brdf(&ELEVATIONS[4..6], &[], &radiances[4..6]).unwrap();
        assert_eq!(
            lambert.brdf.name(),
            "lambert",
            "two elevations cannot show a lobe"
        );
    }

    /// A dome whose lamps are brighter on one side: the gains give it back, the isotropic part
    /// stays Lambert with the mean brightness; an arc gets no gains.
    #[test]
    fn a_dome_brighter_on_one_side_fits_azimuth_gains() {
        let (mut elevations, mut azimuths, mut radiances) = (vec![], vec![], vec![]);
        for &elevation in &ELEVATIONS {
            for k in 0..12 {
                let azimuth = k as f32 * 30.0 + elevation;
                let light = LightDirection {
                    elevation_deg: elevation,
                    azimuth_deg: azimuth,
                }
                .to_vector();
                let side = 1.0 + 0.5 * (azimuth - 60.0).to_radians().cos();
                elevations.push(elevation);
                azimuths.push(azimuth);
                radiances.push((0.8 / std::f32::consts::PI * light.z * side) as f64);
            }
        }
        let fit = fit_capture_brdf(&elevations, &azimuths, &radiances).unwrap();
        assert_eq!(fit.azimuth_gains.len(), AZIMUTH_GAINS, "{fit:?}");
        let (bright, dark) = (
            azimuth_gain(&fit.azimuth_gains, 60.0),
            azimuth_gain(&fit.azimuth_gains, 240.0),
        );
        assert!(
            (bright - 1.5).abs() < 0.1 && (dark - 0.5).abs() < 0.1,
            "{fit:?}"
        );
        assert!(fit.residual < 0.03, "{fit:?}");
        let isotropic = fit_capture_brdf(&elevations, &[], &radiances).unwrap();
        assert!(isotropic.azimuth_gains.is_empty() && isotropic.residual > 3.0 * fit.residual);
        let arc = vec![0.0; elevations.len()];
        assert!(fit_capture_brdf(&elevations, &arc, &radiances)
            .unwrap()
            .azimuth_gains
            .is_empty());
        assert_eq!(azimuth_gain(&[], 10.0), 1.0);
        assert_eq!(azimuth_gain(&[1.0, 3.0], 90.0), 2.0);
        assert_eq!(azimuth_gain(&[1.0, 3.0], 270.0), 2.0);
    }

    #[test]
    fn hard_captures_give_finite_fits_or_none() {
        assert!(fit_capture_brdf(&ELEVATIONS, &[], &[0.0; 9]).is_none());
        assert!(fit_capture_brdf(&[-10.0, 0.0], &[], &[1.0, 1.0]).is_none());
        assert!(fit_capture_brdf(&[], &[], &[]).is_none());
        let mut one_bright = vec![1e-6; 9];
        one_bright[4] = 1e5;
        let mut with_nan = radiances_of(
            BrdfModel::Lambert(Lambert { albedo: 1.0 }),
            1.0,
            &ELEVATIONS,
        );
        with_nan[2] = f64::NAN;
        for radiances in [one_bright, with_nan, vec![1.0; 9]] {
            let fit = fit_capture_brdf(&ELEVATIONS, &[], &radiances).unwrap();
            assert!(
                fit.rho.is_finite() && fit.rho > 0.0 && fit.residual.is_finite(),
                "{fit:?}"
            );
            fit.brdf.validate().unwrap();
        }
        let grazing = fit_capture_brdf(&[0.01, 90.0], &[], &[1e-9, 1.0]).unwrap();
        assert!(grazing.rho.is_finite(), "{grazing:?}");
    }
}
