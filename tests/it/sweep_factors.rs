//! Whole-program tests of `[sweep.factors]`: a run setting swept like the paper's
//! factors (its column in `summary.csv`, its place in folder names, identities and seeds,
//! its own effect table) and the one-line errors for a key or value that cannot be one.

use std::collections::BTreeSet;
use std::path::Path;

use crate::common;
use common::{fails_with_one_line, quiet_sweep};

const KEY: &str = "map_elites.initial_population";

/// 1 robot × 1 σ × 1 resolution × 1 operator × 2 initial populations × 3 runs.
fn config(factors: &str) -> String {
    format!(
        r#"
[map_elites]
evaluations = 30
initial_population = 10

[sweep]
robots = ["robot2"]
sigmas = [0.2]
resolutions = [5]
mutations = ["all-hard"]
runs = 3
resamples = 99

[sweep.factors]
{factors}
"#
    )
}

fn sweep(dir: &Path, factors: &str) -> std::process::Output {
    let path = dir.join("f.toml");
    std::fs::write(&path, config(factors)).unwrap();
    quiet_sweep(&path, &dir.join("out"))
}

fn csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let split = |l: &str| l.split(',').map(str::to_string).collect::<Vec<_>>();
    let header = split(lines.next().unwrap());
    (header, lines.map(split).collect())
}

