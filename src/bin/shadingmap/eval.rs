//! `shadingmap eval`: the accuracy reports, printed as Markdown tables, written as JSON and a
//! contact sheet.

use anyhow::{bail, Context, Result};
use shadingmap::evaluation::sector_truth::sector_truth_table;
use shadingmap::evaluation::tables::{
    holdout_sector_table, holdout_storage_table, holdout_table, material_table, storage_table,
    technique_table,
};
use shadingmap::evaluation::{
    evaluate_ground_truth, evaluate_holdout, evaluate_sector_truth, GroundTruthOptions,
    HoldoutOptions, SectorTruthOptions,
};

use crate::args::EvalArgs;
use crate::output::say;
use crate::output::write_json;
use crate::outputs::Outputs;
use crate::spinner;

/// The sizes an evaluation takes: enough texels for the materials' features, few enough to
/// finish in minutes.
const SIZES: std::ops::RangeInclusive<u32> = 16..=1024;

pub fn eval(args: EvalArgs) -> Result<()> {
    if let Some(size) = args.size.filter(|size| !SIZES.contains(size)) {
        bail!(
            "--size {size}: expected {} to {} texels",
            SIZES.start(),
            SIZES.end()
        );
    }
    Outputs::default()
        .file("--json", &args.json, &["json"])
        .write(|| match &args.holdout {
            Some(capture) => holdout(&args, capture.clone()),
            None if args.sectors => sector_truth(&args),
            None => ground_truth(&args),
        })
}

fn sector_truth(args: &EvalArgs) -> Result<()> {
    if args.out.is_some() {
        bail!("--out writes the four lookups' contact sheet; --sectors writes tables and JSON");
    }
    let mut options = SectorTruthOptions {
        size: args.size.unwrap_or(SectorTruthOptions::default().size),
        slices: args.slices,
        sector_counts: args.azimuth_sectors.clone(),
        sector_fits: args.sector_fit.clone(),
        ..SectorTruthOptions::default()
    };
    if let Some(materials) = &args.materials {
        options.materials = materials.clone();
    }
    let bar = spinner("sectors against ground truth");
    let report = evaluate_sector_truth(&options, &|line| bar.set_message(line.to_string()))?;
    bar.finish_and_clear();
    say!("{}", sector_truth_table(&report));
    say!("in {:.1} s", report.seconds);
    if let Some(path) = &args.json {
        write_json(path, &report)?;
    }
    Ok(())
}

fn ground_truth(args: &EvalArgs) -> Result<()> {
    let mut options = GroundTruthOptions {
        size: args.size.unwrap_or(GroundTruthOptions::default().size),
        slices: args.slices,
        ..GroundTruthOptions::default()
    };
    if let Some(materials) = &args.materials {
        options.materials = materials.clone();
    }
    if args.out.is_none() {
        options.sheet_tile = 0;
    }
    let bar = spinner("ground truth");
    let report = evaluate_ground_truth(&options, &|line| bar.set_message(line.to_string()))?;
    bar.finish_and_clear();
    say!(
        "{} materials at {}x{} texels, {} slices, lights {:?} deg, views {:?} deg from the \
         normal, in {:.1} s",
        options.materials.len(),
        report.size,
        report.size,
        report.slices,
        report.light_elevations_deg,
        report.view_angles_deg,
        report.seconds
    );
    say!("{}", technique_table(&report));
    say!("{}", material_table(&report));
    say!("{}", storage_table(&report));
    if let Some(path) = &args.json {
        write_json(path, &report)?;
    }
    if let (Some(folder), Some(sheet)) = (&args.out, &report.contact_sheet) {
        std::fs::create_dir_all(folder)
            .with_context(|| format!("cannot create the folder {}", folder.display()))?;
        let path = folder.join("contact-sheet.png");
        sheet.write(&path)?;
        say!(
            "wrote {} (rows: each material with Phong 5, then with Phong 60; columns: truth, \
             lit, li, angular, r, then the four techniques' errors)",
            path.display()
        );
    }
    Ok(())
}

fn holdout(args: &EvalArgs, capture: std::path::PathBuf) -> Result<()> {
    if args.out.is_some() || args.materials.is_some() {
        bail!("--out and --materials belong to the ground truth; --holdout takes a capture only");
    }
    let options = HoldoutOptions {
        size: args.size,
        slices: args.slices,
        arc_azimuth_deg: args.arc_azimuth,
        arc_tolerance_deg: args.arc_tolerance,
        sector_counts: args.azimuth_sectors.clone(),
        sector_fits: args.sector_fit.clone(),
        ..HoldoutOptions::for_capture(capture)
    };
    let bar = spinner("held out");
    let report = evaluate_holdout(&options, &|line| bar.set_message(line.to_string()))?;
    bar.finish_and_clear();
    say!("{}", holdout_table(&report));
    say!("{}", holdout_storage_table(&report));
    say!("{}", holdout_sector_table(&report));
    say!("in {:.1} s", report.seconds);
    if let Some(path) = &args.json {
        write_json(path, &report)?;
    }
    Ok(())
}
