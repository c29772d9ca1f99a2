//! Physics regressions: the torso trajectories of fixed gaits over three consecutive
//! evaluations (no reset in between), compared with the stored files of this build's
//! engine at a tolerance of 1e-6 (metres, radians, quaternion units): under
//! `tests/data/trajectories/` for the default engine (MuJoCo 2.2.2), under
//! `tests/data/trajectories/mujoco-X.Y.Z/` for another (`scripts/mujoco3`).
//!
//! The stored files come from `scripts/regenerate-trajectories` (i.e. `gaitmap eval --robot R
//! --genome tests/data/genomes/R-G.json --evaluations 3 --trace ...`). A difference means the
//! physics, the robots, the controller or the sampling changed: regenerate only when that was
//! the intent.

use std::path::PathBuf;
use std::sync::Arc;

use gaitmap::evaluation::{EvaluationConfig, Evaluator, TraceRow, evaluate_repeatedly};
use gaitmap::morphology::{ROBOT_NAMES, Robot, robot, to_mjcf};
use gaitmap::sim::Model;

const TOLERANCE: f64 = 1e-6;
const EVALUATIONS: usize = 3;
const GAITS: [&str; 3] = ["stand", "forward", "turn"];

fn data(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(path)
}

fn genome(robot: &str, gait: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(data(&format!("genomes/{robot}-{gait}.json"))).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// The stored trajectories of this build's engine.
fn trajectories() -> String {
    match gaitmap::sim::engine::tag() {
        None => "trajectories".to_string(),
        Some(tag) => format!("trajectories/{}", tag.replace(' ', "-")),
    }
}

fn stored(robot: &str, gait: &str) -> Vec<TraceRow> {
    let path = data(&format!("{}/{robot}-{gait}.csv", trajectories()));
    let mut r = csv::Reader::from_path(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    // Trace rows are read by position under their header.
    let header = r.headers().unwrap().clone();
    assert!(
        header.iter().eq(TraceRow::columns()),
        "{}: header {header:?}",
        path.display()
    );
    r.records()
        .map(|record| record.unwrap().deserialize(None).unwrap())
        .collect()
}

fn simulate(r: &Robot, genome: &[f64]) -> Vec<TraceRow> {
    let model = Arc::new(Model::from_xml(&r.name, &to_mjcf(r)).unwrap());
    let mut ev = Evaluator::new(
        r,
        model,
        EvaluationConfig::default(),
        Default::default(),
        Default::default(),
    )
    .unwrap();
    evaluate_repeatedly(&mut ev, genome, EVALUATIONS).unwrap().1
}

/// Largest absolute difference over every numeric field, and where it is.
fn max_difference(a: &[TraceRow], b: &[TraceRow]) -> (f64, String) {
    assert_eq!(a.len(), b.len(), "sample counts differ");
    let mut worst = (0.0, String::new());
    for (row, other) in a.iter().zip(b) {
        assert_eq!(
            (row.evaluation, row.sample),
            (other.evaluation, other.sample)
        );
        let (x, y) = (&row.point, &other.point);
        let fields = [
            ("t", x.t, y.t),
            ("x", x.x, y.x),
            ("y", x.y, y.y),
            ("z", x.z, y.z),
            ("yaw", x.yaw, y.yaw),
            ("pitch", x.pitch, y.pitch),
            ("roll", x.roll, y.roll),
            ("qw", x.qw, y.qw),
            ("qx", x.qx, y.qx),
            ("qy", x.qy, y.qy),
            ("qz", x.qz, y.qz),
        ];
        for (name, u, v) in fields {
            let d = (u - v).abs();
            if d > worst.0 {
                worst = (
                    d,
                    format!(
                        "evaluation {} sample {} {name}: {u} vs {v}",
                        row.evaluation, row.sample
                    ),
                );
            }
        }
    }
    worst
}

#[test]
fn stored_trajectories_are_reproduced() {
    for name in ROBOT_NAMES {
        let r = robot(name).unwrap();
        for gait in GAITS {
            let want = stored(name, gait);
            assert_eq!(
                want.len(),
                EVALUATIONS * 17,
                "{name}-{gait}: stored samples"
            );
            let got = simulate(&r, &genome(name, gait));
            let (d, at) = max_difference(&got, &want);
            assert!(d <= TOLERANCE, "{name}-{gait} differs by {d:e} at {at}");
        }
    }
}

#[test]
fn the_gaits_really_move() {
    // The stored gaits are not all standing still: a walking and a turning gait per robot.
    for name in ROBOT_NAMES {
        let forward = stored(name, "forward");
        let turn = stored(name, "turn");
        let first = &forward[0];
        let last = forward.last().unwrap();
        let dist = (last.point.x - first.point.x).hypot(last.point.y - first.point.y);
        assert!(
            dist > 0.2,
            "{name}: forward gait moved only {dist:.3} m in 3 evaluations"
        );
        // Heading is unwrapped within an evaluation: add up each evaluation's turn.
        let yaw: f64 = turn
            .chunks(17)
            .map(|e| e[16].point.yaw - e[0].point.yaw)
            .sum();
        assert!(
            yaw.abs() > 1.5,
            "{name}: turning gait turned only {yaw:.3} rad in 12 s"
        );
    }
}

#[test]
fn a_change_of_friction_breaks_the_regression() {
    // The check must be able to fail: the same gait on a slipperier floor walks differently.
    let mut r = robot("robot3").unwrap();
    r.legged_mut().unwrap().friction = 0.35;
    let got = simulate(&r, &genome("robot3", "forward"));
    let (d, at) = max_difference(&got, &stored("robot3", "forward"));
    assert!(
        d > 100.0 * TOLERANCE,
        "friction 0.35 left the trajectory within {d:e} ({at})"
    );
}
