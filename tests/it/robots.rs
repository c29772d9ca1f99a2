//! The four robots as MuJoCo compiles them from the checked-in `models/` files
//! (docs/experiment.md, "Robots"), and the safe layer's handling of broken models and
//! MuJoCo errors.

use std::path::PathBuf;
use std::sync::Arc;

use gaitmap::morphology::{ROBOT_NAMES, robot};
use gaitmap::sim::{Model, SimError, Simulation};

fn model_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("models")
        .join(format!("{name}.xml"))
}

fn load(name: &str) -> Arc<Model> {
    Arc::new(Model::from_file(&model_path(name)).unwrap_or_else(|e| panic!("{name}: {e}")))
}

#[test]
fn joint_actuator_and_leg_counts_match_the_paper() {
    // (legs, joints) from the paper's setup table.
    let expected = [(4, 6), (4, 9), (4, 10), (6, 14)];
    for (name, (legs, joints)) in ROBOT_NAMES.iter().zip(expected) {
        let m = load(name);
        assert_eq!(m.nu(), joints, "{name}: actuators");
        let hinges = (0..m.njnt()).filter(|&j| m.joint_type(j) == 3).count();
        assert_eq!(hinges, joints, "{name}: hinge joints");
        assert_eq!(
            m.njnt(),
            joints + 1,
            "{name}: hinges plus the free root joint"
        );
        assert_eq!(
            robot(name).unwrap().legged().unwrap().leg_count(),
            legs,
            "{name}: legs"
        );
        let sides = (0..m.nbody())
            .map(|b| m.body_name(b))
            .filter(|n| n.ends_with("_left") || n.ends_with("_right"))
            .count();
        assert_eq!(sides, legs, "{name}: leg root bodies");
    }
}

#[test]
fn time_step_and_friction_are_the_papers() {
    for name in ROBOT_NAMES {
        let m = load(name);
        assert_eq!(m.timestep_s(), 1.0 / 128.0, "{name}");
        for f in m.geom_sliding_friction() {
            assert_eq!(f, 0.3, "{name}: sliding friction");
        }
        let g = m.gravity();
        assert_eq!(g, [0.0, 0.0, -9.81], "{name}");
    }
}

#[test]
fn servos_are_limited_to_the_stall_torque_and_the_joint_range() {
    for name in ROBOT_NAMES {
        let m = load(name);
        for a in 0..m.nu() {
            let joint = m.actuator_name(a);
            let stall = robot(name)
                .unwrap()
                .legged()
                .unwrap()
                .servo_of(&joint)
                .unwrap_or_else(|| panic!("{name}: no servo for {joint}"))
                .stall_torque_nm;
            assert_eq!(
                m.actuator_force_range(a),
                [-stall, stall],
                "{name}: {}",
                m.actuator_name(a)
            );
            let j = m.actuator_joint(a);
            assert_eq!(
                m.actuator_ctrl_range(a),
                m.joint_range(j),
                "{name}: {}",
                m.actuator_name(a)
            );
            let [lo, hi] = m.joint_range(j);
            assert_eq!(lo, -hi, "{name}: ranges are symmetric about 0");
        }
    }
}

/// Angle of the torso's up axis from vertical, degrees.
fn tilt_deg(q: [f64; 4]) -> f64 {
    (1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]))
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

#[test]
fn every_robot_stands_for_ten_seconds_with_all_set_points_zero() {
    for name in ROBOT_NAMES {
        let m = load(name);
        let torso = m.body_id("torso").unwrap();
        let mut sim = Simulation::new(m.clone()).unwrap();
        let design_height = robot(name).unwrap().legged().unwrap().standing_height_m();
        for _ in 0..1280 {
            sim.ctrl_mut().fill(0.0);
            sim.step(1).unwrap();
        }
        let z = sim.body_position(torso)[2];
        let tilt = tilt_deg(sim.body_quaternion(torso));
        assert!(
            tilt < 10.0,
            "{name}: torso {tilt:.1}° from vertical after 10 s"
        );
        // Kept its height: within 1 cm of the design's standing height (contacts sink a little).
        assert!(
            (z - design_height).abs() < 0.01,
            "{name}: torso at {z:.4} m, design {design_height:.4} m"
        );
        assert_eq!(
            sim.warning_count(gaitmap::sim::Warning::BadQacc),
            0,
            "{name}"
        );
    }
}

#[test]
fn malformed_xml_is_a_typed_error_with_mujocos_message() {
    let e =
        Model::from_xml("broken", "<mujoco><worldbody><body></worldbody></mujoco>").unwrap_err();
    match &e {
        SimError::Load { name, message } => {
            assert_eq!(name, "broken");
            assert!(
                message.to_lowercase().contains("xml"),
                "MuJoCo's message: {message}"
            );
        }
        other => panic!("expected a load error, got {other:?}"),
    }
}

