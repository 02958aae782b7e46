//! In-window dialogs that work everywhere, in tests too: a path to open or to save as, and the
//! question before quitting with unsaved changes.

use std::path::PathBuf;

use super::app::{Dialog, EditorApp};

pub fn show(app: &mut EditorApp, ctx: &egui::Context) {
    let Some(dialog) = app.dialog.take() else {
        return;
    };
    let mut keep = true;
    let next = match dialog {
        Dialog::Open(mut path) => {
            egui::Window::new("Open")
                .collapsible(false)
                .show(ctx, |ui| {
                    let label = ui.label("A project file (.json) or a capture folder:");
                    let edit = ui.text_edit_singleline(&mut path).labelled_by(label.id);
                    ui.horizontal(|ui| {
                        let entered =
                            edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
                        if ui.button("Open").clicked() || entered {
                            app.open(&PathBuf::from(path.trim()));
                            keep = false;
                        }
                        if ui.button("Cancel").clicked() {
                            keep = false;
                        }
                    });
                });
            Dialog::Open(path)
        }
        Dialog::SaveAs(mut path) => {
            egui::Window::new("Save as")
                .collapsible(false)
                .show(ctx, |ui| {
                    let label = ui.label("Project file:");
                    ui.text_edit_singleline(&mut path).labelled_by(label.id);
                    ui.horizontal(|ui| {
                        if ui.button("Save").clicked() {
                            app.save(Some(PathBuf::from(path.trim())));
                            keep = false;
                        }
                        if ui.button("Cancel").clicked() {
                            keep = false;
                        }
                    });
                });
            Dialog::SaveAs(path)
        }
        Dialog::ConfirmQuit => {
            egui::Modal::new(egui::Id::unique("confirm quit")).show(ctx, |ui| {
                ui.label("The project has unsaved changes.");
                ui.horizontal(|ui| {
                    if ui.button("Save and quit").clicked() {
                        app.save(None);
                        if !app.has_unsaved_changes() {
                            app.quit(ctx);
                        }
                        keep = false;
                    }
                    if ui.button("Quit without saving").clicked() {
                        app.quit(ctx);
                        keep = false;
                    }
                    if ui.button("Cancel").clicked() {
                        keep = false;
                    }
                });
            });
            Dialog::ConfirmQuit
        }
    };
    // A dialog that opened another (Save with no file asks for one) gives way to it.
    if keep && app.dialog.is_none() {
        app.dialog = Some(next);
    }
}
