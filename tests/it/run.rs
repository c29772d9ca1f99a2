//! Whole-program tests of `gaitmap run` and of bad input to `run` and `sweep`: a one-line
//! error and a non-zero exit before any work starts.

use std::path::Path;
use std::process::Output;

use crate::common;
use common::gaitmap;

/// Fails with exactly one line on stderr, `gaitmap: error: …`, containing `needle`.
fn assert_one_line_error(o: &Output, needle: &str) {
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(lines[0].starts_with("gaitmap: error: "), "{err}");
    assert!(err.contains(needle), "wanted {needle:?} in {err}");
}

#[test]
fn one_run_writes_its_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let o = gaitmap(&[
        "run",
        "--robot",
        "robot2",
        "--resolution",
        "7",
        "--sigma",
        "0.3",
        "--mutation",
        "some-hard",
        "--evaluations",
        "25",
        "--allow-short-budget",
        "--seed",
        "5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["progress.csv", "archive.csv", "meta.json", "done.json"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let progress = std::fs::read_to_string(out.join("progress.csv")).unwrap();
    assert!(progress.starts_with(
        "evaluation,coverage,precision,reliability,qd_score,fitness,turn_rate,forward_speed,cell,inserted,tilted,unstable\n"
    ));
    assert_eq!(progress.lines().count(), 26);
    let done: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("done.json")).unwrap()).unwrap();
    assert_eq!(done["run"]["seed"], 5);
    assert_eq!(done["run"]["resolution"], 7);
    assert_eq!(done["evaluations"], 25);
    // A finished run is never overwritten.
    let again = gaitmap(&[
        "run",
        "--evaluations",
        "25",
        "--allow-short-budget",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_one_line_error(&again, "already holds");
}

#[test]
fn bad_input_fails_on_one_line_before_any_work() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("never");
    let o = out.to_str().unwrap();
    let cases: [(&[&str], &str); 8] = [
        (&["run", "--robot", "robot9", "--out", o], "robot9"),
        (&["run", "--sigma", "0", "--out", o], "sigma"),
        (&["run", "--sigma", "-0.5", "--out", o], "sigma"),
        (&["run", "--resolution", "0", "--out", o], "resolution"),
        (&["run", "--mutation", "all-hrad", "--out", o], "all-hrad"),
        (&["run", "--evaluations", "0", "--out", o], "budget"),
        (&["sweep", "--runs", "0", "--out", o], "runs"),
        (&["sweep", "--threads", "0", "--out", o], "threads"),
    ];
    for (args, needle) in cases {
        assert_one_line_error(&gaitmap(args), needle);
        assert!(!out.exists(), "{args:?} created the output folder");
    }
}

/// `--mutation` and `--shard` are parsed by clap: its message lists the operators, and
/// every parse error is one line with clap's usage status 2.
#[test]
fn typed_flags_are_refused_by_the_parser_on_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("never");
    let o = out.to_str().unwrap();
    let mutation = gaitmap(&["run", "--mutation", "all-hrad", "--out", o]);
    assert_one_line_error(
        &mutation,
        "[possible values: all-hard, all-soft, some-hard, some-soft]",
    );
    assert_eq!(mutation.status.code(), Some(2));
    let shard = gaitmap(&["sweep", "--shard", "2/2", "--out", o]);
    assert_one_line_error(
        &shard,
        "invalid value '2/2' for '--shard <i/n>': not i/n with 0 <= i < n",
    );
    assert_eq!(shard.status.code(), Some(2));
    let unknown = gaitmap(&["sweep", "--shards", "0/2", "--out", o]);
    assert_one_line_error(&unknown, "--shards");
    assert!(!out.exists());
    // Help is still clap's, on stdout.
    let help = gaitmap(&["run", "--help"]);
    assert!(help.status.success());
    assert!(String::from_utf8_lossy(&help.stdout).contains("possible values: all-hard"));
}

