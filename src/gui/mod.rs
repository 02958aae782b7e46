//! The editor (feature `gui`): an eframe application over the same library calls as the CLI,
//! on the project document. Long work runs on a worker thread; the preview draws with the wgpu
//! renderer on eframe's device.

pub mod app;
pub mod bare_window;
pub(crate) mod dialogs;
pub mod file_dialogs;
mod fonts;
pub mod frame_clock;
pub mod options;
pub mod pictures;
pub mod remembered;
pub mod steps;
pub mod viewport;
pub mod worker;

pub use app::EditorApp;
pub use options::EditorOptions;

/// Whether a display is there to open a window on (X11 or Wayland; other systems always have
/// one).
pub fn display_available() -> bool {
    if cfg!(any(target_os = "windows", target_os = "macos")) {
        return true;
    }
    ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|name| std::env::var_os(name).is_some_and(|v| !v.is_empty()))
}

/// Opens the editor window and runs it until it closes.
pub fn run_editor(options: EditorOptions) -> crate::Result<()> {
    let measured = options.frame_report.is_some();
    run_native_window(
        measured,
        Box::new(move |cc| Ok(Box::new(EditorApp::new(cc, options)))),
    )
}

/// Runs `app` in the editor's window (its size, title and wgpu renderer); a `measured` run
/// draws without waiting for the display's refresh, so its frame times are the frames' own.
fn run_native_window(measured: bool, app: eframe::AppCreator<'static>) -> crate::Result<()> {
    let mut wgpu_options = egui_wgpu::WgpuConfiguration::default();
    if measured {
        wgpu_options.surface.present_mode = wgpu::PresentMode::AutoNoVsync;
    }
    let native = eframe::NativeOptions {
        wgpu_options,
        viewport: egui::ViewportBuilder::default()
            .with_title("shadingmap")
            .with_inner_size([1280.0, 800.0])
            .with_drag_and_drop(true),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    eframe::run_native("shadingmap", native, app).map_err(|e| crate::Error::Gpu {
        adapter: "the window's".into(),
        operation: "editor start",
        message: e.to_string(),
    })
}
