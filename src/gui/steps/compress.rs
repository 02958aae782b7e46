//! Compress (paper section 5): the model and the precision of its parameters; the per-texel
//! error as a heat map, and the error, size and storage against the full map.

use crate::compress::{CompressionModel, Precision};
use crate::gui::app::EditorApp;
use crate::project::CompressionSettings;

/// The models offered, by name.
const MODELS: [(&str, CompressionModel); 7] = [
    ("paper: k r^K, brute force (slow)", CompressionModel::Paper),
    ("power: k r^K, fast", CompressionModel::Power),
    ("power-free: k r^K, k fitted", CompressionModel::PowerFree),
    ("quadratic", CompressionModel::Quadratic),
    ("PCA, 2 curves", CompressionModel::Pca { components: 2 }),
    ("PCA, 3 curves", CompressionModel::Pca { components: 3 }),
    ("PCA, 4 curves", CompressionModel::Pca { components: 4 }),
];

pub fn settings(app: &mut EditorApp, ui: &mut egui::Ui) {
    let mut compressing = app.project.compression.is_some();
    if ui.checkbox(&mut compressing, "Compress the map").changed() {
        app.project.compression = compressing.then(CompressionSettings::default);
    }
    if let Some(settings) = &mut app.project.compression {
        let name = MODELS
            .iter()
            .find(|(_, model)| *model == settings.model)
            .map(|(name, _)| name.to_string())
            .unwrap_or_else(|| settings.model.to_string());
        egui::ComboBox::from_label("Model")
            .selected_text(name)
            .show_ui(ui, |ui| {
                for (name, model) in MODELS {
                    ui.selectable_value(&mut settings.model, model, name);
                }
            });
        egui::ComboBox::from_label("Precision")
            .selected_text(settings.precision.to_string())
            .show_ui(ui, |ui| {
                for precision in Precision::ALL {
                    ui.selectable_value(&mut settings.precision, precision, precision.to_string());
                }
            });
    }
    smallest(app, ui);
    comparison(app, ui);
    let fits = &app.results.run.fit;
    if fits.len() > 1 {
        ui.separator();
        let last = fits.len() - 1;
        app.views.sector = app.views.sector.min(last);
        ui.add(egui::Slider::new(&mut app.views.sector, 0..=last).text("sector shown"));
    }
    let Some((error, _, scale)) = shown_fit(app) else {
        return;
    };
    ui.separator();
    egui::Grid::new("fit").show(ui, |ui| {
        ui.label("rms");
        ui.label(format!("{:.6}", error.rms));
        ui.end_row();
        ui.label("max error");
        ui.label(format!("{:.6}", error.max_error));
        ui.end_row();
        ui.label("PSNR");
        ui.label(format!("{:.2} dB", error.psnr_db));
        ui.end_row();
        let bytes_per_texel = app
            .results
            .run
            .compressed
            .as_deref()
            .and_then(crate::Material::compressed)
            .map(|sectors| sectors.first().bytes_per_texel());
        if let (Some(bytes), Some(report)) = (bytes_per_texel, &app.results.run.report) {
            ui.label("bytes per texel");
            ui.label(format!(
                "{bytes} (full map at f16: {})",
                report.slices * 3 * 2
            ));
            ui.end_row();
        }
        ui.label("heat map white at");
        ui.label(format!("rms {scale:.5}"));
        ui.end_row();
    });
}

/// "The smallest that looks the same": the worker tries every model and precision from the
/// fewest bytes up and the first within the budget becomes the project's compression.
fn smallest(app: &mut EditorApp, ui: &mut egui::Ui) {
    let map = app.results.run.map.clone();
    let ready = map.is_some() && !app.worker.is_busy();
    // One widget a row: the side panel is narrow.
    ui.add(
        egui::DragValue::new(&mut app.views.model_budget)
            .range(0.0001..=0.5)
            .speed(0.0005)
            .max_decimals(4)
            .prefix("budget: RMS at most "),
    );
    let button = ui
        .add_enabled(ready, egui::Button::new("Smallest that looks the same"))
        .on_hover_text(
            "the model and precision with the fewest bytes per texel whose RMS against the full \
             map (every sector's) is within the budget",
        )
        .on_disabled_hover_text("waiting for the worker");
    if button.clicked() {
        if let Some(map) = map {
            app.worker.pick_smallest(map, app.views.model_budget);
        }
    }
}

/// Every fast model fitted to the map at the chosen precision, on the worker: the speed
/// against error trade-off in a table.
fn comparison(app: &mut EditorApp, ui: &mut egui::Ui) {
    let precision = app
        .project
        .compression
        .map(|c| c.precision)
        .unwrap_or(Precision::F16);
    let map = app.results.run.map.clone();
    let ready = map.is_some() && !app.worker.is_busy();
    ui.horizontal(|ui| {
        if ui
            .add_enabled(ready, egui::Button::new("Compare models"))
            .on_disabled_hover_text("waiting for the worker")
            .clicked()
        {
            if let Some(map) = map {
                let with_paper = app.views.compare_paper;
                app.worker.compare(map, precision, with_paper);
            }
        }
        ui.checkbox(&mut app.views.compare_paper, "with the paper's (slow)");
    });
    if app.results.comparison.is_empty() {
        return;
    }
    egui::Grid::new("models").striped(true).show(ui, |ui| {
        ui.strong("model");
        ui.strong("rms");
        ui.strong("bytes");
        ui.strong("seconds");
        ui.end_row();
        for row in &app.results.comparison {
            ui.label(row.model.to_string());
            ui.label(format!("{:.5}", row.rms));
            ui.label(row.bytes_per_texel.to_string());
            ui.label(format!("{:.3}", row.seconds));
            ui.end_row();
        }
    });
}

/// The fit of the sector the views show (the one map's where there is one).
fn shown_fit(app: &EditorApp) -> Option<&(crate::FitError, Vec<u8>, f32)> {
    let fits = &app.results.run.fit;
    fits.get(app.views.sector.min(fits.len().max(1) - 1))
}

pub fn view(app: &mut EditorApp, ui: &mut egui::Ui) {
    let (Some((_, heat, _)), Some(report)) = (shown_fit(app), &app.results.run.report) else {
        if app.project.compression.is_none() {
            ui.label("No compressed map: tick \"Compress the map\".");
        } else if app.worker.is_busy() {
            ui.label("Compressing…");
        } else {
            ui.label("No compressed map yet: see the status line.");
        }
        return;
    };
    let [width, height] = report.tile.as_ref().map(|t| t.size).unwrap_or(report.size);
    let image = egui::ColorImage::from_rgb([width as usize, height as usize], heat);
    let texture = app
        .textures
        .get(ui.ctx(), "heat map", app.results.generation, || image);
    ui.label("per-texel rms error (black: none, white: the 99.9th percentile)");
    super::fitted_image(ui, &texture, egui::Sense::hover());
}