#[test]
fn semantically_wrong_mjcf_is_a_typed_error_with_mujocos_message() {
    // Well-formed XML, but the actuator drives a joint that does not exist.
    let xml = r#"<mujoco><worldbody><body><joint name="a" type="hinge"/><geom size="0.1"/></body></worldbody>
        <actuator><position joint="missing"/></actuator></mujoco>"#;
    match Model::from_xml("wrong", xml).unwrap_err() {
        SimError::Load { message, .. } => assert!(message.contains("missing"), "{message}"),
        other => panic!("expected a load error, got {other:?}"),
    }
    // A file that is not there.
    match Model::from_file(&PathBuf::from("/nonexistent/robot.xml")).unwrap_err() {
        SimError::Load { message, .. } => assert!(!message.is_empty()),
        other => panic!("expected a load error, got {other:?}"),
    }
}

/// The same on MuJoCo >= 3, where `nstack` is a legacy size and the stack is part of the
/// arena (`memory`). MuJoCo 4.2.0 no longer fails inside a step when the arena runs short
/// (it drops contacts and warns, measured with one to four falling boxes and 1-4 KiB),
/// so the fatal error is provoked where it still happens, compiling the model or making
/// its data: it must come back as an error, not end the process.
fn a_fatal_mujoco_error_in_the_arena_comes_back_as_an_error() {
    let xml = r#"<mujoco><size memory="1K"/><worldbody><geom type="plane" size="1 1 0.1"/>
        <body pos="0 0 0.5"><joint type="free"/><geom type="box" size="0.1 0.1 0.1"/></body>
        <body pos="0.25 0 0.5"><joint type="free"/><geom type="box" size="0.1 0.1 0.1"/></body>
        </worldbody></mujoco>"#;
    // MuJoCo 4.2.0 already runs out of stack compiling (setInertia0); a later version may
    // get further and fail making the data.
    let m = match Model::from_xml("tiny-arena", xml) {
        Err(SimError::Load { message, .. }) => {
            assert!(message.to_lowercase().contains("stack"), "{message}");
            return;
        }
        other => Arc::new(other.unwrap()),
    };
    match Simulation::new(m) {
        Err(SimError::Runtime(message)) => {
            assert!(message.to_lowercase().contains("stack"), "{message}");
        }
        other => panic!("expected a runtime error, got {:?}", other.map(|_| ())),
    }
}

#[test]
fn a_fatal_mujoco_error_during_a_step_comes_back_as_an_error() {
    // A stack far too small for the step: MuJoCo raises mju_error ("insufficient memory"),
    // which by default would print "Press Enter to exit" and exit the process.
    if gaitmap::sim::engine::MODERN {
        return a_fatal_mujoco_error_in_the_arena_comes_back_as_an_error();
    }
    let xml = r#"<mujoco><size nstack="200"/><worldbody><geom type="plane" size="1 1 0.1"/>
        <body pos="0 0 0.1"><joint type="free"/><geom type="box" size="0.1 0.1 0.1"/></body>
        </worldbody></mujoco>"#;
    let m = Arc::new(Model::from_xml("tiny-stack", xml).unwrap());
    let mut sim = match Simulation::new(m.clone()) {
        Ok(sim) => sim,
        // mj_forward in the constructor may already run out of stack.
        Err(SimError::Runtime(message)) => {
            assert!(message.to_lowercase().contains("stack"), "{message}");
            return;
        }
        Err(other) => panic!("expected a runtime error, got {other:?}"),
    };
    match sim.step(10) {
        Err(SimError::Runtime(message)) => {
            assert!(
                message.to_lowercase().contains("stack") || message.contains("memory"),
                "{message}"
            );
        }
        other => panic!("expected a runtime error, got {other:?}"),
    }
    // The data is now unfit: further steps are refused without calling MuJoCo, and the
    // steps that failed are not counted.
    assert!(sim.is_poisoned());
    assert!(sim.steps() < 10, "{} steps counted", sim.steps());
    assert!(matches!(sim.step(1), Err(SimError::Poisoned(_))));
    assert!(matches!(sim.forward(), Err(SimError::Poisoned(_))));
    // A reset heals it: MuJoCo runs again from the initial state, as the first time
    // (a step, then out of stack again).
    let steps = sim.steps();
    sim.reset().unwrap();
    assert!(!sim.is_poisoned());
    assert!(matches!(sim.step(10), Err(SimError::Runtime(_))));
    assert_eq!(
        sim.steps(),
        2 * steps,
        "the same steps complete after the reset"
    );
}

#[test]
fn the_generated_models_compile_without_warnings() {
    for name in ROBOT_NAMES {
        let m = load(name);
        assert!(
            m.compiler_warning().is_none(),
            "{name}: {:?}",
            m.compiler_warning()
        );
    }
}

