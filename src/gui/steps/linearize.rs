//! Linearize (Eq. 1): the slice count; the captured images' average radiance against their
//! light's elevation beside the linear targets r_i = i a_max / (N - 1); the slices one by one.

use egui_plot::{HLine, Legend, Plot, Points};

use crate::gui::app::EditorApp;
use crate::gui::pictures::color_image;
use crate::render::ToneMapping;
use crate::shading_map::linearize::{MAX_SLICES, MIN_SLICES};
use crate::{LightSelection, SectorFit};

pub fn settings(app: &mut EditorApp, ui: &mut egui::Ui) {
    let mut automatic = app.project.build.max_slice_error.is_some();
    if ui
        .checkbox(&mut automatic, "Fewest slices that look the same")
        .on_hover_text(
            "the fewest slices whose map, read at each photograph's average radiance, gives \
             that photograph back within the RMS below",
        )
        .changed()
    {
        app.project.build.max_slice_error = automatic.then_some(super::DEFAULT_BUDGET);
    }
    if let Some(budget) = &mut app.project.build.max_slice_error {
        ui.add(
            egui::DragValue::new(budget)
                .range(0.001..=0.5)
                .speed(0.0005)
                .max_decimals(4)
                .prefix("RMS at most "),
        );
    }
    ui.add_enabled_ui(!automatic, |ui| {
        let mut slices = app.project.build.slices as u32;
        if super::integer_slider(ui, "Slices N", &mut slices, MIN_SLICES as u32..=64).changed() {
            app.project.build.slices = (slices as usize).clamp(MIN_SLICES, MAX_SLICES);
        }
    });
    if let Some(choice) = app
        .results
        .run
        .report
        .as_ref()
        .and_then(|r| r.slice_choice.as_ref())
    {
        ui.label(format!(
            "{} slices give the photographs back within RMS {:.4}",
            choice.slices, choice.rms
        ));
    }
    let top = app
        .results
        .run
        .report
        .as_ref()
        .map(|r| r.slices)
        .unwrap_or(app.project.build.slices)
        .saturating_sub(1);
    app.views.slice = app.views.slice.min(top);
    ui.add(egui::Slider::new(&mut app.views.slice, 0..=top).text("slice shown"));
    ui.separator();
    let build = &mut app.project.build;
    let mut sectors = build.azimuth_sectors as u32;
    ui.add_enabled_ui(!build.azimuth_sectors_auto, |ui| {
        let response = super::integer_slider(ui, "Azimuth sectors", &mut sectors, 1..=16)
            .on_hover_text(
                "maps per sector of light azimuth, from a dome (beyond the paper): each made \
                 from the lights around its azimuth, so shadows turn with the light in the \
                 preview; more than 1 uses every light above the horizon",
            );
        if response.changed() {
            build.azimuth_sectors = sectors as usize;
            if sectors > 1 {
                build.capture.selection = LightSelection::All;
            }
        }
    });
    let mut auto = build.azimuth_sectors_auto;
    let picked = ui.checkbox(&mut auto, "pick the count").on_hover_text(
        "the count of 2, 4, 8, 16 or 24 whose least-squares sectors predict each photograph \
         best from the others (leave one out)",
    );
    if picked.changed() {
        build.azimuth_sectors_auto = auto;
        if auto {
            build.capture.selection = LightSelection::All;
            build.sector_fit = SectorFit::LeastSquares;
        }
    }
    if build.makes_sectors() {
        ui.add_enabled_ui(!build.azimuth_sectors_auto, |ui| {
            let fit = &mut build.sector_fit;
            egui::ComboBox::from_label("sector fit")
                .selected_text(sector_fit_label(*fit))
                .show_ui(ui, |ui| {
                    for choice in SectorFit::ALL {
                        ui.selectable_value(fit, choice, sector_fit_label(choice));
                    }
                })
                .response
                .on_hover_text(
                    "least squares: every slice of every sector fitted at once to every \
                     photograph, so sparsely lit azimuths borrow from their neighbours; Eq. 1 \
                     per sector: each sector interpolated from the lights in it, as the \
                     paper's one map",
                );
        });
        let report = app.results.run.report.as_ref();
        if let Some(choice) = report.and_then(|r| r.sector_count_choice.as_ref()) {
            ui.label(format!("picked {}", choice.describe()));
        }
        let records = report.map(|r| r.azimuth_sectors.as_slice()).unwrap_or(&[]);
        let last = match records.len() {
            0 => build.azimuth_sectors.max(1) - 1,
            made => made - 1,
        };
        app.views.sector = app.views.sector.min(last);
        ui.add(egui::Slider::new(&mut app.views.sector, 0..=last).text("sector shown"));
        if let Some(record) = records.get(app.views.sector) {
            ui.label(format!(
                "sector {}: lights around {:.0} deg, {} images",
                app.views.sector,
                record.centre_deg,
                record.images.len()
            ));
        }
    }
    let Some(report) = &app.results.run.report else {
        return;
    };
    ui.separator();
    ui.label(format!("a_max {:.5}, rho {:.4}", report.a_max, report.rho));
    egui::Grid::new("slice sources")
        .striped(true)
        .show(ui, |ui| {
            ui.strong("slice");
            ui.strong("target r_i");
            ui.end_row();
            for (index, target) in report.slice_radiances.iter().enumerate() {
                ui.label(index.to_string());
                ui.label(format!("{target:.5}"));
                ui.end_row();
            }
        });
}

pub fn view(app: &mut EditorApp, ui: &mut egui::Ui) {
    let Some(report) = app.results.run.report.clone() else {
        ui.label("No shading map yet.");
        return;
    };
    let height = ui.available_height() * 0.45;
    let captured: Vec<[f64; 2]> = report
        .source_images
        .iter()
        .map(|image| [image.elevation_deg as f64, image.average_radiance])
        .collect();
    Plot::new("radiance against elevation")
        .height(height)
        .legend(Legend::default())
        .x_axis_label("light elevation (deg)")
        .y_axis_label("average radiance")
        .show(ui, |plot| {
            plot.points(Points::new("captured images", captured).radius(4.0));
            for (index, target) in report.slice_radiances.iter().enumerate() {
                plot.hline(HLine::new(format!("r_{index}"), *target).width(0.5));
            }
        });
    let Some(map) = app.results.run.map.clone() else {
        return;
    };
    let Some(map) = super::shown_map(&map, app.views.sector) else {
        return;
    };
    let slice = app.views.slice.min(map.slice_count() - 1);
    ui.label(format!(
        "slice {slice}: target {:.5}, measured {:.5}",
        map.metadata.slice_radiances[slice],
        map.slices[slice].average_radiance()
    ));
    let key = (app.results.generation * 64 + app.views.sector as u64) * 1024 + slice as u64;
    let texture = app.textures.get(ui.ctx(), "slice", key, || {
        color_image(&map.slices[slice], &ToneMapping::default())
    });
    super::fitted_image(ui, &texture, egui::Sense::hover());
}

/// How the editor names a sector fit.
fn sector_fit_label(fit: SectorFit) -> &'static str {
    match fit {
        SectorFit::LeastSquares => "least squares",
        SectorFit::PerSector => "Eq. 1 per sector",
    }
}