#[test]
fn a_setting_factor_is_swept_logged_and_analysed_like_the_papers() {
    let tmp = tempfile::tempdir().unwrap();
    let o = sweep(tmp.path(), &format!("\"{KEY}\" = [5, 20]"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = tmp.path().join("out");

    // summary.csv: the key as its column, right after sigma; 3 runs at each value.
    let (header, rows) = csv(&out.join("summary.csv"));
    let sigma = header.iter().position(|h| h == "sigma").unwrap();
    assert_eq!(header[sigma + 1], KEY, "{header:?}");
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let values: Vec<&str> = rows.iter().map(|r| r[sigma + 1].as_str()).collect();
    assert_eq!(
        values.iter().filter(|v| **v == "5").count(),
        3,
        "{values:?}"
    );
    assert_eq!(
        values.iter().filter(|v| **v == "20").count(),
        3,
        "{values:?}"
    );
    // The value is part of the seed: run k at 5 and run k at 20 are different runs.
    let seeds: BTreeSet<&str> = rows.iter().map(|r| r[column("seed")].as_str()).collect();
    assert_eq!(seeds.len(), 6, "{rows:?}");

    // Folders name the value; each run's settings hold it.
    for value in [5, 20] {
        for run in 0..3 {
            let name = format!("robot2-r5-all-hard-s0.2-{KEY}={value}-{run:02}");
            let meta = std::fs::read_to_string(out.join("runs").join(&name).join("meta.json"))
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let meta: serde_json::Value = serde_json::from_str(&meta).unwrap();
            assert_eq!(
                meta["settings"]["map_elites"]["initial_population"], value,
                "{name}"
            );
            // The other settings are the sweep's.
            assert_eq!(meta["settings"]["map_elites"]["evaluations"], 30, "{name}");
        }
    }

    // effects.csv compares the two values, inside groups of the paper's factors.
    let (header, rows) = csv(&out.join("effects.csv"));
    let parameter = header.iter().position(|h| h == "parameter").unwrap();
    let ours: Vec<&Vec<String>> = rows.iter().filter(|r| r[parameter] == KEY).collect();
    assert!(!ours.is_empty(), "no {KEY} rows in effects.csv");
    let line = ours[0].join(",");
    assert!(line.contains(",5,") || line.contains(",20,"), "{line}");
    let effects_md = std::fs::read_to_string(out.join("effects.md")).unwrap();
    assert!(
        effects_md.contains(&format!(
            "{KEY} — grouped by robot, sigma, resolution, mutation"
        )),
        "{effects_md}"
    );

    // A second sweep of the same configuration finds everything done.
    let again = sweep(tmp.path(), &format!("\"{KEY}\" = [5, 20]"));
    assert!(again.status.success());
    let (_, rows_again) = csv(&out.join("summary.csv"));
    assert_eq!(rows_again.len(), 6);
}

#[test]
fn keys_and_values_that_cannot_be_factors_are_one_line_errors_before_anything_runs() {
    for (factors, want) in [
        (
            "\"map_elites.initial_populaton\" = [5, 20]",
            &["sweep.factors", "initial_populaton", "is not a run setting"][..],
        ),
        (
            "\"mapelites.initial_population\" = [5]",
            &["sweep.factors", "mapelites", "is not one of"][..],
        ),
        (
            "\"evaluations\" = [5]",
            &["sweep.factors", "section.field"][..],
        ),
        (
            "\"map_elites.initial_population\" = [5, \"many\"]",
            &["sweep.factors", "initial_population", "many"][..],
        ),
        (
            "\"map_elites.initial_population\" = [0]",
            &["sweep.factors", "initial_population", "= 0"][..],
        ),
        (
            "\"map_elites.initial_population\" = []",
            &["sweep.factors", "lists no values"][..],
        ),
        (
            "\"map_elites.initial_population\" = [5, 5]",
            &["initial_population", "5"][..],
        ),
        (
            "\"map_elites.variation\" = [\"gaussian\", \"levy\"]",
            &[
                "map_elites.variation",
                "levy",
                "known: gaussian, iso-line-dd, cauchy",
            ][..],
        ),
        (
            "\"map_elites.selection\" = [\"tournament\"]",
            &[
                "map_elites.selection",
                "tournament",
                "known: uniform, curiosity",
            ][..],
        ),
        (
            "\"behaviour.turn_rate_reading\" = [\"a b\"]",
            &["sweep.factors", "cannot name a run folder"][..],
        ),
    ] {
        let tmp = tempfile::tempdir().unwrap();
        let o = sweep(tmp.path(), factors);
        fails_with_one_line(&o, want, factors);
        assert!(
            !tmp.path().join("out").exists(),
            "{factors}: the sweep wrote its folder before refusing"
        );
    }
}

/// The plug-in operators are factors like any setting: both columns in `summary.csv`, both
/// values in each run's settings, an effect table for each.
#[test]
fn variation_and_selection_are_sweep_factors() {
    let tmp = tempfile::tempdir().unwrap();
    let o = sweep(
        tmp.path(),
        "\"map_elites.variation\" = [\"gaussian\", \"iso-line-dd\"]\n\
         \"map_elites.selection\" = [\"uniform\", \"curiosity\"]",
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = tmp.path().join("out");
    let (header, rows) = csv(&out.join("summary.csv"));
    let sigma = header.iter().position(|h| h == "sigma").unwrap();
    assert_eq!(
        header[sigma + 1..sigma + 3],
        ["map_elites.selection", "map_elites.variation"]
    );
    assert_eq!(rows.len(), 12);
    let mut variants = BTreeSet::new();
    for r in &rows {
        let name = format!(
            "robot2-r5-all-hard-s0.2-map_elites.selection={}-map_elites.variation={}-{:02}",
            r[sigma + 1],
            r[sigma + 2],
            r[header.iter().position(|h| h == "run").unwrap()]
                .parse::<u32>()
                .unwrap()
        );
        let meta = std::fs::read_to_string(out.join("runs").join(&name).join("meta.json"))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let meta: serde_json::Value = serde_json::from_str(&meta).unwrap();
        let me = &meta["settings"]["map_elites"];
        // The defaults are left out of the settings, as runs of earlier versions wrote them.
        let variation = me["variation"].as_str().unwrap_or("gaussian");
        let selection = me["selection"].as_str().unwrap_or("uniform");
        assert_eq!(
            (selection, variation),
            (r[sigma + 1].as_str(), r[sigma + 2].as_str())
        );
        variants.insert((selection.to_string(), variation.to_string()));
    }
    assert_eq!(variants.len(), 4);
    let analysed = std::fs::read_to_string(out.join("effects.md")).unwrap();
    assert!(
        analysed.contains("map_elites.variation — grouped by"),
        "{analysed}"
    );
    assert!(
        analysed.contains("map_elites.selection — grouped by"),
        "{analysed}"
    );
}

/// The paper's two unstated readings as factors: their values name the runs, reach each
/// run's `meta.json` and `done.json`, and a run at the defaults names neither (its
/// settings are what they were before the readings were settings). k = 1 makes
/// `some-hard` mutate every gene; both runs of a unit share nothing but their robot.
#[test]
fn the_papers_open_readings_are_settings_and_factors() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("r.toml");
    std::fs::write(
        &path,
        r#"
[map_elites]
evaluations = 24
initial_population = 8

[sweep]
robots = ["robot2"]
sigmas = [0.2]
resolutions = [5]
mutations = ["some-hard"]
runs = 1
resamples = 99

[sweep.factors]
"map_elites.some_k" = ["genes", 1]
"controller.phase_unit" = ["period", "radian"]
"#,
    )
    .unwrap();
    let out = tmp.path().join("out");
    let o = quiet_sweep(&path, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, rows) = csv(&out.join("summary.csv"));
    assert!(
        header.contains(&"map_elites.some_k".to_string()),
        "{header:?}"
    );
    assert!(
        header.contains(&"controller.phase_unit".to_string()),
        "{header:?}"
    );
    assert_eq!(rows.len(), 4);
    let folder = |unit: &str, k: &str| {
        out.join("runs").join(format!(
            "robot2-r5-some-hard-s0.2-controller.phase_unit={unit}-map_elites.some_k={k}-00"
        ))
    };
    let settings = |dir: &Path, file: &str| -> serde_json::Value {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join(file)).unwrap()).unwrap();
        v["settings"].clone()
    };
    for file in ["meta.json", "done.json"] {
        let s = settings(&folder("radian", "1"), file);
        assert_eq!(s["controller"]["phase_unit"], "radian", "{file}: {s}");
        assert_eq!(s["map_elites"]["some_k"], 1, "{file}: {s}");
        let s = settings(&folder("period", "genes"), file);
        assert!(s.get("controller").is_none(), "{file}: {s}");
        assert!(s["map_elites"].get("some_k").is_none(), "{file}: {s}");
    }
    // The sweep's own record of its configuration names both factors, and resuming it
    // finds every run finished.
    let again = quiet_sweep(&out.join("sweep.toml"), &out);
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    let dry = common::gaitmap(&[
        "sweep",
        "--config",
        out.join("sweep.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--dry-run",
    ]);
    let text = String::from_utf8_lossy(&dry.stdout);
    assert!(text.contains("4 runs (4 finished)"), "{text}");
    assert!(
        text.contains("map_elites.some_k swept over genes, 1")
            && text.contains("controller.phase_unit swept over period, radian"),
        "{text}"
    );
}

/// The presets use the calibrated readings (docs/readings.md), and their dry run says so.
#[test]
fn the_presets_name_their_readings_in_the_dry_run() {
    for preset in ["quick", "paper"] {
        let o = common::gaitmap(&["sweep", "--preset", preset, "--dry-run"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            text.contains("map_elites.some_k = 4; controller.phase_unit = radian"),
            "{preset}: {}",
            text.lines().last().unwrap_or("")
        );
    }
}
