//! Whole-program tests of `gaitmap sweep`: determinism across thread counts, crash safety
//! (SIGKILL then resume), resume skipping finished runs, and the dry run. Tiny budgets so
//! the suite stays fast.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

use gaitmap::config::Config;
use gaitmap::logs::{Completion, Done};
use gaitmap::sweep::{plan, run_dir};

const BIN: &str = env!("CARGO_BIN_EXE_gaitmap");

use crate::common;
use common::TINY;

fn write_config(dir: &Path, text: &str) -> PathBuf {
    let path = dir.join("tiny.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// A sweep whose report has no pictures or videos (those are checked in one test).
fn sweep(config: &Path, out: &Path, threads: usize) -> Output {
    sweep_with(config, out, threads, &["--no-media"])
}

fn sweep_with(config: &Path, out: &Path, threads: usize, extra: &[&str]) -> Output {
    let o = Command::new(BIN)
        .args(["sweep", "--quiet", "--config"])
        .arg(config)
        .arg("--out")
        .arg(out)
        .args(["--threads", &threads.to_string()])
        .args(extra)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "sweep failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// summary.csv without its wall_s column.
fn summary_without_wall(out: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header,
        [
            "robot",
            "resolution",
            "mutation",
            "sigma",
            "run",
            "seed",
            "evaluations",
            "stop_reason",
            "precision",
            "coverage",
            "reliability",
            "qd_score",
            "max_fitness",
            "unstable_evaluations",
            "wall_s"
        ]
    );
    lines
        .map(|l| {
            let (rest, _wall) = l.rsplit_once(',').unwrap();
            rest.to_string()
        })
        .collect()
}

/// Every run folder's deterministic files (progress.csv, archive.csv), by run name.
fn run_files(out: &Path) -> BTreeMap<String, (String, String)> {
    let mut files = BTreeMap::new();
    for entry in std::fs::read_dir(out.join("runs")).unwrap() {
        let dir = entry.unwrap().path();
        let name = dir.file_name().unwrap().to_string_lossy().into_owned();
        let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
        files.insert(name, (read("progress.csv"), read("archive.csv")));
    }
    files
}

fn tiny_config() -> Config {
    // As a sweep resolves it: the engine filled in from the build.
    let mut c = Config::from_toml(TINY, Path::new("tiny.toml")).unwrap();
    c.resolve_engine().unwrap();
    c
}

#[test]
fn thread_count_does_not_change_results() {
    let tmp = tempfile::tempdir().unwrap();
    let config = write_config(tmp.path(), TINY);
    let (one, two) = (tmp.path().join("one"), tmp.path().join("two"));
    let printed = sweep_with(&config, &one, 1, &[]);
    sweep(&config, &two, 2);
    let a = summary_without_wall(&one);
    assert_eq!(a.len(), 8);
    assert_eq!(a, summary_without_wall(&two));
    let files = run_files(&one);
    assert_eq!(files.len(), 8);
    assert_eq!(files, run_files(&two));
    for (progress, _) in files.values() {
        assert_eq!(
            progress.lines().count(),
            31,
            "header + one row per evaluation"
        );
    }
    // The sweep ends with the analysis and a printed summary.
    assert!(one.join("effects.md").is_file());
    // Its report shows the robot and plays the elites of its best map.
    let page = std::fs::read_to_string(one.join("report/index.html")).unwrap();
    assert!(
        page.contains("media/robot-robot2.png"),
        "a picture of the robot"
    );
    let videos: Vec<&str> = page
        .split("href=\"")
        .skip(1)
        .filter_map(|s| s.split('"').next())
        .filter(|h| h.ends_with(".webm"))
        .collect();
    assert!(!videos.is_empty(), "clickable cells with videos");
    for v in videos {
        assert!(
            one.join("report").join(v).metadata().unwrap().len() > 1000,
            "{v}"
        );
    }
    assert!(!two.join("report/media").exists(), "--no-media");
    let stdout = String::from_utf8_lossy(&printed.stdout);
    assert!(stdout.contains("8 runs finished"), "{stdout}");
    assert!(stdout.contains("precision"), "{stdout}");
    // Each run folder holds its metadata and marker.
    let settings = tiny_config().run_settings();
    for spec in plan(&tiny_config()) {
        let dir = run_dir(&one, &spec);
        assert!(matches!(
            Done::read_valid(&dir, &spec, &settings),
            Completion::Finished(_)
        ));
        let meta: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("meta.json")).unwrap()).unwrap();
        for key in [
            "settings",
            "git_commit",
            "mujoco_version",
            "host",
            "started",
            "ended",
        ] {
            assert!(meta.get(key).is_some(), "meta.json lacks {key}");
        }
        assert_eq!(meta["run"]["seed"].as_u64(), Some(spec.seed));
    }
}