#[test]
fn checked_in_models_match_the_generator() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gaitmap"))
        .args(["models", "--check", "--out"])
        .arg(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("models"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn models_check_fails_on_a_changed_file() {
    let dir = tempfile::tempdir().unwrap();
    let bin = env!("CARGO_BIN_EXE_gaitmap");
    let status = std::process::Command::new(bin)
        .args(["models", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(status.status.success());
    let path = dir.path().join("robot4.xml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("0.3 0.005", "0.5 0.005");
    std::fs::write(&path, text).unwrap();
    let out = std::process::Command::new(bin)
        .args(["models", "--check", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("robot4.xml") && err.lines().count() == 1,
        "{err}"
    );
}

#[test]
fn right_legs_are_mirror_images_of_the_left_in_the_compiled_model() {
    // Every right-side body sits at the mirror image (y → −y) of its left twin, and every
    // right joint turns about the reflected axis (x, y, z) → (−x, y, −z), so equal set
    // points give mirror-image poses.
    for name in ROBOT_NAMES {
        let m = load(name);
        let mut checked = 0;
        for b in 0..m.nbody() {
            let left = m.body_name(b);
            if !left.contains("_left") {
                continue;
            }
            let right = m.body_id(&left.replace("_left", "_right")).unwrap();
            let (pl, pr) = (m.body_pos(b), m.body_pos(right));
            assert!(
                (pl[0] - pr[0]).abs() < 1e-12
                    && (pl[1] + pr[1]).abs() < 1e-12
                    && (pl[2] - pr[2]).abs() < 1e-12,
                "{name}: {left} at {pl:?}, its twin at {pr:?}"
            );
            checked += 1;
        }
        for j in 0..m.njnt() {
            let left = m.joint_name(j);
            if !left.contains("_left") {
                continue;
            }
            let right = m.joint_id(&left.replace("_left", "_right")).unwrap();
            let (al, ar) = (m.joint_axis(j), m.joint_axis(right));
            assert!(
                (al[0] + ar[0]).abs() < 1e-12
                    && (al[1] - ar[1]).abs() < 1e-12
                    && (al[2] + ar[2]).abs() < 1e-12,
                "{name}: {left} axis {al:?}, its twin {ar:?}"
            );
            assert_eq!(m.joint_range(j), m.joint_range(right), "{name}: {left}");
            checked += 1;
        }
        // Every leg root and link body, and every left joint (half the leg joints).
        let r = robot(name).unwrap();
        assert!(
            checked > (r.joint_count() - r.legged().unwrap().spine.len()) / 2,
            "{name}: {checked}"
        );
    }
}

#[test]
fn a_symmetric_gait_walks_straight_on_every_robot() {
    // With Δφ = 0 on every pair and the spine held straight, the two sides move as mirror
    // images, so the robot must not turn: |b_T| stays near 0 (MuJoCo's contact solver is
    // not exactly symmetric, hence the tolerance). The same gaits with the right side half
    // a period late do turn or drift, so the check can tell the difference.
    use gaitmap::controller::{GeneKind, genome_layout};
    use gaitmap::evaluation::{EvaluationConfig, Evaluator, evaluate_repeatedly};
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};
    for name in ROBOT_NAMES {
        let r = robot(name).unwrap();
        let layout = genome_layout(&r);
        let mut ev = Evaluator::new(
            &r,
            load(name),
            EvaluationConfig::default(),
            Default::default(),
            Default::default(),
        )
        .unwrap();
        let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
        let normal = Normal::new(0.0_f64, 0.6).unwrap();
        let mut moved = 0.0_f64;
        for _ in 0..4 {
            let genome: Vec<f64> = layout
                .iter()
                .map(|g| match g.kind {
                    GeneKind::PhaseDiff => 0.0,
                    _ if g.name.starts_with("spine") && g.kind.is_bounded() => 0.0,
                    k if k.is_bounded() => normal.sample(&mut rng).clamp(-1.0, 1.0),
                    k => k.neutral() + normal.sample(&mut rng),
                })
                .collect();
            let (results, _) = evaluate_repeatedly(&mut ev, &genome, 2).unwrap();
            for e in &results {
                assert!(!e.tilted && !e.unstable, "{name}: {e:?}");
                assert!(
                    e.behaviour.turn_rate.abs() < 0.02,
                    "{name}: a symmetric gait turns at {} rad/s ({genome:?})",
                    e.behaviour.turn_rate
                );
                moved = moved.max(e.behaviour.forward_speed.abs());
            }
        }
        assert!(
            moved > 0.02,
            "{name}: the symmetric gaits barely move ({moved} m/s)"
        );
    }
}
