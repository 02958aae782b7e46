//! What to render: one material on a sphere or a plane, a camera, lights, a BRDF. No general
//! scene graph: a material preview needs none.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::brdf::BrdfModel;
use crate::error::{Error, Result};
use crate::lookup::{AboveMax, Technique};

/// The object the material is put on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum SceneKind {
    /// A unit sphere at the origin, seen from the front.
    #[default]
    Sphere,
    /// A 2x2 square in the y = 0 plane, seen at an angle.
    Plane,
}

/// How the camera projects.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum Projection {
    Orthographic,
    Perspective { vertical_fov_deg: f32 },
}

/// A camera orbiting the origin at `elevation_deg` above the material's plane and `azimuth_deg`
/// around its normal, both as [`direction_from_angles`] counts them (the default, -90, stands at
/// the image's bottom edge, where the sphere's front faces), framing `half_extent` units around
/// the origin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    pub projection: Projection,
    pub elevation_deg: f32,
    pub azimuth_deg: f32,
    pub half_extent: f32,
}

/// The camera's default azimuth: from the image's bottom edge (the capture's -y), so the plane
/// is seen upright and the sphere's front faces it.
pub const FRONT_AZIMUTH_DEG: f32 = -90.0;

impl Camera {
    /// The default view of a scene: the sphere from the front, the plane from 35 degrees.
    pub fn for_scene(scene: SceneKind) -> Self {
        Self {
            projection: Projection::Orthographic,
            elevation_deg: match scene {
                SceneKind::Sphere => 0.0,
                SceneKind::Plane => 35.0,
            },
            azimuth_deg: FRONT_AZIMUTH_DEG,
            half_extent: 1.08,
        }
    }

    /// Unit vector from the origin toward the camera.
    pub fn direction(&self) -> Vec3 {
        direction_from_angles(self.elevation_deg, self.azimuth_deg)
    }
}

/// The default light's azimuth: 30 degrees to the right of the default camera, so the sphere's
/// front is lit and its shading still shows the light's side.
pub const DEFAULT_LIGHT_AZIMUTH_DEG: f32 = FRONT_AZIMUTH_DEG + 30.0;

/// The scene's one angle convention, the capture's (`dirs.lp`): `elevation_deg` above the
/// material's plane, `azimuth_deg` counter-clockwise around its normal seen from above, from the
/// image's +x (0: from the right edge, 90: from the top edge, -90: from the bottom edge, where
/// the default camera stands). The world is y-up with the plane's material at y = 0: the
/// image's x is world +x and its y (up the image) is world -z. So a `dirs.lp` row's angles
/// light the plane, seen from straight above, as that photograph was lit; on the sphere each
/// point's tangent frame carries the image's axes the same way.
pub fn direction_from_angles(elevation_deg: f32, azimuth_deg: f32) -> Vec3 {
    let (elevation, azimuth) = (elevation_deg.to_radians(), azimuth_deg.to_radians());
    Vec3::new(
        elevation.cos() * azimuth.cos(),
        elevation.sin(),
        -elevation.cos() * azimuth.sin(),
    )
}

/// The angles of a direction (need not be unit length) in [`direction_from_angles`]'s
/// convention, in degrees: elevation in [-90, 90], azimuth in [-180, 180]. Zero gives zeros.
pub fn angles_of_direction(direction: Vec3) -> (f32, f32) {
    let unit = direction.normalize_or_zero();
    let elevation = unit.y.clamp(-1.0, 1.0).asin().to_degrees();
    let azimuth = (-unit.z).atan2(unit.x).to_degrees();
    (elevation, azimuth)
}

/// A light source.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum Light {
    /// A distant light from `direction` (toward the light), arriving with `radiance`.
    Directional { direction: Vec3, radiance: Vec3 },
    /// A point light at `position` with `intensity`; radiance falls off as 1 / d^2.
    Point { position: Vec3, intensity: Vec3 },
}

impl Light {
    /// A white distant light of unit intensity from the given angles (see
    /// [`direction_from_angles`]).
    pub fn directional(elevation_deg: f32, azimuth_deg: f32) -> Self {
        Light::Directional {
            direction: direction_from_angles(elevation_deg, azimuth_deg),
            radiance: Vec3::ONE,
        }
    }

    /// A white distant light of `intensity` from the given angles; the angles and the intensity
    /// must be finite, the intensity non-negative.
    pub fn directional_with_intensity(
        elevation_deg: f32,
        azimuth_deg: f32,
        intensity: f32,
    ) -> Result<Self> {
        crate::values::check_elevation("light elevation", elevation_deg)?;
        crate::values::check_azimuth("light azimuth", azimuth_deg)?;
        Ok(Light::Directional {
            direction: direction_from_angles(elevation_deg, azimuth_deg),
            radiance: light_intensity(intensity)?,
        })
    }