#[test]
fn a_killed_sweep_resumes_to_the_same_results() {
    let tmp = tempfile::tempdir().unwrap();
    let config = write_config(tmp.path(), TINY);
    let reference = tmp.path().join("reference");
    sweep(&config, &reference, 2);
    let want_summary = summary_without_wall(&reference);
    let want_files = run_files(&reference);
    let settings = tiny_config().run_settings();
    let mut finished_at_kill = Vec::new();

    // Each kill waits for a state of the sweep, not for a time: right after the first
    // progress file appears (mid-run, nothing finished), and right after the 1st, 3rd
    // and 6th finished marker (the next runs are mid-way). Timed kills missed every run
    // on a slow machine.
    let plan_dirs: Vec<PathBuf> = plan(&tiny_config())
        .iter()
        .map(|spec| run_dir(Path::new(""), spec))
        .collect();
    for (i, markers) in [0usize, 1, 3, 6].into_iter().enumerate() {
        let out = tmp.path().join(format!("killed-{i}"));
        let mut child = Command::new(BIN)
            .args(["sweep", "--quiet", "--config"])
            .arg(&config)
            .arg("--out")
            .arg(&out)
            .args(["--threads", "2"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let reached = |out: &Path| {
            let count = |file: &str| {
                plan_dirs
                    .iter()
                    .filter(|d| out.join(d).join(file).exists())
                    .count()
            };
            if markers == 0 {
                count(".progress.csv.partial") + count("progress.csv") > 0
            } else {
                count("done.json") >= markers
            }
        };
        let deadline = std::time::Instant::now() + Duration::from_secs(300);
        while !reached(&out) && std::time::Instant::now() < deadline {
            if child.try_wait().unwrap().is_some() {
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        // Child::kill sends SIGKILL on Unix: no destructor, no flush, no cleanup.
        let _ = child.kill();
        child.wait().unwrap();

        // Whatever a run folder holds now, a marker is only taken as finished when the
        // files beside it are whole.
        let mut finished = 0;
        for spec in plan(&tiny_config()) {
            let dir = run_dir(&out, &spec);
            if let Completion::Finished(done) = Done::read_valid(&dir, &spec, &settings) {
                finished += 1;
                let progress = std::fs::read_to_string(dir.join("progress.csv")).unwrap();
                assert_eq!(progress.lines().count() as u64, done.evaluations + 1);
                assert_eq!(
                    (
                        progress.clone(),
                        std::fs::read_to_string(dir.join("archive.csv")).unwrap()
                    ),
                    want_files[&spec.name()]
                );
            }
        }

        finished_at_kill.push(finished);

        sweep(&config, &out, 2);
        assert_eq!(
            summary_without_wall(&out),
            want_summary,
            "after the kill at {markers} markers"
        );
        assert_eq!(
            run_files(&out),
            want_files,
            "after the kill at {markers} markers"
        );
        // No temporary files are left behind in finished folders.
        for spec in plan(&tiny_config()) {
            for entry in std::fs::read_dir(run_dir(&out, &spec)).unwrap() {
                let name = entry.unwrap().file_name().to_string_lossy().into_owned();
                assert!(!name.starts_with('.'), "leftover {name}");
            }
        }
    }
    // At least one kill landed mid-sweep (some runs finished, some not).
    assert!(
        finished_at_kill.iter().any(|&n| n > 0 && n < 8),
        "finished runs at the kills: {finished_at_kill:?}"
    );
}

#[test]
fn resume_skips_finished_runs_and_redoes_broken_ones() {
    let tmp = tempfile::tempdir().unwrap();
    let config = write_config(tmp.path(), TINY);
    let out = tmp.path().join("out");
    sweep(&config, &out, 2);
    let want = run_files(&out);
    let runs = plan(&tiny_config());

    // Truncate one run's progress.csv (its marker no longer agrees) and delete another's
    // marker; leave junk in a third folder's place.
    let truncated = run_dir(&out, &runs[1]);
    let p = truncated.join("progress.csv");
    let text = std::fs::read_to_string(&p).unwrap();
    std::fs::write(&p, &text[..text.len() / 2]).unwrap();
    std::fs::remove_file(run_dir(&out, &runs[4]).join("done.json")).unwrap();
    let untouched = run_dir(&out, &runs[0]).join("done.json");
    let before = std::fs::metadata(&untouched).unwrap().modified().unwrap();

    let o = sweep(&config, &out, 2);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("2 made now, 6 already done"), "{stdout}");
    assert_eq!(run_files(&out), want);
    let after = std::fs::metadata(&untouched).unwrap().modified().unwrap();
    assert_eq!(before, after, "a finished run was redone");
    assert_eq!(summary_without_wall(&out).len(), 8);
}

#[test]
fn resuming_with_other_settings_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let small = TINY
        .replace("runs = 2", "runs = 1")
        .replace("evaluations = 30", "evaluations = 12");
    let config = write_config(tmp.path(), &small);
    let out = tmp.path().join("out");
    sweep(&config, &out, 2);
    let other = tmp.path().join("other.toml");
    std::fs::write(
        &other,
        small.replace("evaluations = 12", "evaluations = 13"),
    )
    .unwrap();
    let o = Command::new(BIN)
        .args(["sweep", "--quiet", "--config"])
        .arg(&other)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("another configuration's sweep"), "{err}");
    assert!(err.contains("`evaluations = 12` there"), "{err}");
    // Another master seed gives the same run names other seeds: refused too.
    std::fs::write(&other, format!("{small}master_seed = 7\n")).unwrap();
    let o = Command::new(BIN)
        .args(["sweep", "--quiet", "--config"])
        .arg(&other)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("seed"));
}

#[test]
fn dry_run_lists_runs_with_seeds_and_projection() {
    let o = Command::new(BIN)
        .args(["sweep", "--preset", "paper", "--dry-run", "--out"])
        .arg(tempfile::tempdir().unwrap().path().join("never"))
        .output()
        .unwrap();
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    let runs = plan(&gaitmap::sweep::Preset::Paper.config());
    assert_eq!(runs.len(), 2880);
    assert!(text.contains(&format!("{:>20}", runs[0].seed)));
    assert!(text.contains(&runs[2879].name()));
    assert!(text.contains("2880 runs"), "{text}");
    assert!(text.contains("36864000000 physics steps"), "{text}");
    assert!(text.contains("core-hours"), "{text}");
}
