//! The editor's steps, in the data flow's order (DESIGN section 3): each shows its view in the
//! middle of the window and its settings on the right, and edits the project document only.

pub mod compress;
pub mod crop;
pub mod export;
pub mod import;
pub mod layout;
pub mod linearize;
pub mod preview;
pub mod tile;

/// What the views remember that is not part of the project (which image, which slice).
pub struct Views {
    /// The capture image the crop is drawn on.
    pub crop_image: usize,
    /// The capture `crop_image` was chosen for (a new capture starts on its brightest image).
    pub crop_image_of: Option<std::path::PathBuf>,
    /// Keep the crop square while dragging.
    pub crop_square: bool,
    /// Where a crop drag started, in source pixels.
    pub crop_drag_start: Option<egui::Pos2>,
    /// What a primary drag or click on the crop view does.
    pub crop_tool: crop::CropTool,
    /// The crop view's zoom (1: the image fits) and pan, in points.
    pub crop_zoom: f32,
    pub crop_pan: egui::Vec2,
    /// The mask polygon being drawn, in source pixels.
    pub mask_points: Vec<egui::Pos2>,
    /// Whether the tile's width and height move together.
    pub tile_sides_linked: bool,
    /// The slice the linearize and tile views show.
    pub slice: usize,
    /// The sector of light azimuth they show, where the map has several.
    pub sector: usize,
    pub preview: preview::PreviewState,
    /// The folder the export step writes to.
    pub export_folder: String,
    /// Whether the model comparison fits the paper's brute force too.
    pub compare_paper: bool,
    /// The RMS "the smallest model that looks the same" may stray from the full map.
    pub model_budget: f64,
    /// Which outputs Export writes.
    pub export_choice: crate::project::ExportChoice,
    /// Which engine formats "Export for engines" writes: KTX2, OpenEXR, PNG, shader snippets.
    pub engine_formats: [bool; 4],
    /// How the KTX2 map's texels are stored (`export --gpu-format`).
    pub engine_encoding: crate::export::MapEncoding,
    /// Whether the KTX2 levels are zstd-supercompressed (`export --supercompression`).
    pub engine_zstd: bool,
}

/// The RMS error (linear radiance, 0..1 for 8-bit captures) the budgets start at; the bundled
/// weave at 128x128 needs 10 slices for it (docs/accuracy.md, "Only what a scene needs").
pub const DEFAULT_BUDGET: f64 = 0.02;

impl Default for Views {
    fn default() -> Self {
        Self {
            crop_image: 0,
            crop_image_of: None,
            crop_square: true,
            crop_drag_start: None,
            crop_tool: crop::CropTool::Rectangle,
            crop_zoom: 1.0,
            crop_pan: egui::Vec2::ZERO,
            mask_points: Vec::new(),
            tile_sides_linked: true,
            slice: 4,
            sector: 0,
            preview: preview::PreviewState::default(),
            export_folder: "out/editor".into(),
            compare_paper: false,
            model_budget: DEFAULT_BUDGET,
            export_choice: crate::project::ExportChoice::default(),
            engine_formats: [true; 4],
            engine_encoding: crate::export::MapEncoding::HalfFloat,
            engine_zstd: true,
        }
    }
}

/// A step of the editor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    Import,
    Crop,
    Linearize,
    Tile,
    Compress,
    Preview,
    Export,
}

impl Step {
    pub const ALL: [Step; 7] = [
        Step::Import,
        Step::Crop,
        Step::Linearize,
        Step::Tile,
        Step::Compress,
        Step::Preview,
        Step::Export,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Step::Import => "Import",
            Step::Crop => "Crop",
            Step::Linearize => "Linearize",
            Step::Tile => "Tile",
            Step::Compress => "Compress",
            Step::Preview => "Preview",
            Step::Export => "Export",
        }
    }
}

/// A one-line text field over a value kept elsewhere (a path in the project): what is typed
/// goes into a buffer kept by the field's id while it has focus, so the stored value, shown
/// when the field is idle, never overwrites the typing. The text comes back once, on Enter or
/// when the focus leaves, where it differs from `current`; Escape drops it.
pub(super) fn committed_text_field(
    ui: &mut egui::Ui,
    id_salt: &str,
    current: &str,
    label: egui::Id,
) -> Option<String> {
    let id = ui.make_persistent_id(id_salt);
    let mut buffer = ui
        .data_mut(|d| d.get_temp::<String>(id))
        .unwrap_or_else(|| current.to_owned());
    let response = ui
        .add(egui::TextEdit::singleline(&mut buffer).id(id.with("field")))
        .labelled_by(label);
    if response.has_focus() {
        ui.data_mut(|d| d.insert_temp(id, buffer));
        return None;
    }
    ui.data_mut(|d| d.remove::<String>(id));
    let escaped = ui.input(|i| i.key_pressed(egui::Key::Escape));
    (response.lost_focus() && !escaped && buffer.trim() != current.trim())
        .then(|| buffer.trim().to_owned())
}

/// A slider over an integer setting, named by `label`.
pub(super) fn integer_slider(
    ui: &mut egui::Ui,
    label: &str,
    value: &mut u32,
    range: std::ops::RangeInclusive<u32>,
) -> egui::Response {
    ui.add(egui::Slider::new(value, range).text(label))
}

/// The map a view of slices shows: the one map, or sector `sector` of maps per sector (None
/// for a compressed material).
pub(super) fn shown_map(material: &crate::Material, sector: usize) -> Option<&crate::ShadingMap> {
    let sectors = material.full()?;
    Some(&sectors.maps()[sector.min(sectors.count() - 1)])
}

/// An image fitted inside the available space, keeping its aspect; returns its rectangle.
pub(super) fn fitted_image(
    ui: &mut egui::Ui,
    texture: &egui::TextureHandle,
    sense: egui::Sense,
) -> egui::Response {
    let available = ui.available_size();
    let size = texture.size_vec2();
    let scale = (available.x / size.x).min(available.y / size.y).max(0.01);
    ui.add(
        egui::Image::new(texture)
            .fit_to_exact_size(size * scale)
            .sense(sense),
    )
}
