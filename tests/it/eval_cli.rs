//! `gaitmap genome` and `gaitmap eval` as a user runs them.

use crate::common;
use common::gaitmap;

const FIELDS: [&str; 11] = [
    "genome",
    "turn_rate",
    "forward_speed",
    "radius",
    "se_r",
    "mean_abs_pitch",
    "mean_height",
    "penalty",
    "fitness",
    "tilted",
    "unstable",
];

#[test]
fn eval_prints_one_json_object_per_evaluation_and_a_trace() {
    let dir = tempfile::tempdir().unwrap();
    let trace = dir.path().join("trace.csv");
    let out = gaitmap(&[
        "eval",
        "--robot",
        "robot2",
        "--random",
        "5",
        "--evaluations",
        "3",
        "--trace",
        trace.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<serde_json::Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3);
    for l in &lines {
        for f in FIELDS {
            assert!(l.get(f).is_some(), "missing {f} in {l}");
        }
        assert_eq!(l["genome"].as_array().unwrap().len(), 15);
        let penalty = l["penalty"].as_f64().unwrap();
        let fitness = l["fitness"].as_f64().unwrap();
        assert!((fitness - (-5.0 * penalty.log10()).max(0.0)).abs() < 1e-9);
    }
    // Consecutive evaluations continue from where the robot was: they differ.
    assert_ne!(lines[0]["turn_rate"], lines[1]["turn_rate"]);
    let text = std::fs::read_to_string(&trace).unwrap();
    let mut rows = text.lines();
    assert_eq!(
        rows.next().unwrap(),
        "evaluation,sample,t,x,y,z,yaw,pitch,roll,qw,qx,qy,qz"
    );
    assert_eq!(rows.count(), 3 * 17);
    // Same seed, same gait and the same numbers.
    let again = gaitmap(&[
        "eval",
        "--robot",
        "robot2",
        "--random",
        "5",
        "--evaluations",
        "3",
    ]);
    assert_eq!(String::from_utf8(again.stdout).unwrap(), stdout);
}

#[test]
fn eval_rejects_bad_input_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let short = dir.path().join("short.json");
    std::fs::write(&short, "[0.1, 0.2]").unwrap();
    let junk = dir.path().join("junk.json");
    std::fs::write(&junk, "{\"not\": \"a genome\"}").unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["eval", "--robot", "robot9", "--random", "1"],
            "unknown robot",
        ),
        (
            vec![
                "eval",
                "--robot",
                "robot2",
                "--genome",
                short.to_str().unwrap(),
            ],
            "needs 15",
        ),
        (
            vec![
                "eval",
                "--robot",
                "robot2",
                "--genome",
                junk.to_str().unwrap(),
            ],
            "not a JSON array",
        ),
        (
            vec!["eval", "--robot", "robot2", "--genome", "/nonexistent.json"],
            "cannot read",
        ),
    ];
    for (args, want) in cases {
        let out = gaitmap(&args);
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(want) && err.trim().lines().count() == 1,
            "{args:?}: {err}"
        );
    }
}

#[test]
fn genome_lists_names_and_the_neutral_genome() {
    let out = gaitmap(&["genome", "--robot", "robot5", "--json"]);
    assert!(out.status.success());
    let g: Vec<f64> = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(g.len(), 38);
    // 6 pairs and 2 midline joints: one duty gene each, at 0.5; everything else 0.
    assert_eq!(g.iter().filter(|&&x| x == 0.5).count(), 8);
    assert_eq!(g.iter().filter(|&&x| x == 0.0).count(), 30);
    let table = String::from_utf8(gaitmap(&["genome", "--robot", "robot2"]).stdout).unwrap();
    for name in [
        "front_hip.phase",
        "front_hip.phase_diff",
        "front_knee.v1",
        "rear_hip.duty",
    ] {
        assert!(table.contains(name), "{name} missing from\n{table}");
    }
}

/// The descriptors and fitness of an eval's JSON line, without the genome it printed.
fn scores(stdout: &[u8]) -> Vec<serde_json::Value> {
    String::from_utf8_lossy(stdout)
        .lines()
        .map(|l| {
            let mut v: serde_json::Value = serde_json::from_str(l).unwrap();
            v.as_object_mut().unwrap().remove("genome");
            v
        })
        .collect()
}

