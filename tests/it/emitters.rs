//! Emitters end to end: a run killed mid-way resumes from its checkpoint to exactly the
//! uninterrupted run's files, for an emitter with state of its own (CMA-ME) and for the
//! paper's emitter with a selection that keeps scores (curiosity); the emitters as sweep
//! factors, with `emitters.json` beside their runs; their bad parameters refused on one
//! line.

use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::{Duration, Instant};

use crate::common::{fails_with_one_line, gaitmap, inspect_json, quiet_sweep, quiet_sweep_command};

/// One robot2 run of `evaluations` with the `[map_elites]` lines `extra`.
fn one_run(dir: &Path, evaluations: u64, extra: &str) -> PathBuf {
    let path = dir.join("one.toml");
    let text = format!(
        "[map_elites]\nevaluations = {evaluations}\n{extra}\n\n[sweep]\nrobots = [\"robot2\"]\n\
         sigmas = [0.2]\nresolutions = [5]\nmutations = [\"all-hard\"]\nruns = 1\nresamples = 99\n"
    );
    std::fs::write(&path, text).unwrap();
    path
}

/// The only run folder of the sweep in `out`.
fn run_folder(out: &Path) -> PathBuf {
    let mut runs: Vec<PathBuf> = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(runs.len(), 1, "{runs:?}");
    runs.pop().unwrap()
}

/// The evaluations of the checkpoint in `run`, if one is there to read.
fn checkpointed(run: &Path) -> Option<u64> {
    let text = std::fs::read_to_string(run.join("checkpoint.json")).ok()?;
    let c: serde_json::Value = serde_json::from_str(&text).ok()?;
    c["evaluations"].as_u64()
}

/// Adds `seconds` to the wall time recorded in `run`'s checkpoint (edited as text: the
/// checkpoint's other numbers, the 128-bit generator among them, stay as written).
/// Returns the time it recorded.
fn add_to_checkpoint_wall_time(run: &Path, seconds: f64) -> f64 {
    let path = run.join("checkpoint.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let key = "\"wall_s\":";
    let start = text
        .find(key)
        .expect("the checkpoint records its wall time")
        + key.len();
    let end = start + text[start..].find([',', '}', '\n']).unwrap();
    let recorded: f64 = text[start..end].trim().parse().unwrap();
    assert!(recorded > 0.0, "the checkpoint's wall time is {recorded}");
    let edited = format!("{}{}{}", &text[..start], recorded + seconds, &text[end..]);
    std::fs::write(&path, edited).unwrap();
    recorded
}

fn killed_and_resumed_equals_uninterrupted(extra: &str, files: &[&str]) {
    let tmp = tempfile::tempdir().unwrap();
    let config = one_run(tmp.path(), 1300, extra);
    let whole = tmp.path().join("whole");
    let out = quiet_sweep(&config, &whole);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    let cut = tmp.path().join("cut");
    let mut child = quiet_sweep_command(&config, &cut)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let run = loop {
        let run = std::fs::read_dir(cut.join("runs"))
            .ok()
            .and_then(|mut d| d.next())
            .map(|e| e.unwrap().path());
        if let Some(run) = run.filter(|r| checkpointed(r).is_some()) {
            break run;
        }
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "no checkpoint came"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before a checkpoint"
        );
        std::thread::sleep(Duration::from_millis(20));
    };
    child.kill().unwrap();
    child.wait().unwrap();
    let at = checkpointed(&run).unwrap();
    assert!(
        (500..1300).contains(&at),
        "checkpoint after {at} evaluations"
    );
    assert!(!run.join("done.json").exists());
    let kept = std::fs::metadata(run.join("checkpoint-progress.csv")).unwrap();
    // The time before the checkpoint counts in the run's wall time: make it 1000 s more.
    let before = add_to_checkpoint_wall_time(&run, 1000.0);

    let resumed = Instant::now();
    let out = quiet_sweep(&config, &cut);
    let resumed = resumed.elapsed().as_secs_f64();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(run_folder(&cut), run);
    let done: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("done.json")).unwrap()).unwrap();
    let wall = done["wall_s"].as_f64().unwrap();
    assert!(
        wall >= before + 1000.0 && wall <= before + 1000.0 + resumed,
        "wall_s {wall}: the checkpoint's {before} + 1000 s and at most the resume's {resumed} s"
    );
    // The log the checkpoint kept became progress.csv: the run went on from it.
    assert_eq!(
        std::fs::metadata(run.join("progress.csv")).unwrap().ino(),
        kept.ino()
    );
    for f in files {
        let (a, b) = (run_folder(&whole).join(f), run.join(f));
        assert!(
            std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap(),
            "{f} differs after a resume at {at}"
        );
    }
    for gone in ["checkpoint.json", "checkpoint-progress.csv"] {
        assert!(!run.join(gone).exists(), "{gone} left in a finished run");
    }
}

#[test]
fn a_cma_me_run_killed_mid_way_resumes_to_the_uninterrupted_runs_files() {
    killed_and_resumed_equals_uninterrupted(
        "emitter = \"cma-me\"",
        &["progress.csv", "archive.csv", "emitters.json"],
    );
}

#[test]
fn a_paper_run_with_curiosity_killed_mid_way_resumes_to_the_uninterrupted_runs_files() {
    killed_and_resumed_equals_uninterrupted(
        "selection = \"curiosity\"",
        &["progress.csv", "archive.csv"],
    );
}

