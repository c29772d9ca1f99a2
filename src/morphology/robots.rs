//! The paper's four morphologies (SPEC §1 table), our own design at small-servo scale:
//! robot2 (4 legs, 6 joints), robot3 (4 legs, 9 joints, one spine joint), robot4 (4 legs,
//! 10 joints, three-joint front legs), robot5 (6 legs, 14 joints, two spine joints).

use super::{Axis, LegJoint, LegPair, Robot, Segment, Servo, SpineJoint};

/// Names accepted by [`robot`], in the paper's order.
pub const ROBOT_NAMES: [&str; 4] = ["robot2", "robot3", "robot4", "robot5"];

const UPPER_M: f64 = 0.07;
const LOWER_M: f64 = 0.07;
const LINK_MASS_KG: f64 = 0.07;
const HIP_RANGE_RAD: f64 = 0.5;
const LIFT_RANGE_RAD: f64 = 0.4;
const KNEE_RANGE_RAD: f64 = 0.35;
const SPINE_RANGE_RAD: f64 = 0.5;
const SPLAY_RAD: f64 = 0.45;

fn servo() -> Servo {
    Servo {
        kp: 6.0,
        stall_torque_nm: 1.8,
        damping: 0.35,
        armature: 0.005,
    }
}

fn joint(name: &'static str, axis: Axis, range_rad: f64, link_m: f64) -> LegJoint {
    LegJoint {
        name,
        axis,
        range_rad,
        link_m,
        link_mass_kg: if link_m > 0.0 { LINK_MASS_KG } else { 0.0 },
    }
}

fn hip(link_m: f64) -> LegJoint {
    joint("hip", Axis::Pitch, HIP_RANGE_RAD, link_m)
}

fn knee() -> LegJoint {
    joint("knee", Axis::Pitch, KNEE_RANGE_RAD, LOWER_M)
}

fn lift() -> LegJoint {
    joint("lift", Axis::Roll, LIFT_RANGE_RAD, 0.0)
}

/// Hip and knee, the common two-joint leg.
fn two_joint_leg() -> Vec<LegJoint> {
    vec![hip(UPPER_M), knee()]
}

fn pair(name: &'static str, segment: usize, x_m: f64, joints: Vec<LegJoint>) -> LegPair {
    LegPair {
        name,
        segment,
        x_m,
        splay_rad: SPLAY_RAD,
        joints,
    }
}

fn segment(length_m: f64, mass_kg: f64) -> Segment {
    Segment {
        length_m,
        width_m: 0.14,
        height_m: 0.04,
        mass_kg,
    }
}

fn spine() -> SpineJoint {
    SpineJoint {
        axis: Axis::Yaw,
        range_rad: SPINE_RANGE_RAD,
        gap_m: 0.03,
    }
}

fn base(
    name: &'static str,
    segments: Vec<Segment>,
    spine: Vec<SpineJoint>,
    legs: Vec<LegPair>,
) -> Robot {
    Robot {
        name,
        segments,
        spine,
        legs,
        servo: servo(),
        leg_radius_m: 0.012,
        friction: 0.3,
        contact_solref: [0.02, 1.0],
        timestep_s: 1.0 / 128.0,
    }
}

/// The robot called `name`, or `None` for an unknown name.
pub fn robot(name: &str) -> Option<Robot> {
    let r = match name {
        // Front legs hip + knee, rear legs one long hip-driven link: 3 pairs.
        "robot2" => base(
            "robot2",
            vec![segment(0.34, 0.9)],
            vec![],
            vec![
                pair("front", 0, 0.15, two_joint_leg()),
                pair("rear", 0, -0.15, vec![hip(UPPER_M + LOWER_M)]),
            ],
        ),
        // Front and rear segment joined by one spine joint; hip + knee legs: 4 pairs + 1.
        "robot3" => base(
            "robot3",
            vec![segment(0.15, 0.45), segment(0.15, 0.45)],
            vec![spine()],
            vec![
                pair("front", 0, 0.055, two_joint_leg()),
                pair("rear", 1, -0.055, two_joint_leg()),
            ],
        ),
        // Front legs hip-lift + hip-swing + knee, rear legs hip + knee: 5 pairs.
        "robot4" => base(
            "robot4",
            vec![segment(0.34, 0.9)],
            vec![],
            vec![
                pair("front", 0, 0.15, vec![lift(), hip(UPPER_M), knee()]),
                pair("rear", 0, -0.15, two_joint_leg()),
            ],
        ),
        // Three segments, two spine joints, six hip + knee legs: 6 pairs + 2.
        "robot5" => base(
            "robot5",
            vec![
                segment(0.095, 0.25),
                segment(0.095, 0.25),
                segment(0.095, 0.25),
            ],
            vec![spine(), spine()],
            vec![
                pair("front", 0, 0.0, two_joint_leg()),
                pair("middle", 1, 0.0, two_joint_leg()),
                pair("rear", 2, 0.0, two_joint_leg()),
            ],
        ),
        _ => return None,
    };
    Some(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn structure_matches_the_paper_table() {
        // (legs, joints, genome length) from SPEC §1 and §2.
        let expected = [(4, 6, 15), (4, 9, 24), (4, 10, 25), (6, 14, 38)];
        for (name, (legs, joints, k)) in ROBOT_NAMES.iter().zip(expected) {
            let r = robot(name).unwrap();
            assert_eq!(r.leg_count(), legs, "{name} legs");
            assert_eq!(r.joint_count(), joints, "{name} joints");
            assert_eq!(r.genome_len(), k, "{name} genome length");
        }
    }

    #[test]
    fn scale_is_a_small_servo_robot() {
        for name in ROBOT_NAMES {
            let r = robot(name).unwrap();
            let m = r.mass_kg();
            assert!((0.5..=2.0).contains(&m), "{name} mass {m}");
            let len: f64 = r.segments.iter().map(|s| s.length_m).sum::<f64>()
                + r.spine.iter().map(|s| s.gap_m).sum::<f64>();
            assert!((0.15..=0.35).contains(&len), "{name} body length {len}");
        }
    }

    #[test]
    fn unknown_robot_is_none() {
        assert!(robot("robot6").is_none());
    }
}
