//! Choosing which lights of a capture to use (paper section 3.1: one arc of elevations).
//!
//! A dome gives many azimuths. The paper's method needs one arc; since linearization only uses
//! each image's average radiance, all images can be used too. A light within a degree of the
//! zenith belongs to every arc: its azimuth is numerically meaningless.

use serde::{Deserialize, Serialize};

use super::light::{azimuth_difference_deg, LightDirection};

/// Which lights to use.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum LightSelection {
    /// Lights within `tolerance_deg` of one azimuth; `None` finds the azimuth holding the most.
    Arc {
        azimuth_deg: Option<f32>,
        tolerance_deg: f32,
    },
    /// Every light above the horizon.
    All,
}

impl Default for LightSelection {
    fn default() -> Self {
        LightSelection::Arc {
            azimuth_deg: None,
            tolerance_deg: 15.0,
        }
    }
}

/// Which kind of selection was made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SelectionMode {
    /// One arc of elevations at one azimuth.
    Arc,
    /// Every light above the horizon.
    All,
}

/// What a selection chose, for the user and `material.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SelectionSummary {
    pub mode: SelectionMode,
    pub azimuth_deg: Option<f32>,
    pub tolerance_deg: Option<f32>,
    /// Indices into the light list, sorted by elevation.
    pub chosen: Vec<usize>,
    pub available: usize,
}

impl SelectionSummary {
    /// One line for the terminal.
    pub fn describe(&self) -> String {
        match (self.azimuth_deg, self.tolerance_deg) {
            (Some(azimuth), Some(tolerance)) => format!(
                "using {} of {} images: the arc at azimuth {azimuth:.1} deg (+-{tolerance} deg)",
                self.chosen.len(),
                self.available
            ),
            _ => format!(
                "using all {} of {} images above the horizon",
                self.chosen.len(),
                self.available
            ),
        }
    }
}

/// Applies a selection to a list of lights.
pub fn select_lights(lights: &[LightDirection], selection: LightSelection) -> SelectionSummary {
    let above_horizon = |light: &LightDirection| light.elevation_deg > 0.0;
    let mut summary = match selection {
        LightSelection::All => SelectionSummary {
            mode: SelectionMode::All,
            azimuth_deg: None,
            tolerance_deg: None,
            chosen: (0..lights.len())
                .filter(|&i| above_horizon(&lights[i]))
                .collect(),
            available: lights.len(),
        },
        LightSelection::Arc {
            azimuth_deg,
            tolerance_deg,
        } => {
            let azimuth = azimuth_deg.unwrap_or_else(|| best_arc_azimuth(lights, tolerance_deg));
            SelectionSummary {
                mode: SelectionMode::Arc,
                azimuth_deg: Some(azimuth),
                tolerance_deg: Some(tolerance_deg),
                chosen: (0..lights.len())
                    .filter(|&i| {
                        above_horizon(&lights[i]) && on_arc(&lights[i], azimuth, tolerance_deg)
                    })
                    .collect(),
                available: lights.len(),
            }
        }
    };
    summary.chosen.sort_by(|&a, &b| {
        lights[a]
            .elevation_deg
            .total_cmp(&lights[b].elevation_deg)
            .then(a.cmp(&b))
    });
    summary
}

/// Elevation above which a light's azimuth is rounding noise.
const ZENITH_DEG: f32 = 89.0;

fn on_arc(light: &LightDirection, azimuth_deg: f32, tolerance_deg: f32) -> bool {
    light.elevation_deg >= ZENITH_DEG
        || azimuth_difference_deg(light.azimuth_deg, azimuth_deg) <= tolerance_deg
}

/// The azimuth (tried at every light's own azimuth) whose arc holds the most lights; ties go to
/// the arc spanning the widest range of elevations, then to the smallest azimuth.
pub fn best_arc_azimuth(lights: &[LightDirection], tolerance_deg: f32) -> f32 {
    let mut best: Option<(usize, f32, f32)> = None;
    for candidate in lights.iter().filter(|l| l.elevation_deg > 0.0) {
        let azimuth = candidate.azimuth_deg;
        let members: Vec<f32> = lights
            .iter()
            .filter(|l| l.elevation_deg > 0.0 && on_arc(l, azimuth, tolerance_deg))
            .map(|l| l.elevation_deg)
            .collect();
        let span = members.iter().cloned().fold(f32::MIN, f32::max)
            - members.iter().cloned().fold(f32::MAX, f32::min);
        let better = match best {
            None => true,
            Some((count, best_span, best_azimuth)) => {
                (members.len(), span) > (count, best_span)
                    || ((members.len(), span) == (count, best_span) && azimuth < best_azimuth)
            }
        };
        if better {
            best = Some((members.len(), span, azimuth));
        }
    }
    best.map_or(0.0, |(_, _, azimuth)| azimuth)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn light(elevation_deg: f32, azimuth_deg: f32) -> LightDirection {
        LightDirection {
            elevation_deg,
            azimuth_deg,
        }
    }

    #[test]
    fn finds_the_densest_arc_and_sorts_it_by_elevation() {
        let lights = [
            light(50.0, 90.0),
            light(10.0, 0.0),
            light(30.0, 5.0),
            light(20.0, -4.0),
            light(89.5, 170.0),
            light(-5.0, 0.0),
        ];
        let summary = select_lights(&lights, LightSelection::default());
        // The zenith light belongs to every arc; the one below the horizon to none.
        assert_eq!(summary.chosen, vec![1, 3, 2, 4]);
        assert!(summary.describe().contains("4 of 6"));
    }

    #[test]
    fn all_keeps_every_light_above_the_horizon() {
        let lights = [light(50.0, 90.0), light(10.0, 0.0), light(-1.0, 0.0)];
        assert_eq!(
            select_lights(&lights, LightSelection::All).chosen,
            vec![1, 0]
        );
    }

    #[test]
    fn azimuths_wrap_around_180() {
        let lights = [light(10.0, 179.0), light(20.0, -178.0), light(30.0, 0.0)];
        let summary = select_lights(&lights, LightSelection::default());
        assert_eq!(summary.chosen, vec![0, 1]);
    }
}
