//! A robot compiled into a MuJoCo model, checked against what the controller and the
//! evaluation assume of it: every actuator of the genome is a position servo on a joint
//! whose range is symmetric about the standing pose 0, every actuator of the model is in
//! the genome, and the torso is a free-floating body of the given name. Then what
//! docs/experiment.md, "Robots" asks of every robot: finite values, gravity along −z, a
//! floor under the robot, a time step a sweep can afford, and standing on the neutral gait
//! (all set points 0) for 10 s. For the legged descriptions of [`crate::morphology`] most
//! of this holds by construction and the checks are cheap; for a model of one's own MJCF
//! this is where a wrong layout or a model that would give normal-looking nonsense is
//! caught, when the robot is loaded. The only simulation here is that 10 s stand, on a
//! simulation of its own.

use std::sync::Arc;

use crate::morphology::description::{CONTROL_PERIOD_S, TIMESTEP_RANGE_S};
use crate::morphology::{Body, ControlUnit, Robot, to_mjcf};
use gaitmap_mujoco::{Model, SimError, Simulation};

/// MuJoCo's joint type numbers.
const FREE_JOINT: i32 = 0;
const SLIDE_JOINT: i32 = 2;
const HINGE_JOINT: i32 = 3;

#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The model does not fit the description's genome layout or torso.
    #[error("{robot} ({origin}): {message}")]
    Layout {
        robot: String,
        origin: String,
        message: String,
    },
    /// The model fails one of the checks every robot must pass (docs/experiment.md,
    /// "Robots"; `check` names it).
    #[error("{file}: {check}: {message}")]
    Physics {
        file: String,
        check: &'static str,
        message: String,
    },
}

/// Gravity's magnitude, m/s²: within an order of magnitude of the Earth's.
pub(crate) const GRAVITY_RANGE: (f64, f64) = (1.0, 100.0);
/// How long the neutral gait must hold the robot up (docs/experiment.md, "Robots"), s.
pub(crate) const STAND_S: f64 = 10.0;
/// Standing: the torso's up axis at most this far from vertical after [`STAND_S`], degrees.
pub(crate) const STAND_TILT_DEG: f64 = 30.0;
/// Standing: the torso moves less than this in the last second, m (it has settled).
pub(crate) const STAND_SETTLED_M: f64 = 0.01;

/// Compiles `robot` and checks the model against its genome layout and torso.
pub fn compile(robot: &Robot) -> Result<Arc<Model>, ModelError> {
    let model =
        Model::from_xml(&robot.name, &to_mjcf(robot)).map_err(|e| match (e, &robot.body) {
            // A model of one's own: MuJoCo's message names the file the user wrote.
            (SimError::Load { message, .. }, Body::Mjcf(m)) => SimError::Load {
                name: m.file.clone(),
                message,
            },
            (e, _) => e,
        })?;
    check(robot, &model)?;
    let model = Arc::new(model);
    check_physics(robot, &model)?;
    Ok(model)
}

/// See [`compile`].
pub fn check(robot: &Robot, model: &Model) -> Result<(), ModelError> {
    let fail = |message: String| ModelError::Layout {
        robot: robot.name.clone(),
        origin: robot.source.origin.clone(),
        message,
    };
    let torso = robot.torso();
    let body = model.body_id(torso).map_err(|_| {
        fail(format!(
            "the model has no body named {torso:?} (mjcf.torso)"
        ))
    })?;
    let free =
        (0..model.njnt()).any(|j| model.joint_body(j) == body && model.joint_type(j) == FREE_JOINT);
    if model.body_parent(body) != 0 || !free {
        return Err(fail(format!(
            "body {torso:?} is not free-floating: it must be a child of the worldbody with a <freejoint/>"
        )));
    }

    let steps = CONTROL_PERIOD_S / model.timestep_s();
    if (steps - steps.round()).abs() > 1e-9 * steps.max(1.0) {
        return Err(fail(format!(
            "time step {} s is not a whole fraction of the {CONTROL_PERIOD_S} s control period",
            model.timestep_s()
        )));
    }
    let mut in_genome = vec![false; model.nu()];
    for unit in robot.control_units() {
        let actuators = match &unit {
            ControlUnit::Pair { left, right, .. } => vec![left.as_str(), right.as_str()],
            ControlUnit::Midline { joint, .. } => vec![joint.as_str()],
        };
        for name in actuators {
            let a = model
                .actuator_id(name)
                .map_err(|_| fail(format!("the model has no actuator named {name:?}")))?;
            in_genome[a] = true;
            check_servo(model, name, a).map_err(fail)?;
        }
    }
    if let Some(a) = in_genome.iter().position(|used| !used) {
        return Err(fail(format!(
            "actuator {:?} is in neither mjcf.pairs nor mjcf.midline",
            model.actuator_name(a)
        )));
    }
    Ok(())
}