#[test]
fn bad_config_files_fail_on_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("never");
    let cases = [
        ("typo.toml", "[sweep]\nrobts = [\"robot2\"]\n", "robts"),
        ("malformed.toml", "[sweep\nruns = 2\n", "malformed"),
        ("robot.toml", "[sweep]\nrobots = [\"robot7\"]\n", "robot7"),
        ("sigma.toml", "[sweep]\nsigmas = [0.1, -1.0]\n", "sigma"),
        (
            "resolution.toml",
            "[sweep]\nresolutions = [0]\n",
            "resolution",
        ),
        (
            "mutation.toml",
            "[sweep]\nmutations = [\"most-soft\"]\n",
            "most-soft",
        ),
    ];
    for (name, text, needle) in cases {
        let path = tmp.path().join(name);
        std::fs::write(&path, text).unwrap();
        let o = gaitmap(&[
            "sweep",
            "--config",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_one_line_error(&o, needle);
        assert!(!out.exists());
    }
    let missing = gaitmap(&["sweep", "--config", "/nonexistent/x.toml"]);
    assert_one_line_error(&missing, "x.toml");
}

#[test]
fn an_unwritable_out_fails_before_any_work() {
    let tmp = tempfile::tempdir().unwrap();
    // A folder below a regular file can never be created (root included).
    let file = tmp.path().join("file");
    std::fs::write(&file, "").unwrap();
    let out = Path::new(&file).join("sub");
    let o = out.to_str().unwrap();
    let started = std::time::Instant::now();
    assert_one_line_error(&gaitmap(&["sweep", "--out", o]), "not writable");
    assert_one_line_error(&gaitmap(&["run", "--out", o]), "sub");
    assert!(
        started.elapsed().as_secs() < 5,
        "work started before the check"
    );
}

fn peak_rss_after(evaluations: u32, dir: &Path) -> u64 {
    let out = dir.join(format!("mem-{evaluations}"));
    let o = gaitmap(&[
        "run",
        "--sigma",
        "0.4",
        "--mutation",
        "all-soft",
        "--evaluations",
        &evaluations.to_string(),
        "--allow-short-budget",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("meta.json")).unwrap()).unwrap();
    meta["process_peak_rss_kib"]
        .as_u64()
        .expect("Linux reports VmHWM")
}

/// Memory is flat over a run: the archive has a fixed size and progress rows are streamed
/// to disk, so ten times the evaluations cost no more memory. (A 5000-evaluation release
/// run measured flat at VmRSS 12.2 MiB from evaluation 300 on.)
#[test]
fn memory_does_not_grow_with_evaluations() {
    let tmp = tempfile::tempdir().unwrap();
    let short = peak_rss_after(20, tmp.path());
    let long = peak_rss_after(200, tmp.path());
    assert!(
        long <= short + 512,
        "peak RSS grew from {short} KiB (20 evaluations) to {long} KiB (200)"
    );
}

/// `git ARGS` in `dir`, its output trimmed, if git is there and succeeds.
fn git(dir: &Path, args: &[&str]) -> Option<String> {
    let o = std::process::Command::new("git")
        .arg("-C")
        .arg(dir)
        .args(args)
        .output()
        .ok()?;
    o.status
        .success()
        .then(|| String::from_utf8_lossy(&o.stdout).trim().to_string())
}

/// A run's meta.json names the commit gaitmap was built from, wherever it is started: not
/// the commit of another repository it runs in, and "unknown" only for a build outside git.
#[test]
fn meta_names_the_commit_gaitmap_was_built_from_not_the_folders() {
    let tmp = tempfile::tempdir().unwrap();
    let elsewhere = tmp.path().join("another-repository");
    std::fs::create_dir(&elsewhere).unwrap();
    let other = git(&elsewhere, &["init", "-q"]).and_then(|_| {
        let id = ["-c", "user.name=t", "-c", "user.email=t@t"];
        let commit = [&id[..], &["commit", "-q", "--allow-empty", "-m", "x"]].concat();
        git(&elsewhere, &commit)?;
        git(&elsewhere, &["rev-parse", "HEAD"])
    });
    let out = tmp.path().join("run");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_gaitmap"))
        .current_dir(&elsewhere)
        .args([
            "run",
            "--robot",
            "robot2",
            "--evaluations",
            "5",
            "--allow-short-budget",
        ])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("meta.json")).unwrap()).unwrap();
    let recorded = meta["git_commit"].as_str().unwrap();
    let built = git(
        Path::new(env!("CARGO_MANIFEST_DIR")),
        &["rev-parse", "HEAD"],
    );
    match built {
        // -dirty when the sources were edited since the commit.
        Some(head) => assert!(
            recorded == head || recorded == format!("{head}-dirty"),
            "meta.json names {recorded}, gaitmap was built from {head}"
        ),
        None => assert_eq!(recorded, "unknown"),
    }
    if let Some(other) = other {
        assert!(!recorded.starts_with(&other), "the folder's commit {other}");
    }
}
