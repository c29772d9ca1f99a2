//! The binary's half of finding MuJoCo: `crates/gaitmap-mujoco/build.rs` finds the headers
//! and links the library, and passes on what it found as metadata (`DEP_MUJOCO_*`). Cargo
//! applies a dependency's link arguments to that crate's own targets only, so a MuJoCo
//! outside the system's folders (`MUJOCO_LIB_DIR`, as `scripts/mujoco3` sets for the
//! second engine) gets its rpath here, for gaitmap's binary and tests, which then need no
//! LD_LIBRARY_PATH. The engine's version goes into `gaitmap --version`.
//!
//! It also records the git commit the binary is built from (`GAITMAP_GIT_COMMIT`, which
//! every run's `meta.json` names), with `-dirty` when the files the binary is made of
//! differ from that commit, and "unknown" outside a git work tree. A commit given in the
//! environment (`GAITMAP_GIT_COMMIT=…`, for a build from a source archive) is kept.

use std::path::Path;
use std::process::Command;

/// What the binary is made of: a change here can change what it does.
const SOURCES: [&str; 10] = [
    "src",
    "crates",
    "assets",
    "models",
    "robots",
    "configs/example.toml",
    "reference/paper.toml",
    "Cargo.toml",
    "Cargo.lock",
    "build.rs",
];

/// `git ARGS` in the package's folder, its output trimmed, if git ran and succeeded.
fn git(root: &Path, args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .arg("-C")
        .arg(root)
        .args(args)
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// The commit, with `-dirty` when a tracked file of [`SOURCES`] differs from it.
fn commit(root: &Path) -> String {
    let Some(head) = git(root, &["rev-parse", "HEAD"]).filter(|h| !h.is_empty()) else {
        return "unknown".into();
    };
    // --no-optional-locks: a status must not rewrite the index (and start this again).
    let mut status = vec![
        "--no-optional-locks",
        "status",
        "--porcelain",
        "--untracked-files=no",
        "--",
    ];
    status.extend(SOURCES);
    match git(root, &status) {
        Some(changes) if changes.is_empty() => head,
        _ => format!("{head}-dirty"),
    }
}

/// The files of the git folder that tell which commit is checked out, those that exist
/// (a missing path would make Cargo run this script at every build).
fn head_files(root: &Path) -> Vec<std::path::PathBuf> {
    let mut names = vec!["HEAD".to_string(), "packed-refs".to_string()];
    names.extend(git(root, &["symbolic-ref", "-q", "HEAD"]));
    names
        .iter()
        .filter_map(|name| git(root, &["rev-parse", "--git-path", name]))
        .map(|path| root.join(path))
        .filter(|path| path.exists())
        .collect()
}

fn main() {
    // Cargo runs this script again, and so compiles the whole library again, only after a
    // change of what these lines name: not after a test's or a page of docs/. What it
    // reads from gaitmap-mujoco's build script comes with that script's reruns.
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=GAITMAP_GIT_COMMIT");
    let root =
        std::path::PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let commit = match std::env::var("GAITMAP_GIT_COMMIT") {
        Ok(given) if !given.is_empty() => given,
        _ => {
            // A new commit, a checkout or an edit of a source file gives another answer.
            for path in SOURCES {
                println!("cargo:rerun-if-changed={path}");
            }
            for path in head_files(&root) {
                println!("cargo:rerun-if-changed={}", path.display());
            }
            commit(&root)
        }
    };
    println!("cargo:rustc-env=GAITMAP_GIT_COMMIT={commit}");
    let version =
        std::env::var("DEP_MUJOCO_VERSION").expect("gaitmap-mujoco's build script sets it");
    println!("cargo:rustc-env=GAITMAP_MUJOCO_VERSION={version}");
    if let Ok(lib_dir) = std::env::var("DEP_MUJOCO_LIB_DIR") {
        println!("cargo:rustc-link-arg=-Wl,-rpath,{lib_dir}");
    }
}
