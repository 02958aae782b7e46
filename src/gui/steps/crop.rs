//! Crop (paper section 6: "cropped to 1024x1024 and then downscaled"): one rectangle for every
//! image of the stack, drawn by dragging on any of them, and the working size.

use crate::capture::crop::CropRect;
use crate::gui::app::EditorApp;
use crate::gui::pictures::color_image;
use crate::render::ToneMapping;

pub fn settings(app: &mut EditorApp, ui: &mut egui::Ui) {
    let count = app.results.run.sources.len();
    if count > 0 {
        let last = count - 1;
        ui.add(egui::Slider::new(&mut app.views.crop_image, 0..=last).text("image"));
    }
    ui.checkbox(&mut app.views.crop_square, "Square");
    let [width, height] = app.results.run.source_size;
    let build = &mut app.project.build;
    let mut rect = build
        .crop
        .unwrap_or_else(|| CropRect::centered_square(width.max(1), height.max(1)));
    ui.label(format!("Source images: {width} x {height} px"));
    let mut changed = false;
    egui::Grid::new("crop numbers").show(ui, |ui| {
        for (label, value, limit) in [
            ("x", &mut rect.x, width),
            ("y", &mut rect.y, height),
            ("width", &mut rect.width, width),
            ("height", &mut rect.height, height),
        ] {
            let label = ui.label(label);
            changed |= ui
                .add(egui::DragValue::new(value).range(0..=limit.max(1)))
                .labelled_by(label.id)
                .changed();
            ui.end_row();
        }
    });
    if changed && rect.width > 0 && rect.height > 0 {
        build.crop = Some(rect);
    }
    if ui.button("Largest centred square").clicked() {
        build.crop = None;
    }
    ui.separator();
    let mut size = build.size.unwrap_or(crate::DEFAULT_SIZE);
    if super::integer_slider(ui, "Map width (texels)", &mut size, 16..=2048).changed() {
        build.size = Some(size);
    }
}

pub fn view(app: &mut EditorApp, ui: &mut egui::Ui) {
    let index = app
        .views
        .crop_image
        .min(app.results.run.sources.len().saturating_sub(1));
    let Some((name, picture)) = app.results.run.sources.get(index) else {
        ui.label("No capture loaded yet.");
        return;
    };
    ui.label(name.as_str());
    let texture = app.textures.get(
        ui.ctx(),
        &format!("source {index}"),
        app.results.generation,
        || color_image(picture, &ToneMapping::default()),
    );
    let response = super::fitted_image(ui, &texture, egui::Sense::drag());
    let [width, height] = app.results.run.source_size;
    let scale = response.rect.width() / width.max(1) as f32;
    let to_source = |p: egui::Pos2| {
        let local = (p - response.rect.min) / scale;
        egui::pos2(
            local.x.clamp(0.0, width as f32),
            local.y.clamp(0.0, height as f32),
        )
    };
    if response.drag_started() {
        app.views.crop_drag_start = response.interact_pointer_pos().map(to_source);
    }
    if let (Some(start), Some(now)) = (
        app.views.crop_drag_start,
        response.interact_pointer_pos().map(to_source),
    ) {
        if response.dragged() {
            let mut size = (now - start).abs();
            if app.views.crop_square {
                size = egui::Vec2::splat(size.x.min(size.y));
            }
            let origin = egui::pos2(
                if now.x < start.x {
                    start.x - size.x
                } else {
                    start.x
                },
                if now.y < start.y {
                    start.y - size.y
                } else {
                    start.y
                },
            );
            if size.x >= 2.0 && size.y >= 2.0 {
                app.project.build.crop = Some(CropRect {
                    x: origin.x as u32,
                    y: origin.y as u32,
                    width: size.x as u32,
                    height: size.y as u32,
                });
            }
        }
    }
    if response.drag_stopped() {
        app.views.crop_drag_start = None;
    }
    let rect = app
        .project
        .build
        .crop
        .unwrap_or_else(|| CropRect::centered_square(width.max(1), height.max(1)));
    let shown = egui::Rect::from_min_size(
        response.rect.min + egui::vec2(rect.x as f32, rect.y as f32) * scale,
        egui::vec2(rect.width as f32, rect.height as f32) * scale,
    );
    let painter = ui.painter_at(response.rect);
    painter.rect_stroke(
        shown,
        0.0,
        egui::Stroke::new(2.0, egui::Color32::YELLOW),
        egui::StrokeKind::Middle,
    );
    painter.text(
        shown.left_top() + egui::vec2(4.0, 4.0),
        egui::Align2::LEFT_TOP,
        format!("{} x {}", rect.width, rect.height),
        egui::FontId::proportional(14.0),
        egui::Color32::YELLOW,
    );
}
