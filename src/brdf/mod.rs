//! BRDF models for the lookup (paper section 4, Eq. 2): any model gives r = rho * f_r * cos;
//! the user picks it freely, which decouples the BRDF from the captured mesostructure.
//!
//! All models are scalar: r selects a layer, and colour comes from the shading map. Directions
//! are in the local frame, z along the normal. The terms are in the same order as the WGSL
//! shaders that mirror them.

pub mod blinn_phong;
pub mod capture_fit;
pub mod ggx;
pub mod lambert;
pub mod modified_phong;

use std::fmt;
use std::str::FromStr;

use glam::Vec3;

pub use blinn_phong::BlinnPhong;
pub use capture_fit::{fit_capture_brdf, BrdfChoice, CaptureBrdf};
pub use ggx::Ggx;
pub use lambert::Lambert;
pub use modified_phong::ModifiedPhong;

use crate::error::{Error, Result};

/// One of the library's BRDF models with its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BrdfModel {
    Lambert(Lambert),
    ModifiedPhong(ModifiedPhong),
    BlinnPhong(BlinnPhong),
    Ggx(Ggx),
}

/// A BRDF's value split into its diffuse and specular terms.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Lobes {
    pub diffuse: f32,
    pub specular: f32,
}

/// A model without its parameters: what a shader pipeline is specialized for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BrdfKind {
    Lambert,
    ModifiedPhong,
    BlinnPhong,
    Ggx,
}

impl Default for BrdfModel {
    fn default() -> Self {
        BrdfModel::ModifiedPhong(ModifiedPhong::default())
    }
}

impl BrdfModel {
    /// f_r(view, light); zero when either direction is below the surface.
    pub fn evaluate(&self, view: Vec3, light: Vec3) -> f32 {
        let lobes = self.lobes(view, light);
        lobes.diffuse + lobes.specular
    }

    /// f_r(view, light) as its diffuse and specular terms, which sum to [`Self::evaluate`]; the
    /// ground truth tints the one by the albedo and scales the other by the gloss.
    pub fn lobes(&self, view: Vec3, light: Vec3) -> Lobes {
        if view.z <= 0.0 || light.z <= 0.0 {
            return Lobes::default();
        }
        match self {
            BrdfModel::Lambert(model) => Lobes {
                diffuse: model.evaluate(),
                specular: 0.0,
            },
            BrdfModel::ModifiedPhong(model) => model.lobes(view, light),
            BrdfModel::BlinnPhong(model) => model.lobes(view, light),
            BrdfModel::Ggx(model) => model.lobes(view, light),
        }
    }

    /// Which model it is.
    pub fn kind(&self) -> BrdfKind {
        match self {
            BrdfModel::Lambert(_) => BrdfKind::Lambert,
            BrdfModel::ModifiedPhong(_) => BrdfKind::ModifiedPhong,
            BrdfModel::BlinnPhong(_) => BrdfKind::BlinnPhong,
            BrdfModel::Ggx(_) => BrdfKind::Ggx,
        }
    }