/// A gait keeps its meaning across the phase units: the stored forward walk written in
/// radians and read in radians walks as it does in periods; a file written in one unit
/// and run in the other is converted, and stderr says so; the same numbers read in the
/// other unit without a stated unit are another gait.
#[test]
fn a_genome_file_is_read_in_the_unit_it_was_written_in() {
    let dir = tempfile::tempdir().unwrap();
    let periods = "tests/data/genomes/robot3-forward.json";
    let genes: Vec<f64> = serde_json::from_str(&std::fs::read_to_string(periods).unwrap()).unwrap();
    // robot3's layout: the genome command names each gene; phases end in .phase(_diff).
    let listing = gaitmap(&["genome", "--robot", "robot3"]);
    let names: Vec<String> = String::from_utf8(listing.stdout)
        .unwrap()
        .lines()
        .skip(2)
        .filter_map(|l| l.split_whitespace().nth(1).map(str::to_string))
        .take(genes.len())
        .collect();
    assert_eq!(names.len(), genes.len(), "{names:?}");
    let tau = std::f64::consts::TAU;
    let in_radians: Vec<f64> = genes
        .iter()
        .zip(&names)
        .map(|(g, n)| {
            if n.ends_with(".phase") || n.ends_with(".phase_diff") {
                g * tau
            } else {
                *g
            }
        })
        .collect();
    assert!(in_radians != genes, "the forward walk has phases");
    let radian_file = dir.path().join("radian.json");
    std::fs::write(
        &radian_file,
        serde_json::json!({"phase_unit": "radian", "genes": in_radians}).to_string(),
    )
    .unwrap();
    let bare_radians = dir.path().join("bare.json");
    std::fs::write(&bare_radians, serde_json::to_string(&in_radians).unwrap()).unwrap();
    let radian_path = radian_file.to_str().unwrap();
    let run = |file: &str, unit: &str| {
        let o = gaitmap(&[
            "eval",
            "--robot",
            "robot3",
            "--genome",
            file,
            "--evaluations",
            "2",
            "--phase-unit",
            unit,
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        o
    };
    // The same walk: a phase × 2π / 2π may differ from the phase in its last bit, so the
    // scores agree to 1e-6, not bit for bit.
    let close = |a: &[serde_json::Value], b: &[serde_json::Value]| {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            for field in ["fitness", "turn_rate", "forward_speed", "mean_height"] {
                let (p, q) = (x[field].as_f64().unwrap(), y[field].as_f64().unwrap());
                assert!((p - q).abs() < 1e-6, "{field}: {p} vs {q}");
            }
        }
    };
    let reference = scores(&run(periods, "period").stdout);
    let same = run(radian_path, "radian");
    close(&reference, &scores(&same.stdout));
    assert!(
        same.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&same.stderr)
    );
    // Written in radians, run in periods: converted, said so, the same walk.
    let converted = run(radian_path, "period");
    let note = String::from_utf8_lossy(&converted.stderr);
    assert!(
        note.contains("converted") && note.contains("radian"),
        "{note}"
    );
    close(&reference, &scores(&converted.stdout));
    // A bare array is in periods: the radian numbers read so are another gait.
    let other = scores(&run(bare_radians.to_str().unwrap(), "period").stdout);
    let fitness = |v: &[serde_json::Value]| v[0]["fitness"].as_f64().unwrap();
    assert!((fitness(&reference) - fitness(&other)).abs() > 1e-3);
    // A unit the file cannot have is refused on one line.
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, r#"{"phase_unit": "degree", "genes": [0.0]}"#).unwrap();
    let o = gaitmap(&[
        "eval",
        "--robot",
        "robot3",
        "--genome",
        bad.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("genome file") && e.trim().lines().count() == 1,
        "{e}"
    );
    // `genome --json --phase-unit radian` writes the unit with the genes.
    let o = gaitmap(&[
        "genome",
        "--robot",
        "robot3",
        "--json",
        "--phase-unit",
        "radian",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["phase_unit"], "radian");
    assert_eq!(v["genes"].as_array().unwrap().len(), genes.len());
}
