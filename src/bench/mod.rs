//! The speed-versus-error suites behind `shadingmap bench` (DESIGN section 5): every row names
//! what was measured, on which input and size, its median seconds over several runs, and its
//! error. Ratios are meaningful within one run; absolute times are figures for one machine.

pub mod build;
pub mod compress;
#[cfg(feature = "gui")]
pub mod editor;
pub mod memory;
pub mod plot;
pub mod render;
pub mod synth;
pub mod synth_search;
pub mod synth_sizes;

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::error::{Error, Result};
use crate::pipeline::BuildOptions;
use crate::project::make_material;
use crate::sample::SampleKind;
use crate::shading_map::{read_shading_map, ShadingMap};

/// The median wall time of `runs` calls (at least one), and the last result.
pub fn median_seconds<T>(runs: usize, mut work: impl FnMut() -> T) -> (f64, T) {
    let mut times = Vec::with_capacity(runs.max(1));
    let mut last = None;
    for _ in 0..runs.max(1) {
        // The previous run's result goes before the next run starts, so a suite's peak memory
        // counts one run's output, not two.
        drop(last.take());
        let started = Instant::now();
        let result = work();
        times.push(started.elapsed().as_secs_f64());
        last = Some(result);
    }
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], last.expect("at least one run"))
}

/// A named map to measure on.
pub struct BenchInput {
    pub name: String,
    pub map: ShadingMap,
}

/// The default inputs: the bundled `samples` and, where present, shared real captures, each
/// built at `size` x `size` with 8 slices; or the one map given.
pub fn default_inputs(
    repository: &Path,
    shared_data: &Path,
    map: Option<&Path>,
    size: u32,
    samples: &[SampleKind],
) -> Result<(Vec<BenchInput>, Vec<String>)> {
    let mut notes = Vec::new();
    if let Some(path) = map {
        let name = path.display().to_string();
        return Ok((
            vec![BenchInput {
                name,
                map: read_shading_map(path)?.into_one("the bench")?,
            }],
            notes,
        ));
    }
    let options = BuildOptions {
        size: Some(size),
        ..BuildOptions::default()
    };
    let mut captures: Vec<(String, PathBuf)> = samples
        .iter()
        .map(|kind| {
            (
                format!("sample-{}", kind.name()),
                repository.join("assets/captures").join(kind.name()),
            )
        })
        .collect();
    if let Some((_, missing)) = captures.iter().find(|(_, folder)| !folder.is_dir()) {
        return Err(Error::Capture {
            path: missing.clone(),
            message: "the bundled sample is not here: run the bench from the repository's root \
                      (where assets/ is), or measure one map with --map"
                .into(),
        });
    }
    if !shared_data.is_dir() {
        notes.push(format!(
            "the shared data folder {} does not exist: the real captures' rows are left out",
            shared_data.display()
        ));
    }
    for name in ["realrti-item1", "realrti-item4"] {
        let folder = shared_data.join(name);
        if folder.join("dirs.lp").is_file() {
            captures.push((name.into(), folder));
        } else if shared_data.is_dir() {
            notes.push(format!(
                "{} is absent: its rows are left out",
                folder.display()
            ));
        }
    }
    let inputs = captures
        .into_iter()
        .map(|(name, folder)| {
            let material = make_material(&folder, &options)?.material;
            let map = material.into_one("the bench")?;
            Ok(BenchInput { name, map })
        })
        .collect::<Result<_>>()?;
    Ok((inputs, notes))
}
