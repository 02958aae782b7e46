//! `shadingmap eval`: the accuracy reports, printed as Markdown tables, written as JSON and a
//! contact sheet.

use anyhow::{bail, Result};
use shadingmap::evaluation::sector_truth::sector_truth_table;
use shadingmap::evaluation::tables::{
    holdout_sector_table, holdout_storage_table, holdout_table, material_table, storage_table,
    technique_table,
};
use shadingmap::evaluation::{
    evaluate_ground_truth, evaluate_holdout, evaluate_sector_truth, GroundTruthOptions,
    HoldoutOptions, SectorTruthOptions,
};
use shadingmap::io::atomic::{holds_only, replace_folder_atomically, Ownership};

use crate::args::{refuse_repeats, EvalArgs};
use crate::output::write_json;
use crate::output::{say, say_text};
use crate::outputs::Outputs;
use crate::spinner;

/// The one file of `--out`'s folder, which is replaced as a whole.
const CONTACT_SHEET: &str = "contact-sheet.png";

fn holds_only_a_contact_sheet(folder: &std::path::Path) -> std::result::Result<(), String> {
    holds_only(folder, |name| name == CONTACT_SHEET)
}

/// The sizes an evaluation takes: enough texels for the materials' features, few enough to
/// finish in minutes.
const SIZES: std::ops::RangeInclusive<u32> = 16..=1024;

pub fn eval(args: EvalArgs) -> Result<()> {
    if let Some(materials) = &args.materials {
        refuse_repeats("--materials", materials, |m| m.name().to_string())?;
    }
    refuse_repeats("--sector-fit", &args.sector_fit, |f| f.to_string())?;
    refuse_repeats("--azimuth-sectors", &args.azimuth_sectors, |n| {
        n.to_string()
    })?;
    if let Some(size) = args.size.filter(|size| !SIZES.contains(size)) {
        bail!(
            "--size {size}: expected {} to {} texels",
            SIZES.start(),
            SIZES.end()
        );
    }
    // The held-out arc's values are checked even where no capture is held out, so none is
    // taken quietly (`--arc-tolerance 0`).
    shadingmap::values::check_arc_tolerance(args.arc_tolerance)?;
    if let Some(azimuth) = args.arc_azimuth {
        shadingmap::values::check_azimuth("arc azimuth", azimuth)?;
    }
    Outputs::default()
        .file("--json", &args.report.json, &["json"])
        .folder_of(
            "--out",
            &args.out,
            holds_only_a_contact_sheet,
            "a contact sheet (contact-sheet.png)",
        )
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
    say_text!("{}", sector_truth_table(&report));
    say!("in {:.1} s", report.seconds);
    if let Some(path) = &args.report.json {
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
    say_text!("{}", technique_table(&report));
    say_text!("{}", material_table(&report));
    say_text!("{}", storage_table(&report));
    if let Some(path) = &args.report.json {
        write_json(path, &report)?;
    }
    if let (Some(folder), Some(sheet)) = (&args.out, &report.contact_sheet) {
        let ours: (&'static Ownership, &str) = (&holds_only_a_contact_sheet, "a contact sheet");
        replace_folder_atomically(folder, ours, |made| sheet.write(&made.join(CONTACT_SHEET)))?;
        let path = folder.join(CONTACT_SHEET);
        say!(
            "wrote {} (rows: each material with Phong 5, then with Phong 60; columns: truth, \
             lit, li, angular, r, then the four techniques' errors)",
            path.display()
        );
    }
    Ok(())
}

fn holdout(args: &EvalArgs, capture: std::path::PathBuf) -> Result<()> {
    let given: Vec<&str> = [
        ("--out", args.out.is_some()),
        ("--materials", args.materials.is_some()),
    ]
    .into_iter()
    .filter_map(|(name, given)| given.then_some(name))
    .collect();
    if !given.is_empty() {
        bail!(
            "{} {} to the ground truth (eval without --holdout); --holdout takes a capture only",
            given.join(" and "),
            if given.len() == 1 {
                "belongs"
            } else {
                "belong"
            }
        );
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
    say_text!("{}", holdout_table(&report));
    say_text!("{}", holdout_storage_table(&report));
    say_text!("{}", holdout_sector_table(&report));
    say!("in {:.1} s", report.seconds);
    if let Some(path) = &args.report.json {
        write_json(path, &report)?;
    }
    Ok(())
}
