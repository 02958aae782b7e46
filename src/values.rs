//! One check for each value that several commands, the project file and the editor take
//! (an angle, rho, the arc's tolerance), so that a value one of them refuses none accepts:
//! `export --rho NaN` and `render --rho NaN` meet the same refusal, with the same range.

use crate::error::{Error, Result};

/// The largest shade factor rho (Eq. 2) anything accepts: the rho `build` measures for the
/// brightest capture it takes (radiance 1e9) fits, and rho times a BRDF and a light (at most
/// 1e6) stays far below f32's range.
pub const MAX_RHO: f32 = 1e10;

/// Rho, the shade factor of Eq. 2: above 0, at most [`MAX_RHO`].
pub fn check_rho(rho: f32) -> Result<()> {
    if !(rho.is_finite() && rho > 0.0 && rho <= MAX_RHO) {
        return Err(Error::parameter(
            "rho",
            rho,
            format!("a number above 0, at most {MAX_RHO:e}"),
        ));
    }
    Ok(())
}

/// An elevation (of a light, the view, an image's override): -90 to 90 degrees.
pub fn check_elevation(name: &'static str, degrees: f32) -> Result<()> {
    if !(degrees.is_finite() && (-90.0..=90.0).contains(&degrees)) {
        return Err(Error::parameter(name, degrees, "-90 to 90 degrees"));
    }
    Ok(())
}

/// An azimuth: any finite angle in degrees (it wraps).
pub fn check_azimuth(name: &'static str, degrees: f32) -> Result<()> {
    if !degrees.is_finite() {
        return Err(Error::parameter(name, degrees, "a finite angle in degrees"));
    }
    Ok(())
}

/// How far from the arc's azimuth a light may lie and still be on the arc.
pub fn check_arc_tolerance(degrees: f32) -> Result<()> {
    if !(degrees.is_finite() && degrees > 0.0 && degrees <= 180.0) {
        return Err(Error::parameter(
            "arc tolerance",
            degrees,
            "above 0 and at most 180 degrees",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_value_has_one_range() {
        for bad in [f32::NAN, 0.0, -1.0, 1e11, f32::INFINITY] {
            assert!(check_rho(bad).is_err(), "rho {bad}");
        }
        check_rho(MAX_RHO).unwrap();
        for bad in [f32::NAN, 90.5, -91.0] {
            assert!(check_elevation("light elevation", bad).is_err(), "{bad}");
        }
        check_elevation("light elevation", -90.0).unwrap();
        assert!(check_azimuth("light azimuth", f32::NAN).is_err());
        check_azimuth("light azimuth", 725.0).unwrap();
        for bad in [0.0, -3.0, 180.5, f32::NAN] {
            assert!(check_arc_tolerance(bad).is_err(), "{bad}");
        }
    }
}
