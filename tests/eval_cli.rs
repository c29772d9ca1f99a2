//! `gaitmap genome` and `gaitmap eval` as a user runs them.

mod common;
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
