//! The bench's picture: error against time, one point per (model, precision) and input.

use std::path::Path;

use plotters::prelude::*;

use super::compress::CompressRow;
use super::synth_sizes::SizeRow;
use crate::error::{Error, Result};
use crate::io::png_image::write_png_rgb8;

/// Where the plot's font is read from (Debian's fonts-dejavu-core).
pub const FONT_PATH: &str = crate::io::DEJAVU_SANS_PATH;

/// Registers the plot's font with plotters (it keeps registered fonts for the life of the
/// process); `path` names the plot in the error.
fn register_font(path: &Path) -> Result<()> {
    let font = std::fs::read(FONT_PATH).map_err(|e| Error::Write {
        path: path.to_path_buf(),
        message: format!("the plot needs the font {FONT_PATH} ({e}); install fonts-dejavu-core"),
    })?;
    let font: &'static [u8] = Box::leak(font.into_boxed_slice());
    plotters::style::register_font("sans-serif", FontStyle::Normal, font).map_err(|_| {
        Error::Write {
            path: path.to_path_buf(),
            message: format!("{FONT_PATH} is not a usable font"),
        }
    })
}

/// The plots' size in pixels.
const PLOT_SIZE: (u32, u32) = (900, 560);

/// Draws a plot into an RGB buffer and writes it as PNG, atomically. The buffer is encoded by
/// the `image` crate the maps use, not plotters' own encoder, which would pull in a second,
/// older `image` only for this.
fn draw_png(
    path: &Path,
    draw: impl FnOnce(
        &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    ) -> std::result::Result<(), String>,
) -> Result<()> {
    let (width, height) = PLOT_SIZE;
    let mut rgb = vec![0u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, PLOT_SIZE).into_drawing_area();
        draw(&root).map_err(|message| Error::Write {
            path: path.to_path_buf(),
            message,
        })?;
    }
    write_png_rgb8(path, width, height, &rgb)
}

/// Writes a PNG plot of RMS error against fit seconds (log scale), coloured by model.
pub fn plot_error_against_time(rows: &[CompressRow], path: &Path) -> Result<()> {
    register_font(path)?;
    let rows: Vec<&CompressRow> = rows.iter().filter(|r| r.precision == "f32").collect();
    if rows.is_empty() {
        return Err(Error::parameter(
            "bench rows",
            0,
            "at least one f32 row to plot",
        ));
    }
    let (min_t, max_t) = rows.iter().fold((f64::MAX, f64::MIN), |(lo, hi), r| {
        (lo.min(r.seconds), hi.max(r.seconds))
    });
    let (min_rms, max_rms) = rows.iter().fold((f64::MAX, f64::MIN), |(lo, hi), r| {
        (lo.min(r.rms), hi.max(r.rms))
    });
    let min_rms = min_rms.max(max_rms * 1e-6).max(f64::MIN_POSITIVE);
    let unique = |names: Vec<String>| {
        let mut seen: Vec<String> = Vec::new();
        for name in names {
            if !seen.contains(&name) {
                seen.push(name);
            }
        }
        seen
    };
    let models = unique(rows.iter().map(|r| r.model.clone()).collect());
    let inputs = unique(rows.iter().map(|r| r.input.clone()).collect());

    draw_png(path, |root| {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(root)
            .caption(
                "Compression: RMS error against fit time (f32 parameters)",
                ("sans-serif", 22),
            )
            .margin(16)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(
                (min_t * 0.5..max_t * 2.0).log_scale(),
                (min_rms * 0.7..max_rms * 1.4).log_scale(),
            )
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("seconds (median, log scale)")
            .y_desc("RMS error (map units, log scale)")
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| e.to_string())?;
        for (index, model) in models.iter().enumerate() {
            let colour = Palette99::pick(index).to_rgba();
            let points: Vec<(f64, f64, usize)> = rows
                .iter()
                .filter(|r| &r.model == model)
                .map(|r| {
                    (
                        r.seconds,
                        r.rms.max(min_rms),
                        inputs.iter().position(|i| *i == r.input).unwrap_or(0),
                    )
                })
                .collect();
            chart
                .draw_series(points.iter().map(|&(t, e, input)| {
                    let style = colour.filled();
                    match input % 3 {
                        0 => Circle::new((t, e), 6, style).into_dyn(),
                        1 => TriangleMarker::new((t, e), 7, style).into_dyn(),
                        _ => Cross::new((t, e), 6, colour.stroke_width(3)).into_dyn(),
                    }
                }))
                .map_err(|e| e.to_string())?
                .label(model.clone())
                .legend(move |(x, y)| Circle::new((x, y), 5, colour.filled()));
        }
        chart
            .configure_series_labels()
            // Between the fast models and the slow ones, where no point falls.
            .position(SeriesLabelPosition::UpperMiddle)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|e| e.to_string())?;
        let legend = format!(
            "markers: {}",
            inputs
                .iter()
                .enumerate()
                .map(|(i, name)| format!("{} {name}", ["circle", "triangle", "cross"][i % 3]))
                .collect::<Vec<_>>()
                .join(", ")
        );
        root.draw(&Text::new(legend, (80, 540), ("sans-serif", 13)))
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())
    })
}

