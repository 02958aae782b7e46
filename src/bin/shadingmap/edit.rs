//! `shadingmap edit` (and `shadingmap` alone): the editor where a display and the `gui` feature
//! are there; otherwise one line saying why, and the headless build of the bundled sample.

use anyhow::Result;

use crate::args::{BuildArgs, EditArgs};

/// Where the headless fallback writes the sample's material.
const FALLBACK_OUTPUT: &str = "out/weave";

pub fn edit(args: EditArgs) -> Result<()> {
    match editor(&args) {
        Ok(()) => Ok(()),
        Err(why) => {
            eprintln!("{why}: building the bundled sample headless into {FALLBACK_OUTPUT} instead");
            crate::commands::build(sample_build())
        }
    }
}

fn sample_build() -> BuildArgs {
    BuildArgs {
        capture: shadingmap::sample::bundled_sample(),
        output: FALLBACK_OUTPUT.into(),
        size: None,
        slices: shadingmap::DEFAULT_SLICES,
        crop: None,
        linear: false,
        all_lights: false,
        azimuth: None,
        arc_tolerance: 15.0,
        float: false,
        tile: false,
        tile_size: None,
        save_project: None,
    }
}

#[cfg(feature = "gui")]
fn editor(args: &EditArgs) -> std::result::Result<(), String> {
    if !shadingmap::gui::display_available() {
        return Err("no display (neither DISPLAY nor WAYLAND_DISPLAY is set)".into());
    }
    shadingmap::gui::run_editor(shadingmap::gui::EditorOptions {
        open: args.open.clone(),
        quit_after_frames: args.quit_after_frames,
        frame_report: args.frame_report.clone(),
    })
    .map_err(|e| format!("the editor could not start ({e})"))
}

#[cfg(not(feature = "gui"))]
fn editor(_: &EditArgs) -> std::result::Result<(), String> {
    Err("this build has no editor (build with the `gui` feature)".into())
}
