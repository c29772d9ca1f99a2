//! What several modules of the integration tests share.

use std::process::{Command, Output};

/// Runs the `gaitmap` binary of this build with `args`.
pub fn gaitmap(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gaitmap"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// `gaitmap inspect OUT --json`, which must succeed, as JSON.
pub fn inspect_json(out: &std::path::Path) -> serde_json::Value {
    let o = gaitmap(&["inspect", out.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// `gaitmap sweep --quiet --no-media --threads 2 --config CONFIG --out OUT`: the small
/// sweeps of the tests, without pictures or videos.
pub fn quiet_sweep(config: &std::path::Path, out: &std::path::Path) -> Output {
    quiet_sweep_command(config, out)
        .output()
        .expect("the binary runs")
}

/// The command line of [`quiet_sweep`], for a test that starts the sweep and waits later.
pub fn quiet_sweep_command(config: &std::path::Path, out: &std::path::Path) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_gaitmap"));
    command
        .args([
            "sweep",
            "--quiet",
            "--no-media",
            "--threads",
            "2",
            "--config",
        ])
        .arg(config)
        .arg("--out")
        .arg(out);
    command
}

/// Asserts a failure (not an abort, exit 134) with one line on stderr that contains every
/// one of `want`.
pub fn fails_with_one_line(out: &Output, want: &[&str], what: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && out.status.code().is_some_and(|c| c != 134),
        "{what}: exit {:?}, stderr {err}",
        out.status.code()
    );
    assert_eq!(err.trim().lines().count(), 1, "{what}: {err}");
    for w in want {
        assert!(err.contains(w), "{what}: {err:?} lacks {w:?}");
    }
}

/// The tiny sweep of `tests/it/sweep.rs` and `tests/it/reliability.rs`: 1 robot × 2 σ × 1
/// resolution × 2 operators × 2 runs = 8 runs of 30 evaluations.
pub const TINY: &str = r#"
[map_elites]
evaluations = 30
initial_population = 10

[sweep]
robots = ["robot2"]
sigmas = [0.2, 0.8]
resolutions = [5]
mutations = ["all-hard", "some-soft"]
runs = 2
resamples = 99
"#;

/// An `ffmpeg` of `script` (a shell script's body after `#!/bin/sh`) in `dir/bin`, and the
/// PATH that finds it before any other: for tests of an encoder that misbehaves.
pub fn fake_ffmpeg(dir: &std::path::Path, script: &str) -> std::ffi::OsString {
    use std::os::unix::fs::PermissionsExt;
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let fake = bin.join("ffmpeg");
    std::fs::write(&fake, format!("#!/bin/sh\n{script}")).unwrap();
    std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
    std::env::join_paths(
        std::iter::once(bin).chain(std::env::split_paths(&std::env::var_os("PATH").unwrap())),
    )
    .unwrap()
}
