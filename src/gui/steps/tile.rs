//! Tile (DESIGN section 2): joint synthesis of the whole stack into a tileable map, on the
//! worker with progress and Cancel; the result tiled 2x2, so a seam would show, beside its
//! seam scores and slice radiances.

use crate::gui::app::EditorApp;
use crate::gui::pictures::color_image;
use crate::render::ToneMapping;
use crate::synth::{SeamCut, SynthesisOptions};

pub fn settings(app: &mut EditorApp, ui: &mut egui::Ui) {
    let source = app.results.run.source_size;
    let build = &mut app.project.build;
    let mut tiling = build.tile.is_some();
    if ui.checkbox(&mut tiling, "Make it tileable").changed() {
        build.tile = tiling.then(|| {
            let side = super::crop::map_width(build, source);
            SynthesisOptions::new(side, side)
        });
    }
    if let Some(options) = &mut build.tile {
        let linked = &mut app.views.tile_sides_linked;
        let width = super::integer_slider(ui, "Width", &mut options.width, 8..=4096).changed();
        let height = super::integer_slider(ui, "Height", &mut options.height, 8..=4096).changed();
        ui.checkbox(linked, "Width and height linked");
        if *linked && width {
            options.height = options.width;
        } else if *linked && height {
            options.width = options.height;
        }
        super::integer_slider(ui, "Patch", &mut options.patch, 8..=256);
        let most = (options.patch / 2).max(1);
        super::integer_slider(ui, "Overlap", &mut options.overlap, 1..=most);
        ui.horizontal(|ui| {
            let label = ui.label("Seed");
            ui.add(egui::DragValue::new(&mut options.seed))
                .labelled_by(label.id);
        });
        egui::ComboBox::from_label("Seams")
            .selected_text(match options.seams {
                SeamCut::DynamicProgramming => "minimum-error paths",
                SeamCut::GraphCut => "graph cut",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(
                    &mut options.seams,
                    SeamCut::DynamicProgramming,
                    "minimum-error paths",
                );
                ui.selectable_value(&mut options.seams, SeamCut::GraphCut, "graph cut");
            });
    }
    if app.worker.is_busy() && ui.button("Cancel").clicked() {
        app.cancel();
    }
    if let Some(tile) = app
        .results
        .run
        .report
        .as_ref()
        .and_then(|r| r.tile.as_ref())
    {
        ui.separator();
        ui.label(tile.describe());
        let worst = tile.seam_scores.iter().copied().fold(0.0f64, f64::max);
        ui.label(format!(
            "worst seam {worst:.2} (1.0: like any other pair of neighbours)"
        ));
        // The description above says how the copies spread; a lattice is warned about.
        if tile.repetition.repeats() {
            ui.colored_label(
                ui.visuals().warn_fg_color,
                "it repeats one motif (or leaves much of the source out): a larger crop, a \
                 smaller patch or another seed may spread it better",
            );
        }
    }
    let shown = app.results.run.map.as_deref();
    if let Some(map) = shown.and_then(|material| super::shown_map(material, app.views.sector)) {
        ui.separator();
        // Slice 0 is black by Eq. 1: the view starts at 1.
        let top = map.slice_count() - 1;
        app.views.slice = app.views.slice.clamp(1, top.max(1));
        ui.add(egui::Slider::new(&mut app.views.slice, 1..=top.max(1)).text("slice shown"));
        let worst = map
            .metadata
            .slice_radiances
            .iter()
            .zip(map.measured_slice_radiances())
            .skip(1)
            .map(|(target, measured)| ((measured - target) / target).abs())
            .fold(0.0f64, f64::max);
        ui.label(format!(
            "slice radiance error, worst slice: {:.2}%",
            worst * 100.0
        ));
    }
}

pub fn view(app: &mut EditorApp, ui: &mut egui::Ui) {
    let Some(map) = app.results.run.map.clone() else {
        ui.label("No shading map yet.");
        return;
    };
    let Some(map) = super::shown_map(&map, app.views.sector) else {
        return;
    };
    let slice = app.views.slice.clamp(1, map.slice_count() - 1);
    ui.label(format!("slice {slice}, tiled 2x2"));
    let key = (app.results.generation * 64 + app.views.sector as u64) * 1024 + slice as u64;
    let texture = app.textures.get(ui.ctx(), "tiled", key, || {
        color_image(&map.slices[slice].repeated(2, 2), &ToneMapping::default())
    });
    super::fitted_image(ui, &texture, egui::Sense::hover());
}
