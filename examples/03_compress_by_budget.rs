//! Compress a material (paper section 5, Eq. 4, and the better fits beside it), first with the
//! paper's power function, then with the smallest model and precision whose error stays within
//! a budget: `cargo run --release --example 03_compress_by_budget`.
//!
//! The same with the command line:
//!
//! ```sh
//! shadingmap build assets/captures/weave -o out/weave --size 256
//! shadingmap compress out/weave/shading_map.exr -o out/power.exr --model power --precision f16
//! shadingmap compress out/weave/shading_map.exr -o out/smallest.exr --model auto --max-error 0.03
//! ```

use std::path::Path;

use shadingmap::{
    compress, fit_errors, make_material, smallest_model, write_compressed_map, BuildOptions,
    CompressionModel, Precision,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let capture = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/captures/weave");
    let options = BuildOptions {
        size: Some(256),
        ..BuildOptions::default()
    };
    let material = make_material(&capture, &options)?.material;

    // k_s * r^K per texel and channel, as the paper stores it: two parameters in half floats.
    let power = compress(&material, CompressionModel::Power, Precision::F16)?;
    // Over every texel, slice and channel (`per_texel` holds each texel's, for a heat map).
    let error = fit_errors(&material, &power).total;
    println!(
        "power, f16: rms {:.4}, PSNR {:.1} dB",
        error.rms, error.psnr_db
    );

    // The fewest bytes per texel within an RMS of 0.03 (in the capture's 0..1 radiance).
    let smallest = smallest_model(&material, 0.03)?;
    let choice = &smallest.choice;
    println!(
        "smallest within {}: {} {}, {} bytes per texel, rms {:.4}",
        choice.max_rms, choice.model, choice.precision, choice.bytes_per_texel, choice.rms
    );

    let output = Path::new("out/examples");
    std::fs::create_dir_all(output)?;
    write_compressed_map(&output.join("power.exr"), &power)?;
    write_compressed_map(&output.join("smallest.exr"), &smallest.compressed)?;
    println!("wrote {}", output.join("smallest.exr").display());
    Ok(())
}