    /// The light's vector (a distant light's direction, a point light's position) and its
    /// colour (radiance or intensity).
    pub fn vector_and_colour(&self) -> (Vec3, Vec3) {
        match *self {
            Light::Directional {
                direction,
                radiance,
            } => (direction, radiance),
            Light::Point {
                position,
                intensity,
            } => (position, intensity),
        }
    }

    /// Direction toward the light and the radiance arriving at `position`.
    pub fn arriving_at(&self, position: Vec3) -> (Vec3, Vec3) {
        match *self {
            Light::Directional {
                direction,
                radiance,
            } => (direction.normalize_or_zero(), radiance),
            Light::Point {
                position: light_position,
                intensity,
            } => {
                let offset = light_position - position;
                let distance_squared = offset.length_squared().max(1e-8);
                (
                    offset / distance_squared.sqrt(),
                    intensity / distance_squared,
                )
            }
        }
    }
}

/// The syntax the command line takes for a light.
pub const LIGHT_SYNTAX: &str =
    "directional:ELEVATION_DEG,AZIMUTH_DEG[,INTENSITY] | point:X,Y,Z[,INTENSITY]";

impl std::str::FromStr for Light {
    type Err = Error;

    /// Parses `directional:45,30` or `point:0,3,2,5` (white light of the given intensity).
    fn from_str(text: &str) -> Result<Self> {
        let invalid = || Error::parameter("light", text, LIGHT_SYNTAX);
        let (kind, numbers) = text.split_once(':').ok_or_else(invalid)?;
        let numbers: Vec<f32> = numbers
            .split(',')
            .map(|n| {
                // A number that overflows f32 (1e300) parses to infinity: named as such
                // rather than as bad syntax.
                let value = n.trim().parse::<f32>().map_err(|_| invalid())?;
                if !value.is_finite() {
                    return Err(Error::parameter(
                        "light",
                        text,
                        format!(
                            "finite numbers within +-{:e} ({} is not); {LIGHT_SYNTAX}",
                            f32::MAX,
                            n.trim()
                        ),
                    ));
                }
                Ok(value)
            })
            .collect::<Result<_>>()?;
        let intensity = |index: usize| numbers.get(index).copied().unwrap_or(1.0);
        match (kind.trim(), numbers.len()) {
            ("directional", 2 | 3) => {
                Light::directional_with_intensity(numbers[0], numbers[1], intensity(2))
            }
            ("point", 3 | 4) => Ok(Light::Point {
                position: Vec3::new(numbers[0], numbers[1], numbers[2]),
                intensity: light_intensity(intensity(3))?,
            }),
            _ => Err(invalid()),
        }
    }
}

/// The brightest light (radiance or intensity per channel) a render accepts: far beyond any
/// exposure a preview needs, and far enough below f32's range that no shading overflows it.
pub const MAX_LIGHT_INTENSITY: f32 = 1e6;
pub use crate::values::MAX_RHO;

/// A white light's colour from its intensity, which must be finite and non-negative.
fn light_intensity(value: f32) -> Result<Vec3> {
    if !(value.is_finite() && (0.0..=MAX_LIGHT_INTENSITY).contains(&value)) {
        return Err(Error::parameter(
            "light intensity",
            value,
            format!("0 to {MAX_LIGHT_INTENSITY:e}"),
        ));
    }
    Ok(Vec3::splat(value))
}

impl Light {
    /// Checks a light read from a file or built by hand: a finite, non-zero vector and a colour
    /// in 0..=[`MAX_LIGHT_INTENSITY`].
    pub fn validate(&self) -> Result<()> {
        let (vector, colour) = self.vector_and_colour();
        if !vector.is_finite() || vector.abs().max_element() > 1e6 {
            return Err(Error::parameter(
                "light direction or position",
                vector,
                "finite coordinates within 1e6",
            ));
        }
        if matches!(self, Light::Directional { .. }) && vector.length() < 1e-6 {
            return Err(Error::parameter(
                "light direction",
                vector,
                "a non-zero vector",
            ));
        }
        if !(colour.is_finite()
            && colour.min_element() >= 0.0
            && colour.max_element() <= MAX_LIGHT_INTENSITY)
        {
            return Err(Error::parameter(
                "light colour",
                colour,
                format!("each channel from 0 to {MAX_LIGHT_INTENSITY:e}"),
            ));
        }
        Ok(())
    }
}

