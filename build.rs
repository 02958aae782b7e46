//! Links libstdc++: the ISPC texture compressor's kernels (intel_tex_2, the export's BC6H and
//! BC7 encoder) use its exception-handling personality (`__gxx_personality_v0`).

fn main() {
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-link-lib=stdc++");
    }
    println!("cargo:rerun-if-changed=build.rs");
}