    /// The model's name as the command line spells it.
    pub fn name(&self) -> &'static str {
        match self {
            BrdfModel::Lambert(_) => "lambert",
            BrdfModel::ModifiedPhong(_) => "phong",
            BrdfModel::BlinnPhong(_) => "blinn-phong",
            BrdfModel::Ggx(_) => "ggx",
        }
    }

    /// The parameters as (name, value) pairs, in the order `Display` prints them.
    pub fn parameters(&self) -> Vec<(&'static str, f32)> {
        match *self {
            BrdfModel::Lambert(m) => vec![("albedo", m.albedo)],
            BrdfModel::ModifiedPhong(m) => vec![
                ("exponent", m.exponent),
                ("diffuse", m.diffuse),
                ("specular", m.specular),
            ],
            BrdfModel::BlinnPhong(m) => vec![
                ("exponent", m.exponent),
                ("diffuse", m.diffuse),
                ("specular", m.specular),
            ],
            BrdfModel::Ggx(m) => vec![
                ("roughness", m.roughness),
                ("f0", m.f0),
                ("diffuse", m.diffuse),
            ],
        }
    }

    /// The model with one parameter changed, checked: an editor's slider goes through this.
    pub fn with_parameter(&self, name: &str, value: f32) -> Result<Self> {
        let mut changed = *self;
        if !changed.set_parameter(name, value) {
            return Err(Error::parameter(
                "BRDF parameter",
                name,
                format!("one of {} for {}", parameter_names(self), self.name()),
            ));
        }
        changed.validate()?;
        Ok(changed)
    }

    fn set_parameter(&mut self, name: &str, value: f32) -> bool {
        let slot = match (self, name) {
            (BrdfModel::Lambert(m), "albedo") => &mut m.albedo,
            (BrdfModel::ModifiedPhong(m), "exponent") => &mut m.exponent,
            (BrdfModel::ModifiedPhong(m), "diffuse" | "kd") => &mut m.diffuse,
            (BrdfModel::ModifiedPhong(m), "specular" | "ks") => &mut m.specular,
            (BrdfModel::BlinnPhong(m), "exponent") => &mut m.exponent,
            (BrdfModel::BlinnPhong(m), "diffuse" | "kd") => &mut m.diffuse,
            (BrdfModel::BlinnPhong(m), "specular" | "ks") => &mut m.specular,
            (BrdfModel::Ggx(m), "roughness") => &mut m.roughness,
            (BrdfModel::Ggx(m), "f0") => &mut m.f0,
            (BrdfModel::Ggx(m), "diffuse" | "kd") => &mut m.diffuse,
            _ => return false,
        };
        *slot = value;
        true
    }

    /// Checks that the parameters describe a physically valid BRDF.
    pub fn validate(&self) -> Result<()> {
        let unit = |name: &'static str, value: f32| {
            if (0.0..=1.0).contains(&value) {
                Ok(())
            } else {
                Err(Error::parameter(name, value, "a value in [0, 1]"))
            }
        };
        let lobes = |diffuse: f32, specular: f32, exponent: f32| {
            unit("diffuse", diffuse)?;
            unit("specular", specular)?;
            if diffuse + specular > 1.0 + 1e-6 {
                return Err(Error::parameter(
                    "diffuse + specular",
                    diffuse + specular,
                    "at most 1, or the surface reflects more light than it receives",
                ));
            }
            if !(0.0..=100_000.0).contains(&exponent) {
                return Err(Error::parameter(
                    "exponent",
                    exponent,
                    "a value in [0, 100000]",
                ));
            }
            Ok(())
        };
        match *self {
            BrdfModel::Lambert(m) => unit("albedo", m.albedo),
            BrdfModel::ModifiedPhong(m) => lobes(m.diffuse, m.specular, m.exponent),
            BrdfModel::BlinnPhong(m) => lobes(m.diffuse, m.specular, m.exponent),
            BrdfModel::Ggx(m) => {
                unit("f0", m.f0)?;
                unit("diffuse", m.diffuse)?;
                if !(ggx::MIN_ROUGHNESS..=1.0).contains(&m.roughness) {
                    return Err(Error::parameter(
                        "roughness",
                        m.roughness,
                        format!("a value in [{}, 1]", ggx::MIN_ROUGHNESS),
                    ));
                }
                Ok(())
            }
        }
    }
}

impl fmt::Display for BrdfModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parameters: Vec<String> = self
            .parameters()
            .iter()
            .map(|(name, value)| format!("{name}={value}"))
            .collect();
        write!(f, "{}:{}", self.name(), parameters.join(","))
    }
}

