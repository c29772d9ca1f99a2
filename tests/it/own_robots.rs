//! Robots of one's own, end to end through the command line: a sweep of the two example
//! robots (`robots/examples/crab.toml`, legged, and `lizard-mjcf.toml`, its own MJCF)
//! with its statistics and report, resumed; a changed description that refuses to mix
//! with the runs of the old one; the other commands taking a description path.

use std::path::Path;

use crate::common;
use common::gaitmap;

fn ok(args: &[&str]) -> String {
    let out = gaitmap(args);
    assert!(
        out.status.success(),
        "gaitmap {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn summary_robots(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("summary.csv")).unwrap();
    text.lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().to_string())
        .collect()
}

#[test]
fn a_sweep_of_the_example_robots_runs_analyses_reports_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("own");
    let out = out.to_str().unwrap();
    let args = [
        "sweep",
        "--config",
        "configs/own-robots.toml",
        "--runs",
        "2",
        "--evaluations",
        "60",
        "--allow-short-budget",
        "--no-media",
        "--out",
        out,
    ];
    ok(&args);
    let robots = summary_robots(Path::new(out));
    assert_eq!(robots.len(), 2 * 2 * 2 * 2, "robots × σ × operators × runs");
    assert_eq!(robots.iter().filter(|r| *r == "crab").count(), 8);
    assert_eq!(robots.iter().filter(|r| *r == "lizard").count(), 8);
    let effects = std::fs::read_to_string(Path::new(out).join("effects.csv")).unwrap();
    // σ compared within each robot (and resolution): two strata, one per robot.
    assert!(effects.contains("sigma,0.4,0.1,pareto,"), "{effects}");
    assert!(effects.contains(",2,8,8,robot+resolution,"), "{effects}");
    let page = std::fs::read_to_string(Path::new(out).join("report/index.html")).unwrap();
    assert!(page.contains("archive-crab") && page.contains("archive-lizard"));
    // The run records its robot: the description, and the MJCF of a model of one's own.
    let meta: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(Path::new(out).join("runs/lizard-r5-all-hard-s0.1-00/meta.json"))
            .unwrap(),
    )
    .unwrap();
    assert_eq!(meta["robot"]["origin"], "robots/examples/lizard-mjcf.toml");
    assert_eq!(
        meta["robot"]["mjcf"],
        include_str!("../../robots/examples/lizard.xml")
    );

    // Resuming finds every run finished: the summary (wall times included) stays.
    let before = std::fs::read_to_string(Path::new(out).join("summary.csv")).unwrap();
    ok(&args);
    let after = std::fs::read_to_string(Path::new(out).join("summary.csv")).unwrap();
    assert_eq!(before, after);
}

#[test]
fn runs_of_two_versions_of_a_robot_never_mix() {
    let dir = tempfile::tempdir().unwrap();
    let robot = dir.path().join("crab.toml");
    let crab = include_str!("../../robots/examples/crab.toml");
    std::fs::write(&robot, crab).unwrap();
    let config = dir.path().join("sweep.toml");
    std::fs::write(
        &config,
        format!(
            "[sweep]\nrobots = [{:?}]\nsigmas = [0.2]\nresolutions = [5]\nmutations = [\"all-hard\"]\nruns = 1\n",
            robot.to_str().unwrap()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let args = [
        "sweep",
        "--config",
        config.to_str().unwrap(),
        "--evaluations",
        "20",
        "--allow-short-budget",
        "--no-media",
        "--out",
        out.to_str().unwrap(),
    ];
    ok(&args);
    let first = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    // A copy of the example is the example: the same name, hash and seed.
    assert!(first.contains("crab,5,all-hard,0.2,0,"));

    // The same robot, a slipperier floor: another version, which must not resume there.
    std::fs::write(&robot, crab.replace("friction = 0.5", "friction = 0.4")).unwrap();
    let refused = gaitmap(&args);
    assert!(!refused.status.success());
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert!(stderr.contains("robot"), "{stderr}");
    assert_eq!(
        std::fs::read_to_string(out.join("summary.csv")).unwrap(),
        first
    );
    // In a folder of its own it runs, with a seed of its own.
    let other = dir.path().join("other");
    let mut args2 = args;
    args2[8] = other.to_str().unwrap();
    ok(&args2);
    let seed = |s: &str| {
        s.lines()
            .nth(1)
            .unwrap()
            .split(',')
            .nth(5)
            .unwrap()
            .to_string()
    };
    let second = std::fs::read_to_string(other.join("summary.csv")).unwrap();
    assert_ne!(seed(&first), seed(&second));
}

#[test]
fn every_command_takes_a_description_path() {
    let dir = tempfile::tempdir().unwrap();
    let lizard = "robots/examples/lizard-mjcf.toml";
    let crab = "robots/examples/crab.toml";
    let genome = ok(&["genome", "--robot", lizard, "--json"]);
    let genes: Vec<f64> = serde_json::from_str(genome.trim()).unwrap();
    assert_eq!(genes.len(), 24);
    let file = dir.path().join("stand.json");
    std::fs::write(&file, genome).unwrap();
    let eval = ok(&[
        "eval",
        "--robot",
        lizard,
        "--genome",
        file.to_str().unwrap(),
    ]);
    let e: serde_json::Value = serde_json::from_str(eval.trim()).unwrap();
    assert_eq!(e["tilted"], false);
    ok(&["eval", "--robot", crab, "--random", "3"]);
    let run = dir.path().join("run");
    let printed = ok(&[
        "run",
        "--robot",
        crab,
        "--evaluations",
        "20",
        "--allow-short-budget",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert!(
        printed.starts_with("crab-r5-all-hard-s0.05-00:"),
        "{printed}"
    );
    let models = dir.path().join("models");
    ok(&["models", "--robot", crab, "--out", models.to_str().unwrap()]);
    let xml = std::fs::read_to_string(models.join("crab.xml")).unwrap();
    assert!(xml.contains("generated by gaitmap from robots/examples/crab.toml"));
    ok(&[
        "models",
        "--robot",
        crab,
        "--check",
        "--out",
        models.to_str().unwrap(),
    ]);
    let list = ok(&["models", "--list", "--robot", crab, "--robot", lizard]);
    assert!(list.contains("crab") && list.contains("lizard"), "{list}");
    // A bad path is one line naming it.
    let bad = gaitmap(&["genome", "--robot", "robots/examples/nope.toml"]);
    assert!(!bad.status.success());
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(stderr.contains("nope.toml"), "{stderr}");
}
