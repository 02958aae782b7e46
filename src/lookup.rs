//! The lookup S(s, t, r) (paper section 4, Eq. 2 and 3) and the four lookup techniques that the
//! paper's Figure 6 compares.
//!
//! S reads the shading map at (s, t, layer = r / a_max * (N - 1)): bilinear in (s, t) with
//! wrap-around, linear between the two layers around `layer`. Renderers read every kind of map
//! (full or compressed) through [`ShadingSource`].

use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

use crate::brdf::BrdfModel;
use crate::linear_image::LUMINANCE_WEIGHTS;
use crate::shading_map::ShadingSource;

/// What to do where r exceeds a_max (paper section 4, "one special case").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum AboveMax {
    /// Use the brightest slice as it is.
    Clamp,
    /// Scale the brightest slice by r / a_max, so radiance keeps rising with r.
    #[default]
    Scale,
}

/// The lookup S(s, t, r): layer r / a_max * (N - 1), handled above a_max as `above`.
pub fn lookup(source: &dyn ShadingSource, uv: Vec2, r: f32, above: AboveMax) -> Vec3 {
    lookup_in(source, r, above, |layer| source.sample_layer(uv, layer))
}

/// The lookup with the light at `azimuth_deg` in the tangent frame (see
/// [`ShadingSource::sample_layer_toward`]): the paper's map ignores it, a map per sector of
/// azimuth reads the sectors around it.
pub fn lookup_toward(
    source: &dyn ShadingSource,
    uv: Vec2,
    r: f32,
    azimuth_deg: f32,
    above: AboveMax,
) -> Vec3 {
    lookup_in(source, r, above, |layer| {
        source.sample_layer_toward(uv, layer, azimuth_deg)
    })
}

/// S(r) with `sample(layer)` reading the map at one point.
fn lookup_in(
    source: &dyn ShadingSource,
    r: f32,
    above: AboveMax,
    sample: impl Fn(f32) -> Vec3,
) -> Vec3 {
    // NaN and negative r (a BRDF below the horizon) both read black.
    if r.is_nan() || r <= 0.0 {
        return Vec3::ZERO;
    }
    let a_max = source.a_max();
    let top = (source.slice_count() - 1) as f32;
    let layer = r / a_max * top;
    if layer < top {
        return sample(layer);
    }
    let brightest = sample(top);
    match above {
        AboveMax::Clamp => brightest,
        AboveMax::Scale => brightest * (r / a_max),
    }
}

/// The light's azimuth in the tangent frame, in degrees: counter-clockwise from x toward y.
pub fn light_azimuth_deg(light: Vec3) -> f32 {
    light.y.atan2(light.x).to_degrees()
}

/// The four techniques of the paper's Figure 6.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Technique {
    /// One slice used as a texture (the top slice divided by a_max, so its mean is 1), times
    /// r * L_i: plain texture mapping with a BRDF.
    #[cfg_attr(feature = "cli", value(name = "lit"))]
    LitTexture,
    /// The lookup done with the final radiance r * L_i instead of r, outside the integral of
    /// Eq. 3: depends on the light's intensity.
    #[cfg_attr(feature = "cli", value(name = "li"))]
    LookupWithLi,
    /// The layer chosen by the angle between light and normal (layer = (N-1) cos theta_i), the
    /// slice normalized by its own average radiance, then times r * L_i.
    #[cfg_attr(feature = "cli", value(name = "angular"))]
    Angular,
    /// The paper's method: S(r) times the light's intensity.
    #[default]
    #[cfg_attr(feature = "cli", value(name = "r"))]
    LookupWithR,
}

impl Technique {
    pub const ALL: [Technique; 4] = [
        Technique::LitTexture,
        Technique::LookupWithLi,
        Technique::Angular,
        Technique::LookupWithR,
    ];

    /// The name the command line uses.
    pub fn name(self) -> &'static str {
        match self {
            Technique::LitTexture => "lit",
            Technique::LookupWithLi => "li",
            Technique::Angular => "angular",
            Technique::LookupWithR => "r",
        }
    }
}

/// Everything a technique needs at one surface point for one light.
#[derive(Debug, Clone, Copy)]
pub struct ShadingPoint {
    pub uv: Vec2,
    /// Toward the viewer, local frame (z = normal), unit length.
    pub view: Vec3,
    /// Toward the light, local frame, unit length.
    pub light: Vec3,
    /// The light's radiance arriving at the point (colour times intensity).
    pub incident: Vec3,
}

/// The shade factor of Eq. 2 and the capture's gains by light azimuth (empty: none).
#[derive(Debug, Clone, Copy)]
pub struct Response<'a> {
    pub rho: f32,
    pub azimuth_gains: &'a [f32],
}

impl Response<'_> {
    /// rho alone, as the paper has it.
    pub fn rho(rho: f32) -> Response<'static> {
        Response {
            rho,
            azimuth_gains: &[],
        }
    }
}

/// Exit radiance toward the viewer from one light with one technique.
pub fn shade(
    source: &dyn ShadingSource,
    technique: Technique,
    brdf: &BrdfModel,
    response: &Response,
    above: AboveMax,
    point: &ShadingPoint,
) -> Vec3 {
    let cos_light = point.light.z;
    if cos_light <= 0.0 || point.view.z <= 0.0 {
        return Vec3::ZERO;
    }
    let azimuth = if source.reads_azimuth() || !response.azimuth_gains.is_empty() {
        light_azimuth_deg(point.light)
    } else {
        0.0
    };
    // Eq. 2: r = rho * f_r(w_o, w_i) * cos(theta_i), times the capture's gain by azimuth
    // where it has one.
    let gain = crate::brdf::capture_fit::azimuth_gain(response.azimuth_gains, azimuth);
    let r = response.rho * gain * brdf.evaluate(point.view, point.light) * cos_light;
    let a_max = source.a_max();
    let top = (source.slice_count() - 1) as f32;
    let lookup = |r: f32| lookup_toward(source, point.uv, r, azimuth, above);
    let sample_layer = |layer: f32| source.sample_layer_toward(point.uv, layer, azimuth);
    match technique {
        Technique::LookupWithR => lookup(r) * point.incident,
        Technique::LookupWithLi => {
            // A scalar lookup needs a scalar radiance: the light's luminance; its colour is
            // applied after.
            let intensity = point.incident.dot(LUMINANCE_WEIGHTS);
            if intensity <= 0.0 {
                return Vec3::ZERO;
            }
            lookup(r * intensity) * (point.incident / intensity)
        }
        Technique::LitTexture => sample_layer(top) / a_max * r * point.incident,
        Technique::Angular => {
            let layer = top * cos_light.min(1.0);
            // Slice 0 is black and S is linear below layer 1, so S(layer) / layer is S(1)
            // there: the normalized texture stays defined as the layer goes to zero.
            let texture = if layer < 1.0 {
                sample_layer(1.0) * (top / a_max)
            } else {
                sample_layer(layer) * (top / (a_max * layer))
            };
            texture * r * point.incident
        }
    }
}
