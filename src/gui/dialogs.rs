//! In-window dialogs that work everywhere, in tests too: a path to open or to save as, and the
//! question before quitting with unsaved changes.

use std::path::PathBuf;

use super::app::{Dialog, EditorApp};
use super::file_dialogs::Purpose;

/// The buttons that pick a path for `purpose` instead of typing it.
pub(super) fn browse_buttons(app: &mut EditorApp, ui: &mut egui::Ui, purpose: Purpose) {
    ui.horizontal(|ui| {
        let start = app.project_path.clone();
        let start = start.as_deref().and_then(std::path::Path::parent);
        if purpose != Purpose::SaveAs && ui.button("Browse folders…").clicked() {
            app.file_dialogs.browse(purpose, true, start);
        }
        if purpose != Purpose::ExportFolder && ui.button("Browse files…").clicked() {
            app.file_dialogs.browse(purpose, false, start);
        }
        let folders = purpose == Purpose::ExportFolder;
        if ui
            .button("System dialog…")
            .on_hover_text("The desktop's own file dialog (through its XDG portal)")
            .clicked()
        {
            app.file_dialogs.native(purpose, folders);
        }
    });
}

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
                    browse_buttons(app, ui, Purpose::Open);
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
                    let edit = ui.text_edit_singleline(&mut path).labelled_by(label.id);
                    browse_buttons(app, ui, Purpose::SaveAs);
                    ui.horizontal(|ui| {
                        let entered =
                            edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
                        if ui.button("Save").clicked() || entered {
                            // A project is a .json file; a bare name gets the extension.
                            let mut file = PathBuf::from(path.trim());
                            if file.extension().is_none() {
                                file.set_extension("json");
                            }
                            app.save(Some(file));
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
            let modal = egui::Modal::new(egui::Id::unique("confirm quit")).show(ctx, |ui| {
                ui.label("The project has unsaved changes.");
                // Enter takes the choice that loses nothing, as the first button says.
                let enter = consume_enter(ui);
                ui.horizontal(|ui| {
                    if ui.button("Save and quit").clicked() || enter {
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
                ui.weak("Enter: save and quit. Escape: cancel.");
            });
            keep &= !modal.should_close();
            Dialog::ConfirmQuit
        }
        Dialog::ConfirmOpen(path) => {
            let modal = egui::Modal::new(egui::Id::unique("confirm open")).show(ctx, |ui| {
                ui.label(format!(
                    "The project has unsaved changes. Open {} anyway?",
                    super::steps::layout::file_name(&path)
                ));
                let enter = consume_enter(ui);
                ui.horizontal(|ui| {
                    if ui.button("Save and open").clicked() || enter {
                        app.save(None);
                        if !app.has_unsaved_changes() {
                            app.open_discarding_changes(&path);
                        }
                        keep = false;
                    }
                    if ui.button("Open without saving").clicked() {
                        app.open_discarding_changes(&path);
                        keep = false;
                    }
                    if ui.button("Cancel").clicked() {
                        keep = false;
                    }
                });
                ui.weak("Enter: save and open. Escape: cancel.");
            });
            keep &= !modal.should_close();
            Dialog::ConfirmOpen(path)
        }
    };
    // A dialog that opened another (Save with no file asks for one) gives way to it.
    if keep && app.dialog.is_none() {
        app.dialog = Some(next);
    }
}

/// Whether Enter was pressed this frame, taken so no widget under the dialog sees it too.
fn consume_enter(ui: &mut egui::Ui) -> bool {
    ui.input_mut(|input| input.consume_key(egui::Modifiers::NONE, egui::Key::Enter))
}
