//! Sharded sweeps: the union of `--shard i/n` runs, merged, equals the unsharded sweep byte
//! for byte except wall times; a killed shard, resubmitted, completes the same results;
//! the job-array environment picks the shard.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_gaitmap");

/// 1 robot × 3 σ × 1 resolution × 2 operators × 2 runs = 12 runs of 30 evaluations.
const CONFIG: &str = r#"
[map_elites]
evaluations = 30
initial_population = 10

[sweep]
robots = ["robot2"]
sigmas = [0.1, 0.2, 0.8]
resolutions = [5]
mutations = ["all-hard", "some-soft"]
runs = 2
resamples = 99
"#;

fn gaitmap(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(BIN);
    c.args(args);
    for name in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MIN",
        "JOB_COMPLETION_INDEX",
    ] {
        c.env_remove(name);
    }
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().unwrap()
}

fn ok(o: Output) -> Output {
    assert!(
        o.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn setup() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("shard.toml");
    std::fs::write(&config, CONFIG).unwrap();
    (dir, config)
}

fn sweep_args<'a>(config: &'a Path, out: &'a Path) -> Vec<&'a str> {
    vec![
        "sweep",
        "-q",
        "--threads",
        "1",
        "--config",
        config.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--no-media",
    ]
}

/// Every file of the sweep that must not depend on sharding, with wall-clock fields
/// blanked: summary.csv (wall_s) and each run's progress.csv and archive.csv.
fn results(out: &Path) -> Vec<(String, String)> {
    let mut files = Vec::new();
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let blanked: Vec<String> = summary
        .lines()
        .map(|l| {
            let mut f: Vec<&str> = l.split(',').collect();
            f.pop(); // wall_s is the last column
            f.join(",")
        })
        .collect();
    files.push(("summary.csv".into(), blanked.join("\n")));
    let mut runs: Vec<PathBuf> = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    runs.sort();
    for run in runs {
        for name in ["progress.csv", "archive.csv"] {
            let text = std::fs::read_to_string(run.join(name)).unwrap();
            files.push((
                format!("{}/{name}", run.file_name().unwrap().to_string_lossy()),
                text,
            ));
        }
    }
    files
}

fn assert_same(a: &[(String, String)], b: &[(String, String)]) {
    assert_eq!(a.len(), b.len(), "different file counts");
    for ((na, ta), (nb, tb)) in a.iter().zip(b) {
        assert_eq!(na, nb);
        assert!(ta == tb, "{na} differs");
    }
}

#[test]
fn the_union_of_three_shards_is_the_unsharded_sweep() {
    let (dir, config) = setup();
    let whole = dir.path().join("whole");
    ok(gaitmap(&sweep_args(&config, &whole), &[]));
    let sharded = dir.path().join("sharded");
    let mut counts = Vec::new();
    for i in 0..3 {
        let shard = format!("{i}/3");
        let mut args = sweep_args(&config, &sharded);
        args.extend(["--shard", &shard]);
        let o = ok(gaitmap(&args, &[]));
        let line = String::from_utf8(o.stdout).unwrap();
        assert!(
            line.starts_with(&format!("shard {shard}: 4 runs finished")),
            "{line}"
        );
        counts.push(std::fs::read_dir(sharded.join("runs")).unwrap().count());
        // A shard alone writes no whole-sweep outputs: other shards may still be running.
        assert!(!sharded.join("summary.csv").exists());
    }
    assert_eq!(counts, [4, 8, 12], "each shard adds its own 4 runs");
    let merge = ok(gaitmap(
        &["merge", sharded.to_str().unwrap(), "--no-media"],
        &[],
    ));
    assert!(String::from_utf8_lossy(&merge.stdout).contains("12 of 12 runs finished"));
    assert_same(&results(&whole), &results(&sharded));
    for name in ["effects.csv", "report/index.html"] {
        assert!(sharded.join(name).is_file(), "merge wrote no {name}");
    }
}

#[test]
fn a_killed_shard_resubmitted_completes_the_same_sweep() {
    let (dir, config) = setup();
    let whole = dir.path().join("whole");
    ok(gaitmap(&sweep_args(&config, &whole), &[]));
    let out = dir.path().join("sharded");
    for i in [0, 2] {
        let shard = format!("{i}/3");
        let mut args = sweep_args(&config, &out);
        args.extend(["--shard", &shard]);
        ok(gaitmap(&args, &[]));
    }
    // Shard 1 dies with SIGKILL part-way through its runs.
    let mut args = sweep_args(&config, &out);
    args.extend(["--shard", "1/3"]);
    let mut child = Command::new(BIN)
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(700));
    let _ = child.kill();
    let _ = child.wait();
    // Merging now names the missing runs and says how to finish them.
    let partial = gaitmap(&["merge", out.to_str().unwrap(), "--no-media"], &[]);
    if partial.status.code() == Some(3) {
        let text = String::from_utf8_lossy(&partial.stdout);
        assert!(
            text.contains("missing or unfinished") && text.contains("gaitmap sweep --config"),
            "{text}"
        );
    }
    // The array task is resubmitted (Slurm gives it the same index) and the merge completes.
    let mut args = sweep_args(&config, &out);
    args.retain(|a| *a != "--threads" && *a != "1");
    ok(gaitmap(
        &args,
        &[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ],
    ));
    ok(gaitmap(
        &["merge", out.to_str().unwrap(), "--no-media"],
        &[],
    ));
    assert_same(&results(&whole), &results(&out));
}

#[test]
fn bad_shards_are_one_line_errors() {
    let (dir, config) = setup();
    let out = dir.path().join("out");
    for (shard, env) in [
        (Some("3/3"), vec![]),
        (Some("1-3"), vec![]),
        (Some("0/0"), vec![]),
        (
            None,
            vec![
                ("SLURM_ARRAY_TASK_ID", "5"),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
            ],
        ),
        (None, vec![("JOB_COMPLETION_INDEX", "1")]),
    ] {
        let mut args = sweep_args(&config, &out);
        if let Some(s) = shard {
            args.extend(["--shard", s]);
        }
        let o = gaitmap(&args, &env);
        assert!(!o.status.success(), "{shard:?} {env:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(
            !out.join("runs").exists(),
            "work started for {shard:?} {env:?}"
        );
    }
    let merge = gaitmap(
        &["merge", dir.path().join("nothing").to_str().unwrap()],
        &[],
    );
    assert!(!merge.status.success());
    assert!(String::from_utf8_lossy(&merge.stderr).contains("sweep.toml"));
}
