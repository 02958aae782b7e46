//! One check for each value that several commands, the project file and the editor take
//! (an angle, rho, the arc's tolerance), so that a value one of them refuses none accepts:
//! `export --rho NaN` and `render --rho NaN` meet the same refusal, with the same range.

use crate::error::{Error, Result};

/// The largest shade factor rho (Eq. 2) anything accepts: the rho `build` measures for the
/// brightest capture it takes (radiance 1e9) fits, and rho times a BRDF and a light (at most
/// 1e6) stays far below f32's range.
pub const MAX_RHO: f32 = 1e10;

/// The smallest shade factor rho anything accepts: far below the rho of the dimmest map
/// `build` makes (a_max 1e-12, times pi over a cosine, over the largest BRDF a fit gives), and
/// an f32 of full precision (a subnormal rho would render with a few bits).
pub const MIN_RHO: f32 = 1e-30;

/// Rho, the shade factor of Eq. 2: from [`MIN_RHO`] to [`MAX_RHO`].
pub fn check_rho(rho: f32) -> Result<()> {
    check_rho_wide(rho as f64, rho, &shown(rho as f64))
}

/// A number as a message shows it: very large and very small ones in exponent form.
fn shown(value: f64) -> String {
    if value != 0.0 && value.is_finite() && !(1e-4..1e6).contains(&value.abs()) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// Rho as typed (`--rho 1e-300`): checked before it becomes an f32, so a value that would
/// round to 0 or overflow is named as written.
pub fn rho_from_text(text: &str) -> Result<f32> {
    let wide: f64 = text.trim().parse().map_err(|_| {
        Error::parameter(
            "rho",
            text,
            format!("a number from {MIN_RHO:e} to {MAX_RHO:e}"),
        )
    })?;
    check_rho_wide(wide, wide as f32, text.trim())?;
    Ok(wide as f32)
}

/// The bounds as each side is reached: below in f32, as rho is kept (so `1e-30` typed and
/// `1e-30` in a project agree), above in f64 (so `1.00000001e10` is not rounded into range).
fn check_rho_wide(wide: f64, rho: f32, shown: &str) -> Result<()> {
    if !(wide.is_finite() && rho >= MIN_RHO && wide <= MAX_RHO as f64) {
        return Err(Error::parameter(
            "rho",
            shown,
            format!("a number from {MIN_RHO:e} to {MAX_RHO:e}"),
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
        for bad in [f32::NAN, 0.0, -1.0, 1e11, f32::INFINITY, 1e-40] {
            assert!(check_rho(bad).is_err(), "rho {bad}");
        }
        check_rho(MAX_RHO).unwrap();
        check_rho(MIN_RHO).unwrap();
        // Typed values that an f32 would round to 0 or to infinity are named as written.
        for (typed, named) in [("1e-300", "1e-300"), ("1e300", "1e300"), ("x", "x")] {
            let message = rho_from_text(typed).unwrap_err().to_string();
            assert!(message.contains(named), "{message}");
        }
        assert_eq!(rho_from_text("2.5").unwrap(), 2.5);
        // The bounds as typed and as a project's f32 holds them agree.
        assert_eq!(rho_from_text("1e-30").unwrap(), MIN_RHO);
        assert!(rho_from_text("1.00000001e10").is_err());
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
