//! The reports as Markdown tables: what `shadingmap eval` prints and docs/accuracy.md shows.

use std::fmt::Write;

use super::holdout::{HoldoutReport, AUTO_SECTORS, METHODS};
use super::sweep::{Predictor, PHONG_EXPONENTS};
use super::synthetic::GroundTruthReport;

/// PSNR and RMS in one cell.
fn cell(psnr_db: f64, rms: f64) -> String {
    format!("{psnr_db:.1} dB / {rms:.4}")
}

/// Per BRDF: each technique's PSNR and RMS in each band of the sweep.
pub fn technique_table(report: &GroundTruthReport) -> String {
    let mut text = String::new();
    let bands: Vec<String> = {
        let mut seen = Vec::new();
        for row in &report.bands {
            if !seen.contains(&row.band) {
                seen.push(row.band.clone());
            }
        }
        seen
    };
    for exponent in PHONG_EXPONENTS {
        let _ = writeln!(
            text,
            "\nPhong exponent {exponent}: PSNR / RMS against the true BTF, all materials"
        );
        let _ = writeln!(text, "\n| technique | {} |", bands.join(" | "));
        let _ = writeln!(text, "| --- |{}", " --- |".repeat(bands.len()));
        for technique in Predictor::ALL {
            let cells: Vec<String> = bands
                .iter()
                .map(|band| {
                    report
                        .bands
                        .iter()
                        .find(|row| {
                            row.phong_exponent == exponent
                                && row.technique == technique.name()
                                && &row.band == band
                        })
                        .map(|row| cell(row.error.psnr_db, row.error.rms))
                        .unwrap_or_else(|| "-".into())
                })
                .collect();
            let _ = writeln!(text, "| {} | {} |", technique.name(), cells.join(" | "));
        }
    }
    text
}

/// Per material and BRDF: each technique's PSNR over the whole sweep (each at its own best
/// rho, which the JSON holds).
pub fn material_table(report: &GroundTruthReport) -> String {
    let mut text = String::from("\n| material | Phong exponent |");
    for technique in Predictor::ALL {
        let _ = write!(text, " {} |", technique.name());
    }
    let _ = writeln!(
        text,
        "\n| --- | --- |{}",
        " --- |".repeat(Predictor::ALL.len())
    );
    let mut keys: Vec<(String, f32)> = Vec::new();
    for row in &report.materials {
        if !keys.contains(&(row.material.clone(), row.phong_exponent)) {
            keys.push((row.material.clone(), row.phong_exponent));
        }
    }
    for (material, exponent) in keys {
        let rows: Vec<_> = report
            .materials
            .iter()
            .filter(|r| r.material == material && r.phong_exponent == exponent)
            .collect();
        let _ = write!(text, "| {material} | {exponent} |");
        for technique in Predictor::ALL {
            match rows.iter().find(|r| r.technique == technique.name()) {
                Some(row) => {
                    let _ = write!(text, " {:.1} dB |", row.error.psnr_db);
                }
                None => text.push_str(" - |"),
            }
        }
        text.push('\n');
    }
    text
}

/// Per BRDF: the lookup with r from each slice count and compressed model, with its storage.
pub fn storage_table(report: &GroundTruthReport) -> String {
    let mut text = String::from("\n| storage | bytes per texel |");
    for exponent in PHONG_EXPONENTS {
        let _ = write!(text, " Phong {exponent} |");
    }
    let _ = writeln!(
        text,
        "\n| --- | --- |{}",
        " --- |".repeat(PHONG_EXPONENTS.len())
    );
    let mut labels: Vec<(String, usize)> = Vec::new();
    for row in &report.storage {
        if !labels.iter().any(|(label, _)| label == &row.storage) {
            labels.push((row.storage.clone(), row.bytes_per_texel));
        }
    }
    for (label, bytes) in labels {
        let _ = write!(text, "| {label} | {bytes} |");
        for exponent in PHONG_EXPONENTS {
            match report
                .storage
                .iter()
                .find(|r| r.storage == label && r.phong_exponent == exponent)
            {
                Some(row) => {
                    let _ = write!(text, " {} |", cell(row.error.psnr_db, row.error.rms));
                }
                None => text.push_str(" - |"),
            }
        }
        text.push('\n');
    }
    text
}

/// Median PSNR and RMS of each method on the arc and off it.
pub fn holdout_table(report: &HoldoutReport) -> String {
    let mut text = format!(
        "\n{}: {}x{} texels, {} slices, arc at azimuth {:.1} deg ({} images), {} off the arc\n\n\
         | held out | images |",
        report.capture.display(),
        report.size[0],
        report.size[1],
        report.slices,
        report.arc_azimuth_deg,
        report.arc_images,
        report.dome_images
    );
    for method in METHODS {
        let _ = write!(text, " {method} |");
    }
    let _ = writeln!(text, "\n| --- | --- |{}", " --- |".repeat(METHODS.len()));
    for set in ["arc", "dome"] {
        let rows: Vec<_> = report.medians.iter().filter(|m| m.set == set).collect();
        let Some(first) = rows.first() else { continue };
        let _ = write!(text, "| {set} | {} |", first.images);
        for method in METHODS {
            match rows.iter().find(|m| m.method == method) {
                Some(row) => {
                    let _ = write!(text, " {} |", cell(row.median_psnr_db, row.median_rms));
                }
                None => text.push_str(" - |"),
            }
        }
        text.push('\n');
    }
    text
}

/// The arc's held-out images predicted from each slice count and compressed model.
pub fn holdout_storage_table(report: &HoldoutReport) -> String {
    let mut text = String::from(
        "\n| storage | bytes per texel | median PSNR / RMS (arc held out) |\n| --- | --- | --- |\n",
    );
    for row in &report.storage {
        let _ = writeln!(
            text,
            "| {} | {} | {} |",
            row.storage,
            row.bytes_per_texel,
            cell(row.median_psnr_db, row.median_rms)
        );
    }
    text
}

/// Every image left out of the whole dome: maps of K azimuth sectors against the nearest other
/// image scaled, on the arc and off it, with the off-arc RMS over the on-arc RMS.
pub fn holdout_sector_table(report: &HoldoutReport) -> String {
    let mut text = String::from(
        "\n| method (whole dome but the image) | arc held out | off the arc | off / arc RMS |\n\
         | --- | --- | --- | --- |\n",
    );
    let mut methods: Vec<&str> = Vec::new();
    for row in &report.sectors {
        if !methods.contains(&row.method.as_str()) {
            methods.push(&row.method);
        }
    }
    for method in methods {
        let find = |set: &str| {
            report
                .sectors
                .iter()
                .find(|row| row.method == method && row.set == set)
        };
        let show = |row: Option<&super::holdout::MedianRow>| {
            row.map_or("-".to_string(), |row| {
                cell(row.median_psnr_db, row.median_rms)
            })
        };
        let ratio = match (find("arc"), find("dome")) {
            (Some(arc), Some(dome)) if arc.median_rms > 0.0 => {
                format!("{:.2}", dome.median_rms / arc.median_rms)
            }
            _ => "-".into(),
        };
        let _ = writeln!(
            text,
            "| {method} | {} | {} | {ratio} |",
            show(find("arc")),
            show(find("dome"))
        );
    }
    for picks in &report.sector_picks {
        let set = if picks.set == "arc" {
            "on the arc"
        } else {
            "off the arc"
        };
        let _ = writeln!(text, "\n{AUTO_SECTORS} picked, {set}: {}", picks.describe());
    }
    text
}
