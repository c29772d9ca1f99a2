//! Finds the MuJoCo headers and library, picks the FFI bindings for their version and
//! compiles the small C shim that turns MuJoCo's fatal errors into return codes (and its
//! one C++ file, which stops the loader's exceptions).
//!
//! The engine is chosen at build time by where MuJoCo is: Debian's 2.2 under `/usr` by
//! default, or `MUJOCO_INCLUDE_DIR` (the folder that holds `mujoco/mujoco.h`) and
//! `MUJOCO_LIB_DIR` (the folder that holds `libmujoco.so` or, as in the PyPI wheel, only
//! `libmujoco.so.<version>`). The header's `mjVERSION_HEADER` is probed: a MuJoCo >= 3
//! sets the cfg `mujoco3`, which `src/engine.rs` and `src/shim.c` read; anything older
//! than 2.2 is refused. `scripts/mujoco3` sets the variables for the wheel that
//! `scripts/setup.sh --with mujoco3` installs.
//!
//! The bindings are checked in, one file per MuJoCo version (`bindings/mujoco-X.Y.Z.rs`),
//! so a build needs no libclang. With the feature `regenerate-bindings` they are made
//! afresh by bindgen instead, into OUT_DIR; `scripts/check-bindings` compares the two and
//! `scripts/regenerate-bindings` copies a fresh file over the checked-in one.
//!
//! A library outside the system's folders is found at run time through an rpath. Cargo
//! applies this script's link arguments to this crate's own tests only, so the binary's
//! package (gaitmap) adds the same rpath in its own `build.rs`, from this script's
//! metadata `lib_dir`.

use std::env;
use std::path::{Path, PathBuf};

const SETUP_HINT: &str = "run `bash scripts/setup.sh` (installs libmujoco-dev) \
     or set MUJOCO_INCLUDE_DIR / MUJOCO_LIB_DIR";

