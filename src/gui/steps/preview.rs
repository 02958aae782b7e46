//! Preview (paper section 4): the material on the wgpu sphere or plane under any BRDF, lights
//! and technique; drag to orbit, scroll to zoom; a split view compares two BRDFs side by side
//! (as the paper's Phong 5 against 60). Every edit here is uniforms for the next frame.

use std::sync::Arc;

use crate::brdf::BrdfModel;
use crate::gui::app::EditorApp;
use crate::gui::viewport::PreviewCallback;
use crate::lookup::Technique;
use crate::material::Material;
use crate::render::scene::{
    angles_of_direction, direction_from_angles, Light, DEFAULT_LIGHT_AZIMUTH_DEG,
};
use crate::render::{RenderSettings, SceneKind, ToneCurve};

/// What the preview shows that the project does not hold.
pub struct PreviewState {
    /// Show the compressed map (where there is one) instead of the full map.
    pub compressed: bool,
    /// Two views side by side, the second with `second_brdf`.
    pub split: bool,
    pub second_brdf: BrdfModel,
    /// Samples per pixel while editing (the project's own are for its render).
    pub samples: u32,
    /// Smoothed seconds per frame.
    pub frame_seconds: f64,
}

impl Default for PreviewState {
    fn default() -> Self {
        Self {
            compressed: true,
            split: false,
            second_brdf: "phong:exponent=60".parse().expect("a valid model"),
            samples: 1,
            frame_seconds: 0.0,
        }
    }
}

/// The models offered, with their defaults.
const MODELS: [&str; 4] = ["lambert", "phong", "blinn-phong", "ggx"];

/// A BRDF's model (a combo box named `label`) and its parameters.
fn brdf_editor(ui: &mut egui::Ui, label: &str, brdf: &mut BrdfModel) {
    egui::ComboBox::from_label(label)
        .selected_text(brdf.name())
        .show_ui(ui, |ui| {
            for name in MODELS {
                if ui.selectable_label(brdf.name() == name, name).clicked() {
                    *brdf = name.parse().expect("a model name");
                }
            }
        });
    for (name, value) in brdf.parameters() {
        let mut edited = value;
        let range = match name {
            "exponent" => 0.0..=500.0,
            "roughness" => crate::brdf::ggx::MIN_ROUGHNESS..=1.0,
            _ => 0.0..=1.0,
        };
        let logarithmic = name == "exponent";
        let slider = egui::Slider::new(&mut edited, range)
            .text(name)
            .logarithmic(logarithmic);
        if ui.add(slider).changed() {
            // A value the model refuses (diffuse + specular above 1) is not taken.
            if let Ok(changed) = brdf.with_parameter(name, edited) {
                *brdf = changed;
            }
        }
    }
}

/// The first light as elevation, azimuth, intensity and colour (its brightest channel 1; a
/// point light shows as its direction from the origin).
fn light_angles(light: &Light) -> (f32, f32, f32, [f32; 3]) {
    let (vector, colour) = light.vector_and_colour();
    let (elevation, azimuth) = angles_of_direction(vector);
    let intensity = colour.max_element();
    let tint = if intensity > 0.0 {
        (colour / intensity).to_array()
    } else {
        [1.0; 3]
    };
    (elevation, azimuth, intensity, tint)
}

/// The direction toward a light that puts its highlight where the pointer is on the sphere:
/// the sphere's normal under the pointer (orthographic camera; outside the silhouette, its
/// edge), from the camera's frame into the world's.
fn light_under_pointer(
    camera: &crate::render::Camera,
    rect: egui::Rect,
    pointer: egui::Pos2,
) -> glam::Vec3 {
    let scale = camera.half_extent * 2.0 / rect.width().min(rect.height()).max(1.0);
    let offset = (pointer - rect.center()) * scale;
    let mut across = glam::Vec2::new(offset.x, -offset.y);
    if across.length() > 0.999 {
        across = across.normalize() * 0.999;
    }
    let toward_camera = camera.direction();
    let right = glam::Vec3::Y
        .cross(toward_camera)
        .normalize_or(glam::Vec3::X);
    let up = toward_camera.cross(right);
    let depth = (1.0 - across.length_squared()).max(0.0).sqrt();
    (right * across.x + up * across.y + toward_camera * depth).normalize()
}

