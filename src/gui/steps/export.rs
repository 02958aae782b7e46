//! Export: the project's outputs into a folder (the material folder, the compressed map and a
//! render), the same files `shadingmap run` writes for the saved project.

use crate::gui::app::EditorApp;

pub fn settings(app: &mut EditorApp, ui: &mut egui::Ui) {
    let label = ui.label("Folder:");
    ui.text_edit_singleline(&mut app.views.export_folder)
        .labelled_by(label.id);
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