fn main() {
    println!("cargo:rerun-if-env-changed=MUJOCO_INCLUDE_DIR");
    println!("cargo:rerun-if-env-changed=MUJOCO_LIB_DIR");
    println!("cargo:rerun-if-changed=src/shim.c");
    println!("cargo:rerun-if-changed=src/shim.h");
    println!("cargo:rerun-if-changed=src/compat.h");
    println!("cargo:rerun-if-changed=src/compile.cc");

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
    let version = header_version(&header);
    println!(
        "cargo:rustc-env=GAITMAP_MUJOCO_VERSION={}.{}.{}",
        version.0, version.1, version.2
    );
    // For the build scripts of the crates that depend on this one (DEP_MUJOCO_VERSION,
    // DEP_MUJOCO_LIB_DIR): gaitmap's names the engine in `--version` and adds the rpath.
    println!(
        "cargo::metadata=version={}.{}.{}",
        version.0, version.1, version.2
    );
    println!("cargo::rustc-check-cfg=cfg(mujoco3)");
    if version.0 >= 3 {
        println!("cargo:rustc-cfg=mujoco3");
    }

    match env::var_os("MUJOCO_LIB_DIR") {
        Some(lib_dir) => {
            println!("cargo::metadata=lib_dir={}", Path::new(&lib_dir).display());
            link_from(Path::new(&lib_dir));
        }
        None => println!("cargo:rustc-link-lib=dylib=mujoco"),
    }

    cc::Build::new()
        .file("src/shim.c")
        .include(&include_dir)
        .warnings(true)
        .flag_if_supported("-std=c11")
        .compile("gaitmap_shim");
    // The loader's C++ frame (catches the exceptions mj_loadXML can throw); after the C
    // shim, whose gm_load_xml calls it.
    cc::Build::new()
        .cpp(true)
        .file("src/compile.cc")
        .include(&include_dir)
        .warnings(true)
        .compile("gaitmap_shim_cc");

    let name = format!("mujoco-{}.{}.{}.rs", version.0, version.1, version.2);
    let checked_in = PathBuf::from(env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"))
        .join("bindings")
        .join(&name);
    println!("cargo:rerun-if-changed={}", checked_in.display());
    println!(
        "cargo:rustc-env=GAITMAP_CHECKED_IN_BINDINGS={}",
        checked_in.display()
    );
    #[cfg(feature = "regenerate-bindings")]
    let bindings = generate_bindings(&include_dir);
    #[cfg(not(feature = "regenerate-bindings"))]
    let bindings = {
        if !checked_in.is_file() {
            println!(
                "cargo:warning=no checked-in bindings for MuJoCo {}.{}.{} ({}): build once with \
                 `--features gaitmap-mujoco/regenerate-bindings` (needs libclang-dev), then \
                 `scripts/regenerate-bindings` to check them in",
                version.0,
                version.1,
                version.2,
                checked_in.display()
            );
            std::process::exit(1);
        }
        checked_in
    };
    println!("cargo:rustc-env=GAITMAP_BINDINGS={}", bindings.display());
}

/// Runs bindgen on the shim's header (which includes MuJoCo's) and returns the file it
/// wrote in OUT_DIR.
#[cfg(feature = "regenerate-bindings")]
fn generate_bindings(include_dir: &Path) -> PathBuf {
    let out =
        PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("mujoco_bindings.rs");
    let bindings = bindgen::Builder::default()
        .header("src/shim.h")
        .clang_arg(format!("-I{}", include_dir.display()))
        .allowlist_function("mj_.*|mju_.*|mjv_.*|mjr_.*|gm_.*")
        .allowlist_type("mj.*")
        .allowlist_var("mj.*")
        // Enum constants by their C names (mjGEOM_SPHERE): 2.2 and >= 3 declare the enums
        // differently (`enum mjtGeom_` vs `mjtGeom`), so prefixed names would differ.
        .prepend_enum_name(false)
        .derive_default(false)
        .layout_tests(false)
        .generate();
    match bindings {
        Ok(b) => b
            .write_to_file(&out)
            .expect("writing bindings into OUT_DIR"),
        Err(e) => {
            println!("cargo:warning=bindgen failed on the MuJoCo headers ({e}): {SETUP_HINT}");
            std::process::exit(1);
        }
    }
    out
}

/// MuJoCo's version from `mjVERSION_HEADER` as (major, minor, patch): 2.x and 3.x spell
/// it `222` / `321`, 4.x `4002000`.
fn header_version(header: &Path) -> (u32, u32, u32) {
    let text = std::fs::read_to_string(header).unwrap_or_default();
    let number = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("#define mjVERSION_HEADER"))
        .and_then(|v| v.trim().parse::<u32>().ok());
    let version = match number {
        Some(n) if n >= 1_000_000 => (n / 1_000_000, n / 1000 % 1000, n % 1000),
        Some(n) => (n / 100, n / 10 % 10, n % 10),
        None => {
            println!(
                "cargo:warning=no mjVERSION_HEADER in {}: {SETUP_HINT}",
                header.display()
            );
            std::process::exit(1);
        }
    };
    if version < (2, 2, 0) {
        println!(
            "cargo:warning=MuJoCo {}.{}.{} at {} is older than 2.2, which gaitmap needs",
            version.0,
            version.1,
            version.2,
            header.display()
        );
        std::process::exit(1);
    }
    version
}

/// Links the MuJoCo of `lib_dir`: `libmujoco.so` by name, else the one versioned
/// `libmujoco.so.*` there (the PyPI wheel ships no unversioned link), with an rpath.
fn link_from(lib_dir: &Path) {
    println!("cargo:rustc-link-search=native={}", lib_dir.display());
    println!("cargo:rustc-link-arg=-Wl,-rpath,{}", lib_dir.display());
    if lib_dir.join("libmujoco.so").exists() {
        println!("cargo:rustc-link-lib=dylib=mujoco");
        return;
    }
    let versioned: Vec<String> = std::fs::read_dir(lib_dir)
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.starts_with("libmujoco.so."))
        .collect();
    match versioned.as_slice() {
        [one] => println!("cargo:rustc-link-lib=dylib:+verbatim={one}"),
        _ => {
            println!(
                "cargo:warning=MUJOCO_LIB_DIR {} holds no libmujoco.so and not exactly one libmujoco.so.* ({versioned:?})",
                lib_dir.display()
            );
            std::process::exit(1);
        }
    }
}