/// Everything a renderer needs besides the material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    pub samples_per_pixel: u32,
    pub scene: SceneKind,
    pub camera: Camera,
    pub lights: Vec<Light>,
    #[serde(with = "crate::serde_text")]
    pub brdf: BrdfModel,
    pub technique: Technique,
    pub above_max: AboveMax,
    /// The shade factor of Eq. 2; `None` takes the map's own.
    pub rho: Option<f32>,
    /// How often the material repeats across the object (around the sphere's equator).
    pub uv_repeat: f32,
    /// Linear radiance where no object is hit.
    pub background: Vec3,
    /// r's factor by the light's azimuth in the tangent frame, at evenly spaced azimuths from
    /// 0 (see [`azimuth_gain`](crate::brdf::capture_fit::azimuth_gain)): the capture's own
    /// brightness by azimuth, which `--brdf capture` brings; empty for none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub light_azimuth_gains: Vec<f32>,
    /// GPU only: read each pixel's footprint from the layers' mip chains. The CPU reference
    /// reads the full-resolution layers and antialiases by supersampling.
    #[serde(default)]
    pub mipmaps: bool,
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            width: 512,
            height: 512,
            samples_per_pixel: 4,
            scene: SceneKind::Sphere,
            camera: Camera::for_scene(SceneKind::Sphere),
            lights: vec![Light::directional(45.0, DEFAULT_LIGHT_AZIMUTH_DEG)],
            brdf: BrdfModel::default(),
            technique: Technique::LookupWithR,
            above_max: AboveMax::Scale,
            rho: None,
            uv_repeat: 2.0,
            background: Vec3::splat(0.02),
            light_azimuth_gains: Vec::new(),
            mipmaps: false,
        }
    }
}

/// The largest image side a renderer accepts.
pub const MAX_IMAGE_SIDE: u32 = 16384;
/// The most azimuth gains a render takes (the GPU preview's uniforms hold this many).
pub const MAX_AZIMUTH_GAINS: usize = 24;
/// The most samples per pixel.
pub const MAX_SAMPLES_PER_PIXEL: u32 = 1024;

impl RenderSettings {
    /// Checks sizes, sample counts and factors once, where the settings are used.
    pub fn validate(&self) -> Result<()> {
        if !(1..=MAX_IMAGE_SIDE).contains(&self.width)
            || !(1..=MAX_IMAGE_SIDE).contains(&self.height)
        {
            return Err(Error::parameter(
                "image size",
                format!("{}x{}", self.width, self.height),
                format!("each side in 1..={MAX_IMAGE_SIDE}"),
            ));
        }
        // The image and a read-back copy of it.
        crate::memory_budget::check_fits(
            format_args!("a {}x{} render", self.width, self.height),
            crate::memory_budget::grid_bytes(self.width, self.height, 2, 16),
        )?;
        if !(1..=MAX_SAMPLES_PER_PIXEL).contains(&self.samples_per_pixel) {
            return Err(Error::parameter(
                "samples per pixel",
                self.samples_per_pixel,
                format!("1..={MAX_SAMPLES_PER_PIXEL}"),
            ));
        }
        let gains = &self.light_azimuth_gains;
        if gains.len() > MAX_AZIMUTH_GAINS
            || gains
                .iter()
                .any(|g| !(g.is_finite() && *g > 0.0 && *g <= MAX_RHO))
        {
            return Err(Error::parameter(
                "light azimuth gains",
                format!("{gains:?}"),
                format!("at most {MAX_AZIMUTH_GAINS} positive finite factors up to {MAX_RHO:e}"),
            ));
        }
        // Beyond 1e4 repeats a texel is far below a pixel, and uv * repeat loses the texel
        // position in f32 long before it overflows (`--repeat 1e38` did, after the render).
        if !(self.uv_repeat.is_finite() && self.uv_repeat > 0.0 && self.uv_repeat <= 1e4) {
            return Err(Error::parameter(
                "uv repeat",
                self.uv_repeat,
                "a positive number, at most 1e4",
            ));
        }
        if let Some(rho) = self.rho {
            crate::values::check_rho(rho)?;
        }
        let camera = &self.camera;
        crate::values::check_elevation("view elevation", camera.elevation_deg)?;
        if !camera.azimuth_deg.is_finite() {
            return Err(Error::parameter(
                "view azimuth",
                camera.azimuth_deg,
                "a finite angle in degrees",
            ));
        }
        if !(camera.half_extent.is_finite()
            && camera.half_extent > 1e-3
            && camera.half_extent < 1e3)
        {
            return Err(Error::parameter(
                "camera extent",
                camera.half_extent,
                "between 0.001 and 1000 units",
            ));
        }
        if !(self.background.is_finite() && self.background.min_element() >= 0.0) {
            return Err(Error::parameter(
                "background",
                self.background,
                "finite non-negative radiance",
            ));
        }
        for light in &self.lights {
            light.validate()?;
        }
        if let Projection::Perspective { vertical_fov_deg } = self.camera.projection {
            if !(1.0..=150.0).contains(&vertical_fov_deg) {
                return Err(Error::parameter(
                    "field of view",
                    vertical_fov_deg,
                    "1 to 150 degrees",
                ));
            }
        }
        if self.lights.is_empty() {
            return Err(Error::parameter("light count", 0, "at least one light"));
        }
        self.brdf.validate()
    }
}
