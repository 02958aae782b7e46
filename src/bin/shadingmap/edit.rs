//! `shadingmap edit` (and `shadingmap` alone): the editor where a display and the `gui` feature
//! are there; otherwise one line saying why, and the headless build of the bundled sample.

use anyhow::Result;

use crate::output::tell;

use crate::args::{BuildArgs, EditArgs};

/// Where the headless fallback writes the sample's material.
const FALLBACK_OUTPUT: &str = "out/weave";

pub fn edit(args: EditArgs) -> Result<()> {
    match editor(&args)? {
        Ok(()) => Ok(()),
        Err(why) => match &args.open {
            // Asked for a given capture or project: building the sample instead would surprise.
            Some(path) => anyhow::bail!(
                "{why}: cannot open {} in the editor; build it headless with `shadingmap build \
                 CAPTURE -o OUT` or `shadingmap run PROJECT -o OUT`",
                path.display()
            ),
            None => {
                tell!("{why}: building the bundled sample headless into {FALLBACK_OUTPUT} instead");
                crate::commands::build(sample_build())
            }
        },
    }
}

fn sample_build() -> BuildArgs {
    BuildArgs {
        capture: shadingmap::sample::bundled_sample(),
        output: FALLBACK_OUTPUT.into(),
        report: Default::default(),
        size: None,
        slices: crate::args::SliceCountArg::Fixed(shadingmap::DEFAULT_SLICES),
        max_error: None,
        crop: None,
        linear: false,
        all_lights: false,
        azimuth: None,
        arc_tolerance: 15.0,
        exclude: Vec::new(),
        float: false,
        tile: false,
        tile_size: None,
        save_project: None,
        azimuth_sectors: shadingmap::SectorCount::One,
        sector_fit: shadingmap::SectorFit::LeastSquares,
    }
}

/// Runs the editor; the inner error says why there is none here (no display, no `gui`
/// feature), the outer one is a bad argument.
#[cfg(feature = "gui")]
fn editor(args: &EditArgs) -> Result<std::result::Result<(), String>> {
    use shadingmap::gui::steps::Step;
    let step = match &args.step {
        None => None,
        Some(name) => Some(
            Step::ALL
                .into_iter()
                .find(|s| s.name().eq_ignore_ascii_case(name))
                .ok_or_else(|| {
                    anyhow::anyhow!(
                        "no step {name:?}: expected import, crop, linearize, tile, compress, \
                         preview or export"
                    )
                })?,
        ),
    };
    let options = shadingmap::gui::EditorOptions {
        open: args.open.clone(),
        quit_after_frames: args.quit_after_frames,
        frame_report: args.frame_report.clone(),
        step,
        crop_zoom: args.crop_zoom,
    };
    // A bad output is the user's error wherever the window could open, display or not.
    options.check()?;
    if !shadingmap::gui::display_available() {
        return Ok(Err(
            "no display (neither DISPLAY nor WAYLAND_DISPLAY is set)".into(),
        ));
    }
    if args.bare {
        let frames = args.quit_after_frames.unwrap_or(300);
        return Ok(
            shadingmap::gui::bare_window::run_bare_window(frames, options.frame_report)
                .map_err(|e| format!("the bare window could not start ({e})")),
        );
    }
    Ok(shadingmap::gui::run_editor(options)
        .map_err(|e| format!("the editor could not start ({e})")))
}

#[cfg(not(feature = "gui"))]
fn editor(_: &EditArgs) -> Result<std::result::Result<(), String>> {
    Ok(Err(
        "this build has no editor (build with the `gui` feature)".into(),
    ))
}