/// The capture's own BRDF and rho (fitted to its photographs' brightness): a button that takes
/// them, so a render under a photograph's light has its brightness, and what the fit left.
fn capture_brdf_choice(
    ui: &mut egui::Ui,
    render: &mut RenderSettings,
    fitted: Option<crate::brdf::CaptureBrdf>,
) {
    let Some(fit) = fitted else {
        return;
    };
    let chosen = render.brdf == fit.brdf
        && render.rho == Some(fit.rho)
        && render.light_azimuth_gains == fit.azimuth_gains;
    // The capture's gains by azimuth belong to its BRDF: another model leaves them.
    if render.brdf != fit.brdf && !render.light_azimuth_gains.is_empty() {
        render.light_azimuth_gains.clear();
    }
    ui.horizontal(|ui| {
        let button = ui
            .add_enabled(!chosen, egui::Button::new("Use the capture's BRDF"))
            .on_hover_text(format!(
                "{} with rho {:.3}{}: the BRDF the photographs were lit with, fitted to their \
                 brightness at each light elevation (within {:.1}% of a_max); a light at a \
                 photograph's angles then renders it as bright as it was photographed",
                fit.brdf,
                fit.rho,
                if fit.azimuth_gains.is_empty() {
                    String::new()
                } else {
                    format!(" and gains by light azimuth {:.2?}", fit.azimuth_gains)
                },
                fit.residual * 100.0
            ));
        if button.clicked() {
            render.brdf = fit.brdf;
            render.rho = Some(fit.rho);
            render.light_azimuth_gains = fit.azimuth_gains.clone();
        }
        if chosen {
            ui.weak("the capture's");
        }
    });
}

pub fn settings(app: &mut EditorApp, ui: &mut egui::Ui) {
    let render = &mut app.project.render;
    ui.horizontal(|ui| {
        ui.selectable_value(&mut render.scene, SceneKind::Sphere, "Sphere");
        ui.selectable_value(&mut render.scene, SceneKind::Plane, "Plane");
    });
    brdf_editor(ui, "BRDF model", &mut render.brdf);
    // The build's report holds the fit; asking the material would fit again every frame.
    let fitted = app
        .results
        .run
        .report
        .as_ref()
        .and_then(|report| report.capture_brdf.clone());
    capture_brdf_choice(ui, render, fitted);
    ui.separator();
    ui.label("Light");
    if render.lights.is_empty() {
        render
            .lights
            .push(Light::directional(45.0, DEFAULT_LIGHT_AZIMUTH_DEG));
    }
    let (mut elevation, mut azimuth, mut intensity, mut tint) = light_angles(&render.lights[0]);
    let mut changed = ui
        .add(egui::Slider::new(&mut elevation, 0.0..=90.0).text("elevation (deg)"))
        .changed();
    changed |= ui
        .add(egui::Slider::new(&mut azimuth, -180.0..=180.0).text("azimuth (deg)"))
        .changed();
    changed |= ui
        .add(egui::Slider::new(&mut intensity, 0.0..=10.0).text("intensity"))
        .changed();
    ui.horizontal(|ui| {
        changed |= egui::color_picker::color_edit_button_rgb(ui, &mut tint).changed();
        ui.label("colour");
    });
    if changed {
        render.lights[0] = Light::Directional {
            direction: direction_from_angles(elevation, azimuth),
            radiance: glam::Vec3::from(tint) * intensity,
        };
    }
    ui.weak("Drag the view to orbit; right-drag (or Shift+drag) to move the light.");
    ui.separator();
    egui::ComboBox::from_label("Technique")
        .selected_text(render.technique.name())
        .show_ui(ui, |ui| {
            for technique in Technique::ALL {
                ui.selectable_value(&mut render.technique, technique, technique.name());
            }
        });
    let mut own_rho = render.rho.is_none();
    ui.checkbox(&mut own_rho, "The map's own rho");
    if own_rho {
        render.rho = None;
    } else {
        let rho = render.rho.get_or_insert(1.0);
        ui.add(
            egui::Slider::new(rho, 0.01..=100.0)
                .logarithmic(true)
                .text("rho"),
        );
    }
    ui.add(egui::Slider::new(&mut render.uv_repeat, 0.25..=16.0).text("repeat"));
    let tone = &mut app.project.tone;
    ui.add(egui::Slider::new(&mut tone.exposure_stops, -8.0..=8.0).text("exposure (stops)"));
    ui.horizontal(|ui| {
        ui.selectable_value(&mut tone.curve, ToneCurve::Filmic, "filmic");
        ui.selectable_value(&mut tone.curve, ToneCurve::Clamp, "clamp");
    });
    ui.separator();
    let state = &mut app.views.preview;
    let has_compressed = app.results.run.compressed.is_some();
    ui.add_enabled(
        has_compressed,
        egui::Checkbox::new(&mut state.compressed, "Show the compressed map"),
    )
    .on_disabled_hover_text("nothing is compressed: tick Compress the map in Compress");
    ui.add(egui::Slider::new(&mut state.samples, 1..=16).text("samples per pixel"));
    ui.checkbox(&mut state.split, "Split view: compare a second BRDF");
    if state.split {
        brdf_editor(ui, "second BRDF model", &mut state.second_brdf);
    }
    ui.separator();
    ui.label(format!("frame {:.1} ms", state.frame_seconds * 1000.0));
    if let Some(adapter) = &app.adapter {
        ui.label(adapter.as_str());
    }
}

