//! Crop (paper section 6: "cropped to 1024x1024 and then downscaled"): one rectangle for every
//! image of the stack, drawn by dragging on any of them, the working size, and polygon masks of
//! the regions the tiling may take patches from or must avoid (section 3.3's synthesis).
//! Scroll zooms about the pointer, a middle-drag pans.

use crate::capture::crop::CropRect;
use crate::gui::app::EditorApp;
use crate::gui::pictures::color_image;
use crate::render::ToneMapping;
use crate::synth::{MaskPolygon, MaskSource};

/// The crop view's closest zoom (32 screen points a source pixel at a fitted 512).
pub const MAX_ZOOM: f32 = 32.0;

/// What a primary drag or click on the image does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CropTool {
    /// Drag the crop rectangle.
    Rectangle,
    /// Click the corners of a region the tiling may use (double-click closes it).
    MaskUse,
    /// Click the corners of a region the tiling must avoid.
    MaskAvoid,
}

pub fn settings(app: &mut EditorApp, ui: &mut egui::Ui) {
    let count = app.results.run.sources.len();
    if count > 0 {
        let last = count - 1;
        ui.add(egui::Slider::new(&mut app.views.crop_image, 0..=last).text("image"));
    }
    ui.horizontal(|ui| {
        let tool = &mut app.views.crop_tool;
        ui.selectable_value(tool, CropTool::Rectangle, "Crop");
        ui.selectable_value(tool, CropTool::MaskUse, "Mask: use");
        ui.selectable_value(tool, CropTool::MaskAvoid, "Mask: avoid");
    });
    ui.checkbox(&mut app.views.crop_square, "Square");
    let [width, height] = app.results.run.source_size;
    let build = &mut app.project.build;
    let mut rect = crop_or_default(build.crop, [width, height]);
    ui.label(format!("Source images: {width} x {height} px"));
    let mut changed = [false; 4];
    egui::Grid::new("crop numbers").show(ui, |ui| {
        for ((label, value, limit), changed) in [
            ("x", &mut rect.x, width),
            ("y", &mut rect.y, height),
            ("width", &mut rect.width, width),
            ("height", &mut rect.height, height),
        ]
        .into_iter()
        .zip(&mut changed)
        {
            let label = ui.label(label);
            *changed = ui
                .add(egui::DragValue::new(value).range(0..=limit.max(1)))
                .labelled_by(label.id)
                .changed();
            ui.end_row();
        }
    });
    if app.views.crop_square {
        // A typed side sets both, within the image from the crop's corner.
        let most = width
            .saturating_sub(rect.x)
            .min(height.saturating_sub(rect.y));
        if changed[2] {
            rect.width = rect.width.min(most);
            rect.height = rect.width;
        } else if changed[3] {
            rect.height = rect.height.min(most);
            rect.width = rect.height;
        }
    }
    if changed.contains(&true) && rect.width > 0 && rect.height > 0 {
        build.crop = Some(rect);
    }
    if ui.button("Largest centred square").clicked() {
        build.crop = None;
    }
    ui.separator();
    let crop_width = crop_or_default(build.crop, [width, height]).width;
    let mut size = map_width(build, [width, height]);
    if super::integer_slider(ui, "Map width (texels)", &mut size, 16..=2048).changed() {
        build.size = Some(size);
    }
    // The crop's pixels per texel, as the build warns of it (see `resample_capture`).
    let upscale = size as f64 / crop_width.max(1) as f64;
    if width > 0 && upscale > 1.0 {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            format!(
                "the crop is {crop_width} pixels wide: upscaled {upscale:.1}x, the map will look \
                 blurred (a width of {crop_width} or less keeps every texel a photograph's)"
            ),
        );
    }
    ui.separator();
    let polygons = match &build.tile_mask {
        Some(MaskSource::Polygons(polygons)) => polygons.len(),
        _ => 0,
    };
    ui.label(format!("Tiling masks: {polygons} polygons"));
    ui.horizontal(|ui| {
        if ui
            .add_enabled(
                app.views.mask_points.len() >= 3,
                egui::Button::new("Close polygon"),
            )
            .clicked()
        {
            close_polygon(app);
        }
        if ui.button("Clear masks").clicked() {
            app.project.build.tile_mask = None;
            app.views.mask_points.clear();
        }
    });
    ui.horizontal(|ui| {
        ui.label(format!("zoom {:.1}x", app.views.crop_zoom));
        if ui.button("Fit").clicked() {
            app.views.crop_zoom = 1.0;
            app.views.crop_pan = egui::Vec2::ZERO;
        }
    });
    ui.weak(
        "Scroll to zoom, middle-drag to pan; with a mask tool, click corners and \
             double-click to close.",
    );
}

