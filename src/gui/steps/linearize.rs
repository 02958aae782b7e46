//! Linearize (Eq. 1): the slice count; the captured images' average radiance against their
//! light's elevation beside the linear targets r_i = i a_max / (N - 1); the slices one by one.

use egui_plot::{HLine, Legend, Line, Plot, Points};

use crate::gui::app::EditorApp;
use crate::gui::pictures::color_image;
use crate::pipeline::{SectorCount, SliceCount, DEFAULT_SLICES};
use crate::render::ToneMapping;
use crate::shading_map::linearize::{MAX_SLICES, MIN_SLICES};
use crate::{LightSelection, SectorFit};

pub fn settings(app: &mut EditorApp, ui: &mut egui::Ui) {
    let made_slices = app.results.run.report.as_ref().map(|r| r.slices);
    let build = &mut app.project.build;
    let mut automatic = build.slices.budget().is_some();
    if ui
        .checkbox(&mut automatic, "Fewest slices that look the same")
        .on_hover_text(
            "the fewest slices whose map, read at each photograph's average radiance, gives \
             that photograph back within the RMS below",
        )
        .changed()
    {
        build.slices = if automatic {
            SliceCount::FewestWithin {
                fewest_within: super::DEFAULT_BUDGET,
            }
        } else {
            // Unticked, the count stays where the budget left it, now the artist's to move.
            SliceCount::Fixed(made_slices.unwrap_or(DEFAULT_SLICES))
        };
    }
    if let SliceCount::FewestWithin { fewest_within } = &mut build.slices {
        ui.add(
            egui::DragValue::new(fewest_within)
                .range(0.001..=0.5)
                .speed(0.0005)
                .max_decimals(4)
                .prefix("RMS at most "),
        );
    }
    ui.add_enabled_ui(!automatic, |ui| {
        let shown = build
            .slices
            .fixed()
            .or(made_slices)
            .unwrap_or(DEFAULT_SLICES);
        let mut slices = shown as u32;
        if super::integer_slider(ui, "Slices N", &mut slices, MIN_SLICES as u32..=64).changed() {
            build.slices = SliceCount::Fixed((slices as usize).clamp(MIN_SLICES, MAX_SLICES));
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
        .or(app.project.build.slices.fixed())
        .unwrap_or(DEFAULT_SLICES)
        .saturating_sub(1);
    app.views.slice = app.views.slice.min(top);
    ui.add(egui::Slider::new(&mut app.views.slice, 0..=top).text("slice shown"));
    ui.separator();
    let picked = app
        .results
        .run
        .report
        .as_ref()
        .and_then(|r| r.sector_count_choice.clone())
        .filter(|_| app.project.build.azimuth_sectors == SectorCount::Auto);
    let build = &mut app.project.build;
    let picking = build.azimuth_sectors == SectorCount::Auto;
    // While the count is picked, the slider shows the pick.
    let mut sectors = picked
        .as_ref()
        .map_or(build.azimuth_sectors.count().unwrap_or(1), |choice| {
            choice.count
        }) as u32;
    ui.add_enabled_ui(!picking, |ui| {
        let response = super::integer_slider(ui, "Azimuth sectors", &mut sectors, 1..=16)
            .on_hover_text(
                "maps per sector of light azimuth, from a dome (beyond the paper): each made \
                 from the lights around its azimuth, so shadows turn with the light in the \
                 preview; more than 1 uses every light above the horizon",
            );
        if response.changed() {
            build.azimuth_sectors = SectorCount::of(sectors as usize);
            if sectors > 1 {
                build.capture.selection = LightSelection::All;
            }
        }
    });
    let mut auto = picking;
    let picked_box = ui.checkbox(&mut auto, "pick the count").on_hover_text(
        "the count of 2, 4, 8, 16 or 24 whose least-squares sectors predict each photograph \
         best from the others (leave one out)",
    );
    if picked_box.changed() {
        if auto {
            build.azimuth_sectors = SectorCount::Auto;
            build.capture.selection = LightSelection::All;
            build.sector_fit = SectorFit::LeastSquares;
        } else {
            // Unticked, the count stays where the pick left it, now the artist's to move.
            build.azimuth_sectors = SectorCount::of(sectors as usize);
        }
    }
    if build.makes_sectors() {
        ui.add_enabled_ui(build.azimuth_sectors != SectorCount::Auto, |ui| {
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
        // Not once unticked this frame (`picked` was read before the box).
        if let Some(choice) = picked
            .as_ref()
            .filter(|_| build.azimuth_sectors == SectorCount::Auto)
        {
            ui.label(format!("picked {}", choice.describe()));
        }
        let records = report.map(|r| r.azimuth_sectors.as_slice()).unwrap_or(&[]);
        let last = match records.len() {
            0 => build.azimuth_sectors.count().unwrap_or(1).max(1) - 1,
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
    ui.strong("Each slice: its target r_i, and the photographs it blends");
    if !report.azimuth_sectors.is_empty() {
        // Least squares fits every slice of every sector to all the photographs at once; Eq.
        // 1 per sector blends a sector's own: the one map's blends describe neither.
        ui.weak(
            "    with azimuth sectors each slice is fitted from many photographs: the sector's \
             images are listed above",
        );
    }
    for (index, target) in report.slice_radiances.iter().enumerate() {
        let source = report.slice_sources.get(index);
        ui.label(format!("{index}: r = {target:.5}"));
        // Two lines a slice: the side panel is narrow.
        if let Some(source) = source {
            ui.weak(format!("    {}", slice_recipe(report, source)));
        }
    }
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
    // The capture's own BRDF over the points it was fitted to: rho f_r cos(theta_i) seen from
    // above, at the mean of its gains by azimuth (their mean is 1).
    let fitted: Option<(String, Vec<[f64; 2]>)> = report.capture_brdf.as_ref().map(|fit| {
        let curve = (1..=90)
            .map(|elevation| {
                let light = crate::capture::LightDirection {
                    elevation_deg: elevation as f32,
                    azimuth_deg: 0.0,
                }
                .to_vector();
                let r = fit.rho * fit.brdf.evaluate(glam::Vec3::Z, light) * light.z;
                [elevation as f64, r as f64]
            })
            .collect();
        let name = format!(
            "the capture's BRDF, {} (RMS {:.1}% of a_max)",
            fit.brdf.name(),
            fit.residual * 100.0
        );
        (name, curve)
    });
    Plot::new("radiance against elevation")
        .height(height)
        // The points rise to the right, so the legend's corner stays clear of them.
        .legend(Legend::default().position(egui_plot::Corner::RightBottom))
        .x_axis_label("light elevation (deg)")
        .y_axis_label("average radiance")
        .show(ui, |plot| {
            plot.points(Points::new("captured images", captured).radius(4.0));
            if let Some((name, curve)) = fitted {
                plot.line(
                    Line::new(name, curve)
                        .width(2.0)
                        .color(egui::Color32::from_rgb(240, 170, 60)),
                );
            }
            // One legend entry for every target: items of one name share it.
            // Dashed and coloured, so the targets do not read as grid lines.
            for target in &report.slice_radiances {
                plot.hline(
                    HLine::new("slice targets r_i", *target)
                        .width(1.0)
                        .style(egui_plot::LineStyle::dashed_loose())
                        .color(egui::Color32::from_rgb(90, 170, 240)),
                );
            }
        });
    // The slices as linearized from the crop, before any tiling.
    let run = &app.results.run;
    let Some(map) = run.untiled.clone().or_else(|| run.map.clone()) else {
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

/// Which photographs a slice of Eq. 1 blends, with their weights ("light_03 0.62 + light_04
/// 0.38"; one photograph times a factor beyond the photographs' radiances; black for slice 0).
fn slice_recipe(report: &crate::BuildReport, source: &crate::shading_map::SliceSource) -> String {
    let name = |index: usize| {
        report.source_images.get(index).map_or_else(
            || format!("image {index}"),
            |image| {
                image.file.file_stem().map_or_else(
                    || image.file.display().to_string(),
                    |stem| stem.to_string_lossy().into_owned(),
                )
            },
        )
    };
    let weight = source.weight as f64;
    match (source.lower, source.upper) {
        (_, None) => "black".into(),
        (None, Some(upper)) => format!("{} x {weight:.2}", name(upper)),
        (Some(lower), Some(upper)) => format!(
            "{} {:.2} + {} {weight:.2}",
            name(lower),
            1.0 - weight,
            name(upper)
        ),
    }
}

/// How the editor names a sector fit.
fn sector_fit_label(fit: SectorFit) -> &'static str {
    match fit {
        SectorFit::LeastSquares => "least squares",
        SectorFit::PerSector => "Eq. 1 per sector",
    }
}
