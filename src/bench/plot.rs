//! The bench's picture: error against time, one point per (model, precision) and input.

use std::path::Path;

use plotters::prelude::*;

use super::compress::CompressRow;
use crate::error::{Error, Result};
use crate::io::atomic::write_atomically;

/// Where the plot's font is read from (Debian's fonts-dejavu-core).
pub const FONT_PATH: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// Writes a PNG plot of RMS error against fit seconds (log scale), coloured by model.
pub fn plot_error_against_time(rows: &[CompressRow], path: &Path) -> Result<()> {
    let font = std::fs::read(FONT_PATH).map_err(|e| Error::Write {
        path: path.to_path_buf(),
        message: format!("the plot needs the font {FONT_PATH} ({e}); install fonts-dejavu-core"),
    })?;
    // plotters keeps registered fonts for the life of the process.
    let font: &'static [u8] = Box::leak(font.into_boxed_slice());
    plotters::style::register_font("sans-serif", FontStyle::Normal, font).map_err(|_| {
        Error::Write {
            path: path.to_path_buf(),
            message: format!("{FONT_PATH} is not a usable font"),
        }
    })?;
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

    write_atomically(path, |temporary| {
        let root = BitMapBackend::new(temporary, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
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
