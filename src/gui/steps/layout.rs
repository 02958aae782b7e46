//! One window: the menu on top, the steps down the left, the step's settings on the right, the
//! status line at the bottom, the step's view in the middle.

use super::Step;
use crate::gui::app::{Dialog, EditorApp};

pub fn frame(app: &mut EditorApp, ui: &mut egui::Ui) {
    egui::Panel::top("menu").show(ui, |ui| menu(app, ui));
    egui::Panel::bottom("status").show(ui, |ui| status(app, ui));
    egui::Panel::left("steps").exact_size(130.0).show(ui, |ui| {
        ui.heading("Steps");
        for step in Step::ALL {
            ui.selectable_value(&mut app.step, step, step.name());
        }
    });
    egui::Panel::right("settings")
        .exact_size(300.0)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                ui.heading(app.step.name());
                settings(app, ui);
            });
        });
    egui::CentralPanel::default_margins().show(ui, |ui| view(app, ui));
}

fn settings(app: &mut EditorApp, ui: &mut egui::Ui) {
    match app.step {
        Step::Import => super::import::settings(app, ui),
        Step::Crop => super::crop::settings(app, ui),
        Step::Linearize => super::linearize::settings(app, ui),
        Step::Tile => super::tile::settings(app, ui),
        Step::Compress => super::compress::settings(app, ui),
        Step::Preview => super::preview::settings(app, ui),
        Step::Export => super::export::settings(app, ui),
    }
}

fn view(app: &mut EditorApp, ui: &mut egui::Ui) {
    match app.step {
        Step::Import => super::import::view(app, ui),
        Step::Crop => super::crop::view(app, ui),
        Step::Linearize => super::linearize::view(app, ui),
        Step::Tile => super::tile::view(app, ui),
        Step::Compress => super::compress::view(app, ui),
        Step::Preview => super::preview::view(app, ui),
        Step::Export => super::export::view(app, ui),
    }
}

fn menu(app: &mut EditorApp, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        if ui.button("Open…").clicked() {
            app.dialog = Some(Dialog::Open(String::new()));
        }
        if ui.button("Save").clicked() {
            app.save(None);
        }
        if ui.button("Save as…").clicked() {
            let name = app
                .project_path
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_else(|| "project.json".into());
            app.dialog = Some(Dialog::SaveAs(name));
        }
        ui.separator();
        if ui.button("Undo").clicked() {
            app.undo();
        }
        if ui.button("Redo").clicked() {
            app.redo();
        }
        ui.separator();
        let (title, full) = match &app.project_path {
            Some(path) => (file_name(path), path.display().to_string()),
            None => ("unsaved project".into(), "not saved yet".into()),
        };
        let marker = if app.has_unsaved_changes() { " *" } else { "" };
        ui.label(format!("{title}{marker}")).on_hover_text(full);
    });
}

/// A path's last component, for titles and messages.
pub fn file_name(path: &std::path::Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string())
}

fn status(app: &mut EditorApp, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        if let Some(progress) = app.status.running {
            ui.spinner();
            ui.label(format!("{}…", progress.describe()));
            if ui.button("Cancel").clicked() {
                app.cancel();
            }
        } else if app.worker.is_busy() {
            ui.spinner();
            ui.label("working…");
        } else {
            ui.label("ready");
        }
        ui.separator();
        if let Some(error) = app.status.error.clone() {
            if ui.small_button("Dismiss").clicked() {
                app.status.error = None;
            }
            error_label(ui, &error);
        } else if let Some(error) = &app.status.run_error {
            error_label(ui, error);
        } else if let Some(message) = &app.status.message {
            ui.label(message.as_str());
        }
        if let Err(error) = &app.gpu {
            ui.separator();
            ui.colored_label(ui.visuals().warn_fg_color, error.as_str());
        }
    });
}

/// An error in the status line, wrapped inside the window instead of running off its edge.
fn error_label(ui: &mut egui::Ui, error: &str) {
    let text = egui::RichText::new(format!("error: {error}")).color(ui.visuals().error_fg_color);
    ui.add(egui::Label::new(text).wrap());
}
