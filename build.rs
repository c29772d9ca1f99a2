//! Finds the MuJoCo 2.2 headers and library, generates the FFI bindings with bindgen and
//! compiles the small C shim that turns MuJoCo's fatal errors into return codes (and its
//! one C++ file, which stops the loader's exceptions).
//!
//! `MUJOCO_INCLUDE_DIR` (the folder that holds `mujoco/mujoco.h`) and `MUJOCO_LIB_DIR`
//! override the Debian locations.

use std::env;
use std::path::{Path, PathBuf};

const SETUP_HINT: &str = "run `bash scripts/setup.sh` (installs libmujoco-dev and libclang-dev) \
     or set MUJOCO_INCLUDE_DIR / MUJOCO_LIB_DIR";

fn main() {
    println!("cargo:rerun-if-env-changed=MUJOCO_INCLUDE_DIR");
    println!("cargo:rerun-if-env-changed=MUJOCO_LIB_DIR");
    println!("cargo:rerun-if-changed=src/sim/shim.c");
    println!("cargo:rerun-if-changed=src/sim/shim.h");
    println!("cargo:rerun-if-changed=src/sim/compile.cc");

    let include_dir = env::var_os("MUJOCO_INCLUDE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/include"));
    let header = include_dir.join("mujoco").join("mujoco.h");
    if !header.is_file() {
        eprintln!(
            "error: MuJoCo headers not found at {}: {SETUP_HINT}",
            header.display()
        );
        println!(
            "cargo:warning=MuJoCo headers not found at {}: {SETUP_HINT}",
            header.display()
        );
        std::process::exit(1);
    }
    println!("cargo:rerun-if-changed={}", header.display());

    if let Some(lib_dir) = env::var_os("MUJOCO_LIB_DIR") {
        println!(
            "cargo:rustc-link-search=native={}",
            Path::new(&lib_dir).display()
        );
    }
    println!("cargo:rustc-link-lib=dylib=mujoco");

    cc::Build::new()
        .file("src/sim/shim.c")
        .include(&include_dir)
        .warnings(true)
        .flag_if_supported("-std=c11")
        .compile("gaitmap_shim");
    // The loader's C++ frame (catches the exceptions mj_loadXML can throw); after the C
    // shim, whose gm_load_xml calls it.
    cc::Build::new()
        .cpp(true)
        .file("src/sim/compile.cc")
        .include(&include_dir)
        .warnings(true)
        .compile("gaitmap_shim_cc");

    let out = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    let bindings = bindgen::Builder::default()
        .header("src/sim/shim.h")
        .clang_arg(format!("-I{}", include_dir.display()))
        .allowlist_function("mj_.*|mju_.*|mjv_.*|mjr_.*|gm_.*")
        .allowlist_type("mj.*")
        .allowlist_var("mj.*")
        .derive_default(false)
        .layout_tests(false)
        .generate();
    match bindings {
        Ok(b) => b
            .write_to_file(out.join("mujoco_bindings.rs"))
            .expect("writing bindings into OUT_DIR"),
        Err(e) => {
            println!("cargo:warning=bindgen failed on the MuJoCo headers ({e}): {SETUP_HINT}");
            std::process::exit(1);
        }
    }
}
