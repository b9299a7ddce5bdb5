//! Links the PIL firmware with cortex-m-rt's `link.x` and this crate's `memory.x`, for ARM targets
//! only: host builds of the workspace get the stub `main` and no linker script.

use std::env;

fn main() {
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-changed=build.rs");
    if env::var("CARGO_CFG_TARGET_ARCH").as_deref() == Ok("arm") {
        // `link.x` includes `memory.x`, which the linker finds in this crate's directory.
        let dir = env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
        println!("cargo:rustc-link-search={dir}");
        println!("cargo:rustc-link-arg-bins=-Tlink.x");
    }
}