/// The crop, or the largest centred square of images of `source` pixels the build takes
/// without one.
fn crop_or_default(crop: Option<CropRect>, [width, height]: [u32; 2]) -> CropRect {
    crop.unwrap_or_else(|| CropRect::centered_square(width.max(1), height.max(1)))
}

/// The map's width as the build makes it: the project's, or the default for its crop.
pub(super) fn map_width(build: &crate::BuildOptions, source: [u32; 2]) -> u32 {
    build
        .size
        .unwrap_or_else(|| crate::pipeline::default_width(crop_or_default(build.crop, source)))
}

/// Ends the polygon being drawn: its corners, from source pixels into the map's texels (the
/// synthesis reads masks on the map), join the project's tiling mask.
fn close_polygon(app: &mut EditorApp) {
    let points = std::mem::take(&mut app.views.mask_points);
    if points.len() < 3 {
        return;
    }
    let [width, height] = app.results.run.source_size;
    let build = &mut app.project.build;
    let crop = crop_or_default(build.crop, [width, height]);
    let texels_per_pixel = map_width(build, [width, height]) as f64 / crop.width as f64;
    let polygon = MaskPolygon {
        points: points
            .iter()
            .map(|p| {
                [
                    (p.x as f64 - crop.x as f64) * texels_per_pixel,
                    (p.y as f64 - crop.y as f64) * texels_per_pixel,
                ]
            })
            .collect(),
        include: app.views.crop_tool == CropTool::MaskUse,
    };
    match &mut build.tile_mask {
        Some(MaskSource::Polygons(polygons)) => polygons.push(polygon),
        mask => *mask = Some(MaskSource::Polygons(vec![polygon])),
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
    let area = ui.available_rect_before_wrap();
    let response = ui.allocate_rect(area, egui::Sense::click_and_drag());
    let [width, height] = app.results.run.source_size;
    let source = egui::vec2(width.max(1) as f32, height.max(1) as f32);
    zoom_and_pan(app, ui, &response, area, source);
    let scale = (area.width() / source.x).min(area.height() / source.y) * app.views.crop_zoom;
    let image = egui::Rect::from_center_size(area.center() + app.views.crop_pan, source * scale);
    let to_source = |p: egui::Pos2| {
        let local = (p - image.min) / scale;
        egui::pos2(local.x.clamp(0.0, source.x), local.y.clamp(0.0, source.y))
    };
    let to_screen = |p: egui::Pos2| image.min + p.to_vec2() * scale;
    let painter = ui.painter_at(area);
    let whole = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
    painter.image(texture.id(), image, whole, egui::Color32::WHITE);

    match app.views.crop_tool {
        CropTool::Rectangle => drag_crop(app, ui, &response, to_source),
        CropTool::MaskUse | CropTool::MaskAvoid => {
            if response.double_clicked() {
                close_polygon(app);
            } else if response.clicked() {
                if let Some(pointer) = response.interact_pointer_pos() {
                    app.views.mask_points.push(to_source(pointer));
                }
            }
        }
    }

    let rect = crop_or_default(app.project.build.crop, [width, height]);
    let shown = egui::Rect::from_min_max(
        to_screen(egui::pos2(rect.x as f32, rect.y as f32)),
        to_screen(egui::pos2(
            (rect.x + rect.width) as f32,
            (rect.y + rect.height) as f32,
        )),
    );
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
    draw_masks(app, &painter, rect, &to_screen);
}

/// Scroll zooms about the pointer (the source point under it stays put); a middle-drag pans.
fn zoom_and_pan(
    app: &mut EditorApp,
    ui: &egui::Ui,
    response: &egui::Response,
    area: egui::Rect,
    source: egui::Vec2,
) {
    let views = &mut app.views;
    if response.dragged_by(egui::PointerButton::Middle) {
        views.crop_pan += response.drag_delta();
    }
    let scroll = ui.input(|i| i.smooth_scroll_delta.y);
    if let (true, Some(pointer)) = (scroll != 0.0 && response.hovered(), response.hover_pos()) {
        let zoom = (views.crop_zoom * (scroll * 0.004).exp()).clamp(1.0, MAX_ZOOM);
        let factor = zoom / views.crop_zoom;
        // The pointer's offset from the image's centre scales with the zoom.
        let centre = area.center() + views.crop_pan;
        views.crop_pan += (pointer - centre) * (1.0 - factor);
        views.crop_zoom = zoom;
    }
    // The image never leaves the view entirely.
    let fit = (area.width() / source.x).min(area.height() / source.y);
    let half = source * fit * views.crop_zoom * 0.5;
    views.crop_pan = views.crop_pan.clamp(-half, half);
}

/// A primary drag draws the crop (square where Square is ticked).
fn drag_crop(
    app: &mut EditorApp,
    ui: &egui::Ui,
    response: &egui::Response,
    to_source: impl Fn(egui::Pos2) -> egui::Pos2,
) {
    if !response.dragged_by(egui::PointerButton::Primary) && !response.drag_stopped() {
        return;
    }
    if response.drag_started_by(egui::PointerButton::Primary) {
        // Where the button went down, not where egui saw a drag (past its threshold, which
        // on a slow frame is tens of pixels further).
        let pressed = ui.input(|i| i.pointer.press_origin());
        app.views.crop_drag_start = pressed
            .or_else(|| response.interact_pointer_pos())
            .map(&to_source);
    }
    if let (Some(start), Some(now)) = (
        app.views.crop_drag_start,
        response.interact_pointer_pos().map(&to_source),
    ) {
        if response.dragged_by(egui::PointerButton::Primary) {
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
}

/// The project's mask polygons (green: use, red: avoid) and the one being drawn.
fn draw_masks(
    app: &EditorApp,
    painter: &egui::Painter,
    crop: CropRect,
    to_screen: &dyn Fn(egui::Pos2) -> egui::Pos2,
) {
    let pixels_per_texel =
        crop.width as f64 / map_width(&app.project.build, app.results.run.source_size) as f64;
    if let Some(MaskSource::Polygons(polygons)) = &app.project.build.tile_mask {
        for polygon in polygons {
            let colour = if polygon.include {
                egui::Color32::from_rgb(80, 220, 120)
            } else {
                egui::Color32::from_rgb(240, 80, 80)
            };
            let points: Vec<egui::Pos2> = polygon
                .points
                .iter()
                .map(|p| {
                    to_screen(egui::pos2(
                        (crop.x as f64 + p[0] * pixels_per_texel) as f32,
                        (crop.y as f64 + p[1] * pixels_per_texel) as f32,
                    ))
                })
                .collect();
            painter.add(egui::Shape::closed_line(
                points,
                egui::Stroke::new(2.0, colour),
            ));
        }
    }
    let drawing: Vec<egui::Pos2> = app
        .views
        .mask_points
        .iter()
        .map(|p| to_screen(*p))
        .collect();
    for point in &drawing {
        painter.circle_filled(*point, 3.0, egui::Color32::WHITE);
    }
    painter.add(egui::Shape::line(
        drawing,
        egui::Stroke::new(1.5, egui::Color32::WHITE),
    ));
}
