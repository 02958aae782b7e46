//! Import (paper section 3.1): the capture folder, its images with their lights and average
//! radiances, which arc was chosen, and the warnings.

use crate::gui::app::EditorApp;
use crate::gui::pictures::color_image;
use crate::render::ToneMapping;
use crate::{ImageOverride, LightSelection};

/// A path as the user reads it: from the working directory where it lies below it.
fn shown_path(path: &std::path::Path) -> String {
    std::env::current_dir()
        .ok()
        .and_then(|here| {
            path.strip_prefix(here)
                .ok()
                .map(|p| p.display().to_string())
        })
        .unwrap_or_else(|| path.display().to_string())
}

pub fn settings(app: &mut EditorApp, ui: &mut egui::Ui) {
    let label = ui.label("Capture folder (or drop one on the window):");
    let shown = shown_path(&app.project.capture);
    if let Some(folder) = super::committed_text_field(ui, "capture folder", &shown, label.id) {
        app.open(std::path::Path::new(&folder));
    }
    if !app.recent_captures.is_empty() {
        ui.collapsing("Recent captures", |ui| {
            for path in app.recent_captures.clone() {
                if ui.link(path.display().to_string()).clicked() {
                    app.open(&path);
                }
            }
        });
    }
    ui.separator();
    let options = &mut app.project.build.capture;
    let mut all = matches!(options.selection, LightSelection::All);
    ui.checkbox(&mut all, "Use every light above the horizon");
    match (&mut options.selection, all) {
        (LightSelection::All, false) => options.selection = LightSelection::default(),
        (LightSelection::Arc { .. }, true) => options.selection = LightSelection::All,
        (LightSelection::Arc { tolerance_deg, .. }, false) => {
            ui.add(egui::Slider::new(tolerance_deg, 1.0..=90.0).text("arc half-width (deg)"));
        }
        _ => {}
    }
    let mut linear = options.encoding == crate::Encoding::Linear;
    if ui
        .checkbox(&mut linear, "8/16-bit images are linear (not sRGB)")
        .changed()
    {
        options.encoding = if linear {
            crate::Encoding::Linear
        } else {
            crate::Encoding::Srgb
        };
    }
    if let Some(report) = &app.results.run.report {
        ui.separator();
        ui.label(report.selection.describe());
        for warning in &report.warnings {
            ui.colored_label(ui.visuals().warn_fg_color, format!("warning: {warning}"));
        }
    }
}

pub fn view(app: &mut EditorApp, ui: &mut egui::Ui) {
    let Some(report) = app.results.run.report.clone() else {
        ui.label("No capture loaded yet.");
        return;
    };
    let generation = app.results.generation;
    egui::ScrollArea::vertical().show(ui, |ui| {
        ui.label("Untick an image to leave it out; drag an angle to correct a light.");
        egui::Grid::new("images").striped(true).show(ui, |ui| {
            ui.strong("image");
            ui.strong("file");
            ui.strong("elevation");
            ui.strong("azimuth");
            ui.strong("average radiance");
            ui.strong("");
            ui.end_row();
            for (index, image) in report.source_images.iter().enumerate() {
                if let Some((_, picture)) = app.results.run.sources.get(index) {
                    let texture =
                        app.textures
                            .get(ui.ctx(), &format!("source {index}"), generation, || {
                                color_image(picture, &ToneMapping::default())
                            });
                    ui.add(egui::Image::new(&texture).fit_to_exact_size(egui::vec2(48.0, 48.0)));
                } else {
                    ui.label("");
                }
                let overrides = &mut app.project.build.capture.overrides;
                let mut used = true;
                let file = ui
                    .checkbox(&mut used, image.file.display().to_string())
                    .on_hover_text("use this image");
                if !used {
                    override_for(overrides, &image.file).exclude = true;
                }
                let mut elevation = image.elevation_deg;
                let drag = egui::DragValue::new(&mut elevation)
                    .range(-90.0..=90.0)
                    .speed(0.1)
                    .suffix("°");
                if ui.add(drag).labelled_by(file.id).changed() {
                    override_for(overrides, &image.file).elevation_deg = Some(elevation);
                }
                let mut azimuth = image.azimuth_deg;
                let drag = egui::DragValue::new(&mut azimuth).speed(0.1).suffix("°");
                if ui.add(drag).labelled_by(file.id).changed() {
                    override_for(overrides, &image.file).azimuth_deg = Some(azimuth);
                }
                ui.label(format!("{:.5}", image.average_radiance));
                // A corrected light says so: the capture's file still holds the old angle.
                let corrected = overrides.iter().any(|o| {
                    o.file == image.file && (o.elevation_deg.is_some() || o.azimuth_deg.is_some())
                });
                if corrected {
                    ui.colored_label(ui.visuals().warn_fg_color, "overridden")
                        .on_hover_text("this light's angle is the project's, not the light file's");
                } else {
                    ui.label("");
                }
                ui.end_row();
            }
        });
        let overrides = &mut app.project.build.capture.overrides;
        if overrides.iter().any(|o| o.exclude) {
            ui.separator();
            ui.label("Left out:");
            let mut restore = None;
            for (index, correction) in overrides.iter().enumerate().filter(|(_, o)| o.exclude) {
                ui.horizontal(|ui| {
                    ui.label(correction.file.display().to_string());
                    if ui.button("Use again").clicked() {
                        restore = Some(index);
                    }
                });
            }
            if let Some(index) = restore {
                overrides[index].exclude = false;
            }
        }
        overrides.retain(|o| o.exclude || o.elevation_deg.is_some() || o.azimuth_deg.is_some());
    });
}

/// The override for `file`, made where there is none.
fn override_for<'a>(
    overrides: &'a mut Vec<ImageOverride>,
    file: &std::path::Path,
) -> &'a mut ImageOverride {
    let index = match overrides.iter().position(|o| o.file == file) {
        Some(index) => index,
        None => {
            overrides.push(ImageOverride {
                file: file.to_path_buf(),
                exclude: false,
                elevation_deg: None,
                azimuth_deg: None,
            });
            overrides.len() - 1
        }
    };
    &mut overrides[index]
}
