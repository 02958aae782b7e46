//! Export: the project's outputs into a folder (the material folder, the compressed map and a
//! render), the same files `shadingmap run` writes for the saved project.

use crate::gui::app::EditorApp;

pub fn settings(app: &mut EditorApp, ui: &mut egui::Ui) {
    let label = ui.label("Folder:");
    ui.text_edit_singleline(&mut app.views.export_folder)
        .labelled_by(label.id);
    crate::gui::dialogs::browse_buttons(app, ui, crate::gui::file_dialogs::Purpose::ExportFolder);
    ui.label(
        "Writes shading_map.exr, slices/*.png, preview.png, material.json, \
         compressed.exr (where compressing) and render.png.",
    );
    let ready = !app.worker.is_busy() && !app.views.export_folder.trim().is_empty();
    if ui
        .add_enabled(ready, egui::Button::new("Export files"))
        .clicked()
    {
        let folder = std::path::PathBuf::from(app.views.export_folder.trim());
        app.worker.export(app.project.clone(), folder);
    }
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
