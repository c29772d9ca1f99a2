//! The binary's half of finding MuJoCo: `crates/gaitmap-mujoco/build.rs` finds the headers
//! and links the library, and passes on what it found as metadata (`DEP_MUJOCO_*`). Cargo
//! applies a dependency's link arguments to that crate's own targets only, so a MuJoCo
//! outside the system's folders (`MUJOCO_LIB_DIR`, as `scripts/mujoco3` sets for the
//! second engine) gets its rpath here, for gaitmap's binary and tests, which then need no
//! LD_LIBRARY_PATH. The engine's version goes into `gaitmap --version`.

fn main() {
    // Without a rerun-if line Cargo runs this script again, and so compiles the whole
    // library again, after a change of any file of the package (a test, a page of docs/).
    // What it reads comes from gaitmap-mujoco's build script, which Cargo reruns it after.
    println!("cargo:rerun-if-changed=build.rs");
    let version =
        std::env::var("DEP_MUJOCO_VERSION").expect("gaitmap-mujoco's build script sets it");
    println!("cargo:rustc-env=GAITMAP_MUJOCO_VERSION={version}");
    if let Ok(lib_dir) = std::env::var("DEP_MUJOCO_LIB_DIR") {
        println!("cargo:rustc-link-arg=-Wl,-rpath,{lib_dir}");
    }
}