/// The syntax the command line takes: `MODEL[:NAME=VALUE,...]`.
pub const BRDF_SYNTAX: &str = "lambert[:albedo=A] | phong[:exponent=N,diffuse=KD,specular=KS] | \
     blinn-phong[:exponent=N,diffuse=KD,specular=KS] | ggx[:roughness=R,f0=F,diffuse=KD]";

impl FromStr for BrdfModel {
    type Err = Error;

    /// Parses `phong:exponent=60,specular=0.5`; unnamed parameters keep their defaults.
    fn from_str(text: &str) -> Result<Self> {
        let (name, arguments) = text.split_once(':').unwrap_or((text, ""));
        let mut model = match name.trim().to_ascii_lowercase().as_str() {
            "lambert" => BrdfModel::Lambert(Lambert::default()),
            "phong" | "modified-phong" => BrdfModel::ModifiedPhong(ModifiedPhong::default()),
            "blinn-phong" | "blinn" => BrdfModel::BlinnPhong(BlinnPhong::default()),
            "ggx" | "cook-torrance" => BrdfModel::Ggx(Ggx::default()),
            _ => return Err(Error::parameter("BRDF model", name, BRDF_SYNTAX)),
        };
        let mut given = Vec::new();
        for argument in arguments.split(',').filter(|a| !a.trim().is_empty()) {
            let (key, value) = argument
                .split_once('=')
                .ok_or_else(|| Error::parameter("BRDF parameter", argument, "NAME=VALUE"))?;
            if given.contains(&key.trim()) {
                return Err(Error::parameter(
                    "BRDF parameter",
                    key.trim(),
                    "each parameter once (it is given twice)",
                ));
            }
            given.push(key.trim());
            // Read wide, so a value an f32 would turn into inf or 0 (1e39, 1e-300) is named
            // as typed rather than called not finite or taken as 0.
            let wide: f64 = value
                .trim()
                .parse()
                .map_err(|_| Error::parameter("BRDF parameter value", value, "a finite number"))?;
            let narrow = wide as f32;
            if !narrow.is_finite() || wide != 0.0 && narrow == 0.0 {
                return Err(Error::parameter(
                    "BRDF parameter value",
                    value,
                    "a number within f32's range (its magnitude from 1.2e-38 to 3.4e38, or 0), \
                     and the parameter's own range",
                ));
            }
            let value = narrow;
            if !model.set_parameter(key.trim(), value) {
                return Err(Error::parameter(
                    "BRDF parameter",
                    key,
                    format!("one of {} for {}", parameter_names(&model), model.name()),
                ));
            }
        }
        model.validate()?;
        Ok(model)
    }
}

fn parameter_names(model: &BrdfModel) -> String {
    model
        .parameters()
        .iter()
        .map(|(name, _)| *name)
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_parameter_given_twice_is_refused() {
        let message = "phong:exponent=20,exponent=3"
            .parse::<BrdfModel>()
            .unwrap_err()
            .to_string();
        assert!(message.contains("given twice"), "{message}");
    }

    #[test]
    fn parses_what_it_prints() {
        for text in [
            "lambert",
            "phong:exponent=60",
            "blinn:exponent=5,specular=0.2",
            "ggx:roughness=0.3",
        ] {
            let model: BrdfModel = text.parse().unwrap();
            let again: BrdfModel = model.to_string().parse().unwrap();
            assert_eq!(model, again);
        }
        let phong: BrdfModel = "phong:exponent=60".parse().unwrap();
        assert_eq!(phong.parameters()[0], ("exponent", 60.0));
    }

    #[test]
    fn rejects_impossible_parameters_with_the_expected_range() {
        for text in [
            "metal",
            "phong:exponent=-1",
            "phong:diffuse=0.8,specular=0.8",
            "ggx:roughness=0",
            "phong:shininess=3",
            "lambert:albedo=nan",
            "phong:exponent",
        ] {
            let error = text.parse::<BrdfModel>().unwrap_err().to_string();
            assert!(error.contains("expected"), "{text}: {error}");
        }
    }
}
