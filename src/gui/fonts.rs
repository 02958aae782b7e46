//! Fonts: egui's bundled ones, then DejaVu Sans where the system has it, for the symbols they
//! lack (egui_file's folder and file icons, arrows), which would otherwise draw as boxes.

use std::sync::Arc;

const FALLBACK_FONT: &str = crate::io::DEJAVU_SANS_PATH;

/// Adds the fallback font to every family, after egui's own; without the file, nothing changes.
pub fn install_fallback(ctx: &egui::Context) {
    let Ok(bytes) = std::fs::read(FALLBACK_FONT) else {
        return;
    };
    let mut fonts = egui::FontDefinitions::default();
    fonts
        .font_data
        .insert("dejavu".into(), Arc::new(egui::FontData::from_owned(bytes)));
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts
            .families
            .entry(family)
            .or_default()
            .push("dejavu".into());
    }
    ctx.set_fonts(fonts);
}
