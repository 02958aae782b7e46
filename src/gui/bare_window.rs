//! The yardstick of `bench editor`: an eframe window of the editor's size and renderer that
//! draws one empty panel. What it costs a frame is egui, the adapter and the display's own
//! price; the editor is measured as a ratio to it in the same run.

use std::path::PathBuf;

use super::frame_clock::FrameClock;

/// The bare window's state: its frame times and when to close.
struct BareWindow {
    clock: FrameClock,
    quit_after_frames: u64,
    frame_report: Option<PathBuf>,
}

impl eframe::App for BareWindow {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let started = std::time::Instant::now();
        let ctx = ui.ctx().clone();
        self.clock.tick(&ctx, true, false);
        egui::CentralPanel::default().show(ui, |_| {});
        if self.clock.frames() >= self.quit_after_frames {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        self.clock.ui_built(started);
    }

    fn on_exit(&mut self) {
        if let Some(path) = &self.frame_report {
            self.clock.write_report("bare", path);
        }
    }
}

/// Opens the bare window, draws `frames` frames and writes their times to `frame_report`.
pub fn run_bare_window(frames: u64, frame_report: Option<PathBuf>) -> crate::Result<()> {
    let app = BareWindow {
        clock: FrameClock::default(),
        quit_after_frames: frames,
        frame_report,
    };
    super::run_native_window(true, Box::new(move |_| Ok(Box::new(app))))
}
