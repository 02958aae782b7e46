//! Export: the project's outputs into a folder (the material folder, the compressed map and a
//! render), the same files `shadingmap run` writes for the saved project.

use crate::export::{
    engine_export_refusal, ExportFormat, ExportOptions, MapEncoding, Supercompression,
};
use crate::gui::app::EditorApp;

pub fn settings(app: &mut EditorApp, ui: &mut egui::Ui) {
    let label = ui.label("Folder:");
    // Where a relative folder lands (the folder the editor was started in) on hover: shown
    // always, it would make every screenshot depend on that folder.
    let absolute = std::path::absolute(app.views.export_folder.trim())
        .map(|path| path.display().to_string())
        .unwrap_or_default();
    ui.text_edit_singleline(&mut app.views.export_folder)
        .labelled_by(label.id)
        .on_hover_text(absolute);
    // Always there, so the buttons below do not move as the path is typed.
    ui.weak("a relative folder is taken from where the editor started (hover: the full path)");
    crate::gui::dialogs::browse_buttons(app, ui, crate::gui::file_dialogs::Purpose::ExportFolder);
    ui.label("Always shading_map.exr and material.json (which lists every file), and:");
    let choice = &mut app.views.export_choice;
    ui.checkbox(&mut choice.slices, "slices/*.png: each slice as sRGB");
    ui.checkbox(&mut choice.preview, "preview.png: the material on a sphere");
    ui.checkbox(&mut choice.compressed, "compressed.exr (where compressing)");
    ui.checkbox(&mut choice.render, "render.png: the project's render");
    let ready = !app.worker.is_busy() && !app.views.export_folder.trim().is_empty();
    if ui
        .add_enabled(ready, egui::Button::new("Export files"))
        .clicked()
    {
        let folder = std::path::PathBuf::from(app.views.export_folder.trim());
        // The folder is replaced as a whole: it must not hold the project file itself.
        let holds_project = app
            .project_path
            .as_deref()
            .map(|project| crate::io::atomic::refuse_folder_holding_input(project, &folder));
        match holds_project {
            Some(Err(error)) => app.status.error = Some(error.to_string()),
            _ => app
                .worker
                .export(app.project.clone(), folder, app.views.export_choice),
        }
    }
    engine_export(app, ui, ready);
}

/// The engine formats, in the order of `Views::engine_formats`.
const ENGINE_FORMATS: [(ExportFormat, &str); 4] = [
    (
        ExportFormat::Ktx2,
        "KTX2 texture arrays, mip chains per slice",
    ),
    (ExportFormat::Exr, "one layered OpenEXR (Blender, Nuke)"),
    (ExportFormat::Png, "16-bit PNG per slice and parameter"),
    (
        ExportFormat::Shader,
        "WGSL and GLSL snippets for the preview's BRDF",
    ),
];

/// "Export for engines": the formats of `shadingmap export` into the same folder, replacing it.
fn engine_export(app: &mut EditorApp, ui: &mut egui::Ui, ready: bool) {
    ui.separator();
    ui.label("For engines and tools (as shadingmap export; it replaces the folder):");
    for ((_, label), on) in ENGINE_FORMATS
        .iter()
        .zip(app.views.engine_formats.iter_mut())
    {
        ui.checkbox(on, *label);
    }
    // The GPU format and zstd are the KTX2 files' only.
    ui.add_enabled_ui(app.views.engine_formats[0], |ui| gpu_format(app, ui));
    let formats: Vec<ExportFormat> = ENGINE_FORMATS
        .iter()
        .zip(app.views.engine_formats)
        .filter(|(_, on)| *on)
        .map(|((format, _), _)| *format)
        .collect();
    let refusal = app
        .results
        .run
        .map
        .as_deref()
        .and_then(|material| engine_export_refusal(material.sector_count()));
    let enabled = ready && !formats.is_empty() && refusal.is_none();
    let why = match refusal {
        Some(why) => why,
        None if formats.is_empty() => "tick at least one format".into(),
        None => "waiting for the worker".into(),
    };
    if ui
        .add_enabled(enabled, egui::Button::new("Export for engines"))
        .on_disabled_hover_text(why)
        .clicked()
    {
        let options = ExportOptions {
            formats,
            map_encoding: app.views.engine_encoding,
            supercompression: match app.views.engine_zstd {
                true => ExportOptions::default().supercompression,
                false => Supercompression::None,
            },
            brdf: app.project.render.brdf,
            rho: app.project.render.rho,
            ..ExportOptions::default()
        };
        let folder = std::path::PathBuf::from(app.views.export_folder.trim());
        app.worker
            .export_for_engines(app.project.clone(), folder, options);
    }
}

/// The KTX2 map's GPU format and supercompression, as `export --gpu-format` and
/// `--supercompression` take them: what an engine ships (BC6H or BC7 at 1 byte a texel, against
/// RGBA16F's 8).
fn gpu_format(app: &mut EditorApp, ui: &mut egui::Ui) {
    let encoding = &mut app.views.engine_encoding;
    ui.horizontal(|ui| {
        let label = ui.label("KTX2 map as:");
        egui::ComboBox::from_id_salt("gpu format")
            .selected_text(encoding.name())
            .show_ui(ui, |ui| {
                for (name, choice) in MapEncoding::ALL {
                    ui.selectable_value(encoding, choice, format!("{name}: {}", choice.describe()));
                }
            })
            .response
            .labelled_by(label.id)
            .on_hover_text(
                "BC6H and BC7 are the block formats desktop engines ship (1 byte a texel; \
                 RGBA16F takes 8)",
            );
    });
    ui.checkbox(
        &mut app.views.engine_zstd,
        "zstd supercompression of the KTX2 levels",
    );
}

pub fn view(app: &mut EditorApp, ui: &mut egui::Ui) {
    if app.results.exported.is_empty() {
        ui.label("Nothing exported yet.");
        return;
    }
    ui.label("Written:");
    for file in &app.results.exported {
        ui.monospace(file.display().to_string());
    }
}