/// A checkpoint of another run (here: another budget) is not taken up: the run starts
/// again and ends as if there had been none.
#[test]
fn a_checkpoint_of_other_settings_is_ignored() {
    let tmp = tempfile::tempdir().unwrap();
    let long = one_run(tmp.path(), 700, "");
    let out = quiet_sweep(&long, &tmp.path().join("long"));
    assert!(out.status.success());
    let cut = tmp.path().join("cut");
    let mut child = quiet_sweep_command(&long, &cut)
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while std::fs::read_dir(cut.join("runs"))
        .ok()
        .and_then(|mut d| d.next())
        .is_none_or(|e| checkpointed(&e.unwrap().path()).is_none())
    {
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "no checkpoint came"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    // The same run folder name under another budget: copy the checkpoint into its folder.
    let short = one_run(tmp.path(), 600, "");
    let fresh = tmp.path().join("fresh");
    assert!(quiet_sweep(&short, &fresh).status.success());
    let again = tmp.path().join("again");
    std::fs::create_dir_all(again.join("runs")).unwrap();
    let run = again
        .join("runs")
        .join(run_folder(&fresh).file_name().unwrap());
    std::fs::create_dir(&run).unwrap();
    let old = run_folder(&cut);
    for f in ["checkpoint.json", "checkpoint-progress.csv"] {
        std::fs::copy(old.join(f), run.join(f)).unwrap();
    }
    let out = quiet_sweep(&short, &again);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in ["progress.csv", "archive.csv"] {
        assert_eq!(
            std::fs::read(run_folder(&fresh).join(f)).unwrap(),
            std::fs::read(run.join(f)).unwrap(),
            "{f}"
        );
    }
}

/// The emitters as a sweep factor: one run each, `emitters.json` beside every run but the
/// paper's, the σ bandit's and the σ mixture's pulls one per candidate after the initial
/// population.
#[test]
fn emitters_are_a_sweep_factor_and_leave_their_state_beside_their_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("emitters.toml");
    std::fs::write(
        &path,
        "[map_elites]\nevaluations = 160\ninitial_population = 40\n\n[sweep]\n\
         robots = [\"robot2\"]\nsigmas = [0.2]\nresolutions = [5]\nmutations = [\"all-hard\"]\n\
         runs = 1\nresamples = 99\n\n[sweep.factors]\n\
         \"map_elites.emitter\" = [\"paper\", \"cma-me\", \"sigma-bandit\", \"self-adaptive\", \"sigma-mixture\"]\n",
    )
    .unwrap();
    let out_dir = tmp.path().join("out");
    let out = quiet_sweep(&path, &out_dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let runs = out_dir.join("runs");
    for emitter in [
        "paper",
        "cma-me",
        "sigma-bandit",
        "self-adaptive",
        "sigma-mixture",
    ] {
        let run = runs.join(format!(
            "robot2-r5-all-hard-s0.2-map_elites.emitter={emitter}-00"
        ));
        assert!(run.join("done.json").exists(), "{emitter}");
        let state = run.join("emitters.json");
        assert_eq!(state.exists(), emitter != "paper", "{emitter}");
        if emitter.starts_with("sigma-") {
            let s: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(state).unwrap()).unwrap();
            let pulls: u64 = s[0]["pulls"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| p.as_u64().unwrap())
                .sum();
            assert_eq!(pulls, 120, "{emitter}");
            assert_eq!(s[0]["emitter"], emitter);
        }
    }
    let summary = std::fs::read_to_string(out_dir.join("summary.csv")).unwrap();
    assert!(
        summary
            .lines()
            .next()
            .unwrap()
            .contains("map_elites.emitter")
    );

    // done.json seals emitters.json: one changed in a byte and one removed make their
    // runs damaged; the other two stay finished.
    let state = |e: &str| {
        runs.join(format!(
            "robot2-r5-all-hard-s0.2-map_elites.emitter={e}-00/emitters.json"
        ))
    };
    let mut bytes = std::fs::read(state("cma-me")).unwrap();
    let digit = bytes.iter().position(u8::is_ascii_digit).unwrap();
    bytes[digit] = if bytes[digit] == b'9' {
        b'8'
    } else {
        bytes[digit] + 1
    };
    std::fs::write(state("cma-me"), bytes).unwrap();
    std::fs::remove_file(state("sigma-bandit")).unwrap();
    let json = inspect_json(&out_dir);
    let states: std::collections::BTreeMap<String, String> = json["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["name"].as_str().unwrap().to_owned(),
                r["state"].as_str().unwrap().to_owned(),
            )
        })
        .collect();
    for (emitter, want) in [
        ("paper", "finished"),
        ("cma-me", "damaged"),
        ("sigma-bandit", "damaged"),
        ("self-adaptive", "finished"),
        ("sigma-mixture", "finished"),
    ] {
        let name = format!("robot2-r5-all-hard-s0.2-map_elites.emitter={emitter}-00");
        assert_eq!(states[&name], want, "{emitter}: {states:?}");
    }
}

#[test]
fn bad_emitter_parameters_in_a_sweep_are_refused_on_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    for (lines, want) in [
        (
            "cma_lambda = 1",
            "map_elites.cma_lambda must be between 2 and 10000",
        ),
        (
            "bandit_sigmas = []",
            "map_elites.bandit_sigmas must list 1 to 100 values",
        ),
        (
            "bandit_sigmas = [0.2, -1.0]",
            "every σ must be in [0.0001, 10], not -1",
        ),
        (
            "emitter = \"novelty\"",
            "map_elites.emitter \"novelty\" is unknown",
        ),
    ] {
        let config = one_run(tmp.path(), 100, lines);
        let out = gaitmap(&[
            "sweep",
            "--dry-run",
            "--config",
            config.to_str().unwrap(),
            "--out",
            tmp.path().join("x").to_str().unwrap(),
        ]);
        fails_with_one_line(&out, &[want], lines);
    }
}
