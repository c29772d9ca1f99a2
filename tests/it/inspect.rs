//! `gaitmap inspect DIR [--json]`: every run of a sweep folder's plan with its identity and
//! state, so that nobody reads a run's identity off its folder's name. Tiny sweeps in
//! temporary folders; the states are made by hand (a damaged file, a removed folder, a
//! claim of another host) or by a sweep that is running or was killed.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use gaitmap::config::Config;
use gaitmap::identity::RunSpec;
use gaitmap::sweep::plan;
use serde_json::Value;

use crate::common;
use common::{fails_with_one_line, gaitmap, inspect_json, quiet_sweep, quiet_sweep_command};

/// 2 operators × 3 values of a setting factor × 1 run = 6 runs of 20 evaluations.
const SIX_RUNS: &str = r#"
[map_elites]
evaluations = 20
initial_population = 6

[sweep]
robots = ["robot2"]
sigmas = [0.2]
resolutions = [5]
mutations = ["all-hard", "some-soft"]
runs = 1
resamples = 99

[sweep.factors]
"map_elites.initial_population" = [4, 6, 8]
"#;

fn swept(tmp: &Path, text: &str) -> (PathBuf, PathBuf) {
    let config = tmp.join("c.toml");
    std::fs::write(&config, text).unwrap();
    let out = tmp.join("out");
    let o = quiet_sweep(&config, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (config, out)
}

fn inspect_text(out: &Path) -> String {
    let o = gaitmap(&["inspect", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

/// The plan of the folder's own sweep.toml, as the library makes it.
fn planned(out: &Path) -> Vec<RunSpec> {
    plan(&Config::from_file(&out.join("sweep.toml")).unwrap())
}

/// Every run's identity in the JSON is the plan's, in plan order.
fn identities_are_the_plans(json: &Value, out: &Path) {
    let runs = json["runs"].as_array().unwrap();
    let plan = planned(out);
    assert_eq!(runs.len(), plan.len());
    for (r, spec) in runs.iter().zip(&plan) {
        assert_eq!(r["name"], spec.name());
        assert_eq!(r["folder"], format!("runs/{}", spec.name()));
        assert_eq!(r["robot"], spec.robot.as_str());
        assert_eq!(r["robot_hash"], spec.robot_hash.as_str());
        assert_eq!(r["sigma"].as_f64(), Some(spec.sigma));
        assert_eq!(r["resolution"], spec.resolution);
        assert_eq!(r["mutation"], spec.mutation.to_string());
        assert_eq!(r["run"], spec.run);
        assert_eq!(r["seed"], spec.seed);
        let factors: std::collections::BTreeMap<String, String> =
            serde_json::from_value(r["factors"].clone()).unwrap();
        assert_eq!(factors, spec.factors);
    }
}

#[test]
fn every_run_of_the_plan_is_listed_with_its_identity_and_state() {
    let tmp = tempfile::tempdir().unwrap();
    let (_, out) = swept(tmp.path(), SIX_RUNS);
    let json = inspect_json(&out);
    assert_eq!(json["schema_version"], 1);
    assert_eq!(json["counts"]["finished"], 6);
    identities_are_the_plans(&json, &out);

    // One run of each state the folder can hold.
    let names: Vec<String> = planned(&out).iter().map(RunSpec::name).collect();
    let dir = |i: usize| out.join("runs").join(&names[i]);
    let mut archive = std::fs::read(dir(1).join("archive.csv")).unwrap();
    archive.push(b'\n');
    std::fs::write(dir(1).join("archive.csv"), archive).unwrap();
    std::fs::remove_file(dir(2).join("done.json")).unwrap();
    let claim = format!(
        "{{\"host\": \"node7\", \"pid\": 4242, \"started\": \"2026-01-01T00:00:00Z\", \
         \"heartbeat_unix_s\": {}, \"token\": \"t\"}}\n",
        gaitmap::provenance::unix_time_s()
    );
    std::fs::write(dir(2).join("claim.json"), claim).unwrap();
    std::fs::remove_file(dir(3).join("done.json")).unwrap();
    std::fs::remove_dir_all(dir(4)).unwrap();
    std::fs::create_dir_all(out.join("runs/not-a-run")).unwrap();

    let json = inspect_json(&out);
    identities_are_the_plans(&json, &out);
    let states: Vec<&str> = json["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["state"].as_str().unwrap())
        .collect();
    assert_eq!(
        states,
        [
            "finished",
            "damaged",
            "claimed",
            "unfinished",
            "missing",
            "finished"
        ]
    );
    let counts = &json["counts"];
    let count = |s: &str| counts[s].as_u64().unwrap();
    assert_eq!(
        [
            "finished",
            "claimed",
            "damaged",
            "other_settings",
            "unfinished",
            "missing"
        ]
        .map(count),
        [2, 1, 1, 0, 1, 1]
    );
    let runs = &json["runs"];
    assert_eq!(runs[0]["evaluations"], 20);
    assert_eq!(runs[0]["stop_reason"], "budget");
    assert!(
        runs[1]["why"].as_str().unwrap().contains("archive.csv"),
        "{}",
        runs[1]
    );
    let holder = &runs[2]["claim"];
    assert_eq!(holder["host"], "node7");
    assert_eq!(holder["pid"], 4242);
    assert_eq!(holder["stale"], false, "another host's fresh heartbeat");
    assert!(runs[4]["claim"].is_null() && runs[4]["evaluations"].is_null());
    assert_eq!(json["unplanned"], serde_json::json!(["not-a-run"]));

    // The table: a header, a row per run, aligned, the setting factor as a column.
    let text = inspect_text(&out);
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("robot "), "{text}");
    assert!(lines[0].contains("map_elites.initial_population"), "{text}");
    let state_at = lines[0].find("state").unwrap();
    for (line, state) in lines[1..=6].iter().zip(&states) {
        assert_eq!(&line[state_at..state_at + state.len()], *state, "{text}");
    }
    assert!(lines[2].contains("archive.csv"), "{text}");
    assert!(
        lines[3].contains("by node7 pid 4242 since 2026-01-01T00:00:00Z"),
        "{text}"
    );
    assert!(text.contains("1 folders under runs/ are no run of this sweep's plan: not-a-run"));
    let last = lines.last().unwrap();
    assert!(
        last.ends_with(
            ": 2 finished, 1 claimed, 1 damaged, 0 other_settings, 1 unfinished, 1 missing"
        ),
        "{text}"
    );
    assert!(last.starts_with("6 runs in "), "{text}");
}

/// 1 run long enough to be caught while it runs (a debug build makes about 100
/// evaluations a second here).
const ONE_LONG_RUN: &str = r#"
[map_elites]
evaluations = 100000
initial_population = 6

[sweep]
robots = ["robot2"]
sigmas = [0.2]
resolutions = [5]
mutations = ["all-hard"]
runs = 1
"#;

#[test]
fn a_running_sweeps_claim_names_its_host_and_pid_and_is_stale_once_it_is_killed() {
    let tmp = tempfile::tempdir().unwrap();
    let config = tmp.path().join("c.toml");
    std::fs::write(&config, ONE_LONG_RUN).unwrap();
    let out = tmp.path().join("out");
    let mut sweep = quiet_sweep_command(&config, &out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let clock = Instant::now();
    let claimed = loop {
        if out.join("sweep.toml").is_file() {
            let json = inspect_json(&out);
            if json["counts"]["claimed"] == 1 {
                break json;
            }
        }
        assert!(
            clock.elapsed() < Duration::from_secs(60),
            "no claim within 60 s"
        );
        std::thread::sleep(Duration::from_millis(100));
    };
    let claim = &claimed["runs"][0]["claim"];
    assert_eq!(claim["host"], gaitmap::provenance::host_name().as_str());
    assert_eq!(claim["pid"], sweep.id());
    assert_eq!(claim["stale"], false);
    sweep.kill().unwrap();
    sweep.wait().unwrap();
    let json = inspect_json(&out);
    let run = &json["runs"][0];
    assert_eq!(run["state"], "claimed");
    assert_eq!(run["claim"]["stale"], true, "its process is gone");
    assert!(inspect_text(&out).contains("(stale: a sweep would take it over)"));
}

#[test]
fn folders_that_cannot_be_inspected_are_refused_on_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let missing = tmp.path().join("nowhere");
    let o = gaitmap(&["inspect", missing.to_str().unwrap()]);
    fails_with_one_line(&o, &["nowhere", "no such folder"], "no folder");
    let o = gaitmap(&["inspect", tmp.path().to_str().unwrap(), "--json"]);
    fails_with_one_line(
        &o,
        &["is not a sweep folder", "sweep.toml"],
        "no sweep.toml",
    );
    assert!(o.stdout.is_empty());
    let sweep_toml = tmp.path().join("sweep.toml");
    std::fs::write(&sweep_toml, "[sweep\n").unwrap();
    let o = gaitmap(&["inspect", tmp.path().to_str().unwrap()]);
    fails_with_one_line(&o, &["sweep.toml"], "sweep.toml that does not parse");
    std::fs::write(&sweep_toml, "[sweep]\nrobots = [\"robot9\"]\n").unwrap();
    let o = gaitmap(&["inspect", tmp.path().to_str().unwrap()]);
    fails_with_one_line(&o, &["robot9"], "an unknown robot");
    std::fs::write(
        &sweep_toml,
        "schema_version = 2\n[sweep]\nrobots = [\"robot2\"]\n",
    )
    .unwrap();
    let o = gaitmap(&["inspect", tmp.path().to_str().unwrap()]);
    fails_with_one_line(
        &o,
        &["sweep.toml has schema_version 2, newer than the 1"],
        "a newer sweep.toml",
    );
}

#[test]
fn a_run_of_a_newer_format_is_refused_on_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let text = SIX_RUNS.replace("[4, 6, 8]", "[6]");
    let (_, out) = swept(tmp.path(), &text);
    let run = &planned(&out)[0];
    let done = out.join("runs").join(run.name()).join("done.json");
    let newer = std::fs::read_to_string(&done).unwrap().replacen(
        "\"schema_version\": 1",
        "\"schema_version\": 3",
        1,
    );
    std::fs::write(&done, newer).unwrap();
    let o = gaitmap(&["inspect", out.to_str().unwrap(), "--json"]);
    fails_with_one_line(
        &o,
        &[done.to_str().unwrap(), "schema_version 3, newer than the 1"],
        "a newer done.json",
    );
}

/// A robot whose name reads like the start of a run folder's name: splitting the folder
/// name at `-` (as the scripts did) takes it for robot `crab` at resolution 9.
const DASHED: &str = "crab-r9-some-soft";

#[test]
fn a_robot_whose_name_has_dashes_is_given_back_whole() {
    let tmp = tempfile::tempdir().unwrap();
    let robot = tmp.path().join("dashed.toml");
    let crab = include_str!("../../robots/examples/crab.toml");
    let description = crab.replacen("name = \"crab\"", &format!("name = \"{DASHED}\""), 1);
    assert_ne!(description, crab);
    std::fs::write(&robot, description).unwrap();
    let config = format!(
        "[map_elites]\nevaluations = 40\ninitial_population = 6\n\
         turn_rate_extent = [-1.0, 1.0]\nforward_speed_extent = [-0.4, 0.4]\n\
         [sweep]\nrobots = [{:?}]\nsigmas = [0.2]\nresolutions = [5]\n\
         mutations = [\"all-hard\", \"some-hard\"]\nruns = 1\nresamples = 99\n",
        robot.to_str().unwrap()
    );
    let (_, out) = swept(tmp.path(), &config);
    let json = inspect_json(&out);
    identities_are_the_plans(&json, &out);
    let runs = json["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    for (run, mutation) in runs.iter().zip(["all-hard", "some-hard"]) {
        assert_eq!(run["robot"], DASHED);
        assert_eq!(run["resolution"], 5);
        assert_eq!(run["mutation"], mutation);
        assert_eq!(run["sigma"], 0.2);
        assert_eq!(run["state"], "finished");
        assert_eq!(run["name"], format!("{DASHED}-r5-{mutation}-s0.2-00"));
    }
    scripts_read_the_robot_whole(&out);
}

/// scripts/robot_reach.py and scripts/precision_parts.py on the folder, through this
/// build's `inspect` (when python3 is there).
fn scripts_read_the_robot_whole(out: &Path) {
    let python = |args: &[&str]| {
        std::process::Command::new("python3")
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("GAITMAP", env!("CARGO_BIN_EXE_gaitmap"))
            // No scripts/__pycache__ left in the checkout.
            .env("PYTHONDONTWRITEBYTECODE", "1")
            .output()
    };
    let Ok(version) = python(&["--version"]) else {
        eprintln!("no python3: the scripts are not checked");
        return;
    };
    assert!(version.status.success());
    let dir = out.to_str().unwrap();
    // Exit 2: the calibration's robots have no runs here, so their targets are unchecked.
    let reach = python(&["scripts/robot_reach.py", dir, "--at", "20"]).unwrap();
    let text = String::from_utf8_lossy(&reach.stdout);
    assert_eq!(
        reach.status.code(),
        Some(2),
        "{text}{}",
        String::from_utf8_lossy(&reach.stderr)
    );
    let row: Vec<&str> = text
        .lines()
        .find(|l| l.starts_with(DASHED))
        .unwrap_or_else(|| panic!("no row of {DASHED}: {text}"))
        .split_whitespace()
        .collect();
    assert_eq!(row[..3], [DASHED, "0.2", "2"], "robot, σ, runs: {text}");
    // Both operators' runs at σ 0.2 found, so the shared cells are counted.
    let parts = python(&["scripts/precision_parts.py", dir, "--robot", DASHED]).unwrap();
    let text = String::from_utf8_lossy(&parts.stdout);
    assert!(
        parts.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&parts.stderr)
    );
    let row = text.lines().nth(2).unwrap_or_default();
    assert!(row.split_whitespace().take(2).eq(["5", "hard"]), "{text}");
}
