//! A robot compiled into a MuJoCo model, checked against what the controller and the
//! evaluation assume of it: every actuator of the genome is a position servo on a joint
//! whose range is symmetric about the standing pose 0, every actuator of the model is in
//! the genome, and the torso is a free-floating body of the given name. For the legged
//! descriptions of [`crate::morphology`] this holds by construction and the checks are
//! cheap; for a model of one's own MJCF this is where a wrong layout is caught, when
//! the robot is loaded. This module does not simulate.

use std::sync::Arc;

use crate::morphology::description::CONTROL_PERIOD_S;
use crate::morphology::{Body, ControlUnit, Robot, to_mjcf};
use crate::sim::{Model, SimError};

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
}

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
    Ok(Arc::new(model))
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
            if model.actuator_position_gain(a).is_none() {
                return Err(fail(format!(
                    "actuator {name:?} is not a position servo on a joint (MJCF <position joint=… kp=…/>)"
                )));
            }
            let j = model.actuator_joint(a);
            let kind = model.joint_type(j);
            if kind != HINGE_JOINT && kind != SLIDE_JOINT {
                return Err(fail(format!(
                    "actuator {name:?} drives joint {:?}, which is neither a hinge nor a slide",
                    model.joint_name(j)
                )));
            }
            let [lo, hi] = model.joint_range(j);
            if !model.joint_limited(j) || hi <= 0.0 || (lo + hi).abs() > 1e-9 * hi {
                return Err(fail(format!(
                    "joint {:?} of actuator {name:?} has range [{lo}, {hi}]{}: joint ranges must be limited and symmetric about the standing pose 0",
                    model.joint_name(j),
                    if model.joint_limited(j) {
                        ""
                    } else {
                        " (not limited)"
                    }
                )));
            }
            let [clo, chi] = model.actuator_ctrl_range(a);
            if !model.actuator_ctrl_limited(a) || chi <= 0.0 || (clo + chi).abs() > 1e-9 * chi {
                return Err(fail(format!(
                    "actuator {name:?} has ctrlrange [{clo}, {chi}]{}: the genome's set points span a ctrlrange symmetric about 0",
                    if model.actuator_ctrl_limited(a) {
                        ""
                    } else {
                        " (not ctrllimited)"
                    }
                )));
            }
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
