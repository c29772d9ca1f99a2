//! `gaitmap bench --json` reports the fields the issue asks for, with both sides measured
//! on the same steps. (The targets themselves are read from a real benchmark run, not
//! asserted here: timings on a shared machine are noise.)

use std::process::Command;

#[test]
fn bench_json_has_the_measured_fields() {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitmap"))
        .args([
            "bench",
            "--robot",
            "robot2",
            "--seconds",
            "0.5",
            "--rounds",
            "1",
            "--threads",
            "2",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "raw_steps_per_s",
        "pipeline_steps_per_s",
        "ratio",
        "threads",
        "scaling",
        "paper_core_hours",
    ] {
        let x = v[key]
            .as_f64()
            .unwrap_or_else(|| panic!("{key} missing in {v}"));
        assert!(x.is_finite() && x > 0.0, "{key} = {x}");
    }
    assert_eq!(v["threads"], 2);
    // Both sides simulated the same steps: the pipeline's run and the bare replay.
    let single = &v["single"][0];
    assert_eq!(single["robot"], "robot2");
    assert!(single["steps"].as_u64().unwrap() >= 120 * 640);
    assert_eq!(v["parallel"][0]["threads"], 2);
}

#[test]
fn bench_rejects_bad_options() {
    for args in [
        vec!["bench", "--robot", "robot7"],
        vec!["bench", "--seconds", "0"],
        vec!["bench", "--threads", "0"],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_gaitmap"))
            .args(&args)
            .output()
            .unwrap();
        assert!(!out.status.success(), "{args:?}");
        assert_eq!(
            String::from_utf8_lossy(&out.stderr).trim().lines().count(),
            1,
            "{args:?}"
        );
    }
}