/// That actuator `a` (named `name`) is a position servo on a hinge or slide joint, with
/// joint range and control range limited and symmetric about 0; else why not.
fn check_servo(model: &Model, name: &str, a: usize) -> Result<(), String> {
    if model.actuator_position_gain(a).is_none() {
        return Err(format!(
            "actuator {name:?} is not a position servo on a joint (MJCF <position joint=… kp=…/>)"
        ));
    }
    let j = model.actuator_joint(a);
    let kind = model.joint_type(j);
    if kind != HINGE_JOINT && kind != SLIDE_JOINT {
        return Err(format!(
            "actuator {name:?} drives joint {:?}, which is neither a hinge nor a slide",
            model.joint_name(j)
        ));
    }
    let [lo, hi] = model.joint_range(j);
    if !model.joint_limited(j) || hi <= 0.0 || (lo + hi).abs() > 1e-9 * hi {
        return Err(format!(
            "joint {:?} of actuator {name:?} has range [{lo}, {hi}]{}: joint ranges must be limited and symmetric about the standing pose 0",
            model.joint_name(j),
            if model.joint_limited(j) {
                ""
            } else {
                " (not limited)"
            }
        ));
    }
    let [clo, chi] = model.actuator_ctrl_range(a);
    if !model.actuator_ctrl_limited(a) || chi <= 0.0 || (clo + chi).abs() > 1e-9 * chi {
        return Err(format!(
            "actuator {name:?} has ctrlrange [{clo}, {chi}]{}: the genome's set points span a ctrlrange symmetric about 0",
            if model.actuator_ctrl_limited(a) {
                ""
            } else {
                " (not ctrllimited)"
            }
        ));
    }
    Ok(())
}

/// The file a robot's messages name: its MJCF file, or its description.
fn file_of(robot: &Robot) -> String {
    match &robot.body {
        Body::Mjcf(m) => m.file.clone(),
        Body::Legged(_) => robot.source.origin.clone(),
    }
}