/// Writes a log-log PNG plot of synthesis seconds against output texels from one input: a line
/// per search and thread count, and a dashed line of slope 1 (time growing like the output)
/// through the fast search's smallest point.
pub fn plot_seconds_against_texels(rows: &[SizeRow], path: &Path) -> Result<()> {
    register_font(path)?;
    let Some(input) = rows.last().map(|r| r.input.clone()) else {
        return Err(Error::parameter(
            "bench rows",
            0,
            "at least one row to plot",
        ));
    };
    let texels = |r: &SizeRow| r.out_width as f64 * r.out_height as f64;
    // The series: rows of the plotted input at square sizes, grouped by search and threads.
    // Where a size was measured twice (the quality comparison's row, one run per seed, and
    // the sweep's, the median of runs of one seed), the later row is plotted: taken first
    // here, it is the one the stable sort and the dedup keep.
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for row in rows
        .iter()
        .rev()
        .filter(|r| r.input == input && r.out_width == r.out_height && r.input_width == 256)
    {
        let name = format!(
            "{}, {} thread{}",
            row.search,
            row.threads,
            if row.threads == 1 { "" } else { "s" }
        );
        match series.iter_mut().find(|(n, _)| *n == name) {
            Some((_, points)) => points.push((texels(row), row.seconds)),
            None => series.push((name, vec![(texels(row), row.seconds)])),
        }
    }
    for (_, points) in &mut series {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        points.dedup_by(|a, b| a.0 == b.0);
    }
    let all: Vec<(f64, f64)> = series.iter().flat_map(|(_, p)| p.iter().copied()).collect();
    if all.is_empty() {
        return Err(Error::parameter(
            "bench rows",
            0,
            "square outputs from a 256x256 input",
        ));
    }
    let (min_x, max_x) = all.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
        (lo.min(p.0), hi.max(p.0))
    });
    let (min_y, max_y) = all.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
        (lo.min(p.1), hi.max(p.1))
    });
    let min_y = min_y.max(1e-4);
    draw_png(path, |root| {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(root)
            .caption(
                format!("Tileable synthesis from {input} (256x256): seconds against output texels"),
                ("sans-serif", 20),
            )
            .margin(16)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(
                (min_x * 0.7..max_x * 1.4).log_scale(),
                (min_y * 0.5..max_y * 2.0).log_scale(),
            )
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("output texels (log scale)")
            .y_desc("seconds, median (log scale)")
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| e.to_string())?;
        for (index, (name, points)) in series.iter().enumerate() {
            let colour = Palette99::pick(index).to_rgba();
            chart
                .draw_series(LineSeries::new(
                    points.iter().copied(),
                    colour.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?
                .label(name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
                });
            chart
                .draw_series(points.iter().map(|&p| Circle::new(p, 4, colour.filled())))
                .map_err(|e| e.to_string())?;
        }
        if let Some((_, points)) = series.iter().find(|(n, _)| n.starts_with("coarse")) {
            let (x0, y0) = points[0];
            let line: Vec<(f64, f64)> = [x0, max_x].iter().map(|&x| (x, y0 * x / x0)).collect();
            chart
                .draw_series(DashedLineSeries::new(line, 6, 4, BLACK.stroke_width(1)))
                .map_err(|e| e.to_string())?
                .label("slope 1: time proportional to texels")
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(1))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())
    })
}
