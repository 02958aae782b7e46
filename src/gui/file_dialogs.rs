//! Picking files and folders: egui_file's in-window browser, which works everywhere (tests
//! included), and the desktop's own dialog through rfd's XDG portal, run on a thread of its own
//! so the window keeps drawing while it is open. Either answers with a path for a purpose.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{channel, Receiver};

use super::app::EditorApp;

/// What a picked path is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// A project file, or a capture folder (or its `dirs.lp` / `capture.json`).
    Open,
    /// Where to save the project.
    SaveAs,
    /// The folder to export into.
    ExportFolder,
}

/// The dialogs now open.
#[derive(Default)]
pub struct FileDialogs {
    browser: Option<(egui_file::FileDialog, Purpose)>,
    native: Option<(Receiver<Option<PathBuf>>, Purpose)>,
}

impl FileDialogs {
    /// Opens the in-window browser, for a folder or for a file.
    pub fn browse(&mut self, purpose: Purpose, folders: bool, start: Option<&Path>) {
        let dialog = match (purpose, folders) {
            (Purpose::SaveAs, _) => egui_file::FileDialog::save_file(),
            (_, true) => egui_file::FileDialog::select_folder(),
            (_, false) => egui_file::FileDialog::open_file(),
        };
        // Its own button text, apart from the window's other "Open" buttons.
        let title = match (purpose, folders) {
            (Purpose::SaveAs, _) => "Save the project as",
            (Purpose::ExportFolder, _) => "Export into a folder",
            (Purpose::Open, true) => "Open a capture folder",
            (Purpose::Open, false) => "Open a project or a capture's light file",
        };
        // Its own title (the default's emoji is not in egui's fonts) and button text, apart
        // from the window's other "Open" buttons.
        let dialog = dialog
            .title(title)
            .open_button_text("Choose".into())
            .save_button_text("Choose".into());
        let mut dialog = match start {
            Some(path) => dialog.initial_path(path),
            None => dialog,
        };
        dialog.open();
        self.browser = Some((dialog, purpose));
    }

    /// Opens the desktop's dialog on a thread; where the desktop has none, nothing comes back.
    pub fn native(&mut self, purpose: Purpose, folders: bool) {
        let (sender, receiver) = channel();
        let spawned = std::thread::Builder::new()
            .name("file dialog".into())
            .spawn(move || {
                let dialog = rfd::FileDialog::new();
                let picked = match (purpose, folders) {
                    (Purpose::SaveAs, _) => dialog.add_filter("project", &["json"]).save_file(),
                    (_, true) => dialog.pick_folder(),
                    (_, false) => dialog.pick_file(),
                };
                let _ = sender.send(picked);
            });
        if spawned.is_ok() {
            self.native = Some((receiver, purpose));
        }
    }

    /// Whether a dialog is open.
    pub fn is_open(&self) -> bool {
        self.browser.is_some() || self.native.is_some()
    }

    /// Shows the browser, and returns a path picked in either dialog this frame.
    fn picked(&mut self, ctx: &egui::Context) -> Option<(PathBuf, Purpose)> {
        if let Some((receiver, purpose)) = &self.native {
            match receiver.try_recv() {
                Ok(picked) => {
                    let purpose = *purpose;
                    self.native = None;
                    return picked.map(|path| (path, purpose));
                }
                Err(std::sync::mpsc::TryRecvError::Disconnected) => self.native = None,
                Err(std::sync::mpsc::TryRecvError::Empty) => {
                    ctx.request_repaint_after(std::time::Duration::from_millis(100))
                }
            }
        }
        let (dialog, purpose) = self.browser.as_mut()?;
        dialog.show(ctx);
        let purpose = *purpose;
        if dialog.selected() {
            let path = dialog.path().map(Path::to_path_buf);
            self.browser = None;
            return path.map(|path| (path, purpose));
        }
        if !dialog.visible() {
            self.browser = None;
        }
        None
    }
}

/// Shows the open dialogs and acts on what was picked.
pub fn show(app: &mut EditorApp, ctx: &egui::Context) {
    let Some((path, purpose)) = app.file_dialogs.picked(ctx) else {
        return;
    };
    match purpose {
        Purpose::Open => {
            app.dialog = None;
            app.open(&path);
        }
        Purpose::SaveAs => {
            app.dialog = None;
            app.save(Some(path));
        }
        Purpose::ExportFolder => app.views.export_folder = path.display().to_string(),
    }
}