pub fn view(app: &mut EditorApp, ui: &mut egui::Ui) {
    let dt = ui.ctx().input(|i| i.unstable_dt) as f64;
    let state = &mut app.views.preview;
    state.frame_seconds = if state.frame_seconds == 0.0 {
        dt
    } else {
        state.frame_seconds * 0.9 + dt * 0.1
    };
    let material = match (&app.results.run.compressed, &app.results.run.map) {
        (Some(compressed), _) if state.compressed => Arc::clone(compressed),
        (_, Some(map)) => Arc::clone(map),
        _ => {
            ui.label("No shading map yet.");
            return;
        }
    };
    if let Err(error) = &app.gpu {
        ui.label(format!("No GPU preview: {error}"));
        return;
    }
    let compressed = matches!(*material, Material::Compressed(_));
    let key = app.results.generation * 2 + compressed as u64;
    let available = ui.available_rect_before_wrap();
    let response = ui.allocate_rect(available, egui::Sense::drag());
    // One view, or two side by side.
    let rects: Vec<egui::Rect> = if app.views.preview.split {
        let (left, right) = available.split_left_right_at_fraction(0.5);
        vec![left, right]
    } else {
        vec![available]
    };
    let render = &mut app.project.render;
    let moves_light = response.dragged_by(egui::PointerButton::Secondary)
        || (response.dragged() && ui.input(|i| i.modifiers.shift));
    if let (true, Some(pointer)) = (moves_light, response.interact_pointer_pos()) {
        let view = rects
            .iter()
            .rev()
            .find(|rect| rect.contains(pointer))
            .unwrap_or(&rects[0]);
        let direction = light_under_pointer(&render.camera, *view, pointer);
        let colour = render
            .lights
            .first()
            .map(|light| light.vector_and_colour().1)
            .unwrap_or(glam::Vec3::ONE);
        let light = Light::Directional {
            direction,
            radiance: colour,
        };
        match render.lights.first_mut() {
            Some(first) => *first = light,
            None => render.lights.push(light),
        }
    }
    let camera = &mut render.camera;
    if response.dragged() && !moves_light {
        let delta = response.drag_delta();
        camera.azimuth_deg = (camera.azimuth_deg - delta.x * 0.4 + 540.0) % 360.0 - 180.0;
        camera.elevation_deg = (camera.elevation_deg + delta.y * 0.4).clamp(-89.0, 89.0);
    }
    if response.hovered() {
        let scroll = ui.ctx().input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            camera.half_extent = (camera.half_extent * (1.0 - scroll * 0.002)).clamp(0.2, 5.0);
        }
    }
    let brdfs = [app.project.render.brdf, app.views.preview.second_brdf];
    let pixels_per_point = ui.ctx().pixels_per_point();
    for (index, (rect, brdf)) in rects.into_iter().zip(brdfs).enumerate() {
        let min = (rect.min.to_vec2() * pixels_per_point).round();
        let size = (rect.size() * pixels_per_point).round();
        if size.x < 1.0 || size.y < 1.0 {
            continue;
        }
        let settings = RenderSettings {
            width: size.x as u32,
            height: size.y as u32,
            samples_per_pixel: app.views.preview.samples,
            brdf,
            ..app.project.render.clone()
        };
        let callback = PreviewCallback {
            view: index,
            material: Arc::clone(&material),
            material_key: key,
            settings,
            tone: app.project.tone,
            origin: [min.x.max(0.0) as u32, min.y.max(0.0) as u32],
            target_format: app.target_format,
        };
        ui.painter()
            .add(egui_wgpu::Callback::new_paint_callback(rect, callback));
    }
    // The renderer's refusal (a map beyond what the adapter holds) is said where the sphere
    // would be, not left as an empty view.
    if let Some(error) = crate::gui::viewport::last_error(app.render_state.as_ref()) {
        let painter = ui.painter_at(available);
        let galley = painter.layout(
            format!("The preview cannot draw this material: {error}"),
            egui::FontId::proportional(15.0),
            ui.visuals().error_fg_color,
            (available.width() - 32.0).max(32.0),
        );
        painter.galley(
            available.min + egui::vec2(16.0, 16.0),
            galley,
            egui::Color32::RED,
        );
    }
}
