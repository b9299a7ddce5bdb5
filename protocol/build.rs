//! Generates the Rust bindings of `mavlink/cybflight.xml` (which includes `common.xml`) with
//! rust-mavlink's `mavlink-bindgen`, into `OUT_DIR`.

use std::path::Path;

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("mavlink");
    let dialect = dir.join("cybflight.xml");
    for xml in ["cybflight.xml", "common.xml", "standard.xml", "minimal.xml"] {
        println!("cargo:rerun-if-changed={}", dir.join(xml).display());
    }
    let out_dir = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    match mavlink_bindgen::generate(mavlink_bindgen::XmlDefinitions::Files(vec![dialect]), &out_dir) {
        Ok(result) => {
            mavlink_bindgen::emit_cargo_build_messages(&result);
            // The generated `mod.rs` gates each dialect behind a `dialect-*` feature, as the
            // `mavlink` crate does; this crate has exactly one dialect, always on.
            let module = "#[allow(non_camel_case_types, non_snake_case, unexpected_cfgs, missing_docs)]\n\
                          #[allow(clippy::all, clippy::pedantic)]\n\
                          pub mod cybflight;\n";
            std::fs::write(Path::new(&out_dir).join("dialects.rs"), module).expect("write dialects.rs");
        }
        Err(e) => {
            eprintln!("mavlink-bindgen failed on mavlink/cybflight.xml: {e}");
            std::process::exit(1);
        }
    }
}