/// The checks every robot must pass (docs/experiment.md, "Robots"), in order (each assumes
/// the ones before): finite values, gravity along −z, a plausible time step, a floor under
/// the torso the robot can touch, and a 10 s stand on the neutral gait. Runs after
/// [`check`] (which found the torso).
pub(crate) fn check_physics(robot: &Robot, model: &Arc<Model>) -> Result<(), ModelError> {
    let fail = |check: &'static str, message: String| ModelError::Physics {
        file: file_of(robot),
        check,
        message,
    };
    if let Some((field, i)) = model.first_non_finite() {
        return Err(fail(
            "finite values",
            format!("{field}[{i}] is NaN or infinite"),
        ));
    }
    let g = model.gravity();
    let magnitude = -g[2];
    if g[0] != 0.0 || g[1] != 0.0 || !(GRAVITY_RANGE.0..=GRAVITY_RANGE.1).contains(&magnitude) {
        return Err(fail(
            "gravity",
            format!(
                "gravity {} {} {} m/s² is not along −z with a magnitude in [{}, {}] (e.g. <option gravity=\"0 0 -9.81\"/>)",
                g[0], g[1], g[2], GRAVITY_RANGE.0, GRAVITY_RANGE.1
            ),
        ));
    }
    let dt = model.timestep_s();
    if !(TIMESTEP_RANGE_S.0..=TIMESTEP_RANGE_S.1).contains(&dt) {
        return Err(fail(
            "time step",
            format!(
                "{dt} s is outside [{}, {}] s",
                TIMESTEP_RANGE_S.0, TIMESTEP_RANGE_S.1
            ),
        ));
    }
    let torso = model
        .body_id(robot.torso())
        .map_err(|e| fail("floor", e.to_string()))?;
    let floor_z = floor_height(model, model.body_pos(torso)[2]).ok_or_else(|| {
        fail(
            "floor",
            format!(
                "no floor under the torso {:?}: the worldbody needs a horizontal <geom type=\"plane\"/> below it that the robot's geoms collide with",
                robot.torso()
            ),
        )
    })?;
    stands(model, torso, floor_z).map_err(|why| {
        fail(
            "standing",
            format!("with all set points 0 the robot does not stand for {STAND_S} s: {why}"),
        )
    })
}

/// The height of the highest horizontal world plane below `torso_z` that some geom of a
/// body collides with, if there is one.
fn floor_height(model: &Model, torso_z: f64) -> Option<f64> {
    (0..model.ngeom())
        .filter(|&p| model.geom_body(p) == 0 && model.geom_is_plane(p))
        .filter(|&p| {
            // The plane's normal (its frame's z axis; MuJoCo's quaternions are unit) points up.
            let [_, x, y, _] = model.geom_quat(p);
            1.0 - 2.0 * (x * x + y * y) > 0.99
        })
        .filter(|&p| model.geom_pos(p)[2] < torso_z)
        .filter(|&p| {
            (0..model.ngeom()).any(|g| model.geom_body(g) != 0 && model.geoms_can_collide(p, g))
        })
        .map(|p| model.geom_pos(p)[2])
        .reduce(f64::max)
}

/// Runs the neutral gait (every control 0: the middle of each symmetric ctrlrange) for
/// [`STAND_S`] on a fresh simulation; says why the robot did not stand.
fn stands(model: &Arc<Model>, torso: usize, floor_z: f64) -> Result<(), String> {
    let mut sim = Simulation::new(model.clone()).map_err(|e| e.to_string())?;
    let second = (1.0 / model.timestep_s()).round() as u32;
    let seconds = STAND_S as u32;
    sim.ctrl_mut().fill(0.0);
    sim.step(second * (seconds - 1))
        .map_err(|e| e.to_string())?;
    let before = sim.body_position(torso);
    sim.step(second).map_err(|e| e.to_string())?;
    let after = sim.body_position(torso);
    if sim.unstable() || !sim.state_is_finite() {
        return Err("MuJoCo found the simulation unstable (bad accelerations, or contact or constraint buffers full)".into());
    }
    if after[2] <= floor_z {
        return Err(format!(
            "the torso ends at {:.3} m, not above the floor at {floor_z} m",
            after[2]
        ));
    }
    let q = sim.body_quaternion(torso);
    let up_z = 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]);
    let tilt_deg = up_z.clamp(-1.0, 1.0).acos().to_degrees();
    if tilt_deg > STAND_TILT_DEG {
        return Err(format!(
            "the torso ends {tilt_deg:.0}° from upright (at most {STAND_TILT_DEG}°)"
        ));
    }
    let moved: f64 = (0..3)
        .map(|i| (after[i] - before[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    if moved > STAND_SETTLED_M {
        return Err(format!(
            "the torso still moves {moved:.3} m in the last second (at most {STAND_SETTLED_M} m)"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::morphology::ROBOT_NAMES;

    #[test]
    fn the_built_in_robots_pass_their_own_checks() {
        for name in ROBOT_NAMES {
            compile(&crate::morphology::robot(name).unwrap()).unwrap();
        }
    }
}
