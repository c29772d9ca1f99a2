//! The paper's four morphologies (SPEC §1 table), our own design: robot2 (4 legs, 6
//! joints), robot3 (4 legs, 9 joints, one spine joint), robot4 (4 legs, 10 joints,
//! three-joint front legs), robot5 (6 legs, 14 joints, two spine joints).
//!
//! All four share one design family, [`Design`], a sprawled posture as in many hexapods
//! and insects: a long, low trunk; legs that reach out sideways (the femur) and then down
//! to the ground (the tibia); a hip that swings each leg fore and aft about the vertical
//! axis, and a knee across the leg at the femur's end that raises the foot. Why these
//! numbers (measured with `gaitmap probe` and `scripts/robot-reach`):
//!
//! - **Reach.** At the fixed 1 s period a gait makes one stride per second, so speed and
//!   turn rate are stride length and turn per stride. Long femurs (0.32 m) swinging ±0.9 rad
//!   give strides of about 0.5 m, and hips close to the trunk's middle (±0.08 m) make the
//!   feet sweep nearly around the centre, which is what turning on the spot needs.
//! - **No tipping over.** The front legs point 0.35 rad forward of sideways and the rear
//!   legs as far back, so that even at the ends of their swing (−0.55 … +1.25 rad from
//!   sideways) no foot comes near the midline and the front feet stay ahead of the rear
//!   ones: the support never collapses to a line across or along the trunk. The trunk
//!   is long (0.6 m), so a nose-down or tail-down lurch ends on its end, not over it.
//!   robot4's hip lift acts on the long femur like a lever that can lift the trunk off
//!   its feet; its range is kept small (±0.1 rad, the foot moves ±3 cm).
//! - **Fitness.** The hips (the torso's origin, SPEC's reference point) stand 0.12 m
//!   high, so the height term 10^(−h̄/0.05) of the penalty is 0.004 and steady gaits reach
//!   fitness 5–8.

use nalgebra::{Rotation3, Vector3};

use super::{LegJoint, LegPair, Link, Robot, Segment, Servo, SpineJoint, axis};

/// Names accepted by [`robot`], in the paper's order.
pub const ROBOT_NAMES: [&str; 4] = ["robot2", "robot3", "robot4", "robot5"];

/// A standard hobby servo: 3 N·m stall torque (about 30 kg·cm), 6 rad/s no-load speed
/// (0.17 s per 60°).
pub const HOBBY_SERVO: Servo = Servo {
    kp: 40.0,
    stall_torque_nm: 3.0,
    no_load_speed_rad_s: 6.0,
    armature: 0.01,
};

/// The numbers of the design family, shared by the four robots.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// Trunk length, segments and spine gaps together, m.
    pub body_length_m: f64,
    pub body_width_m: f64,
    pub body_height_m: f64,
    /// Trunk mass, shared by the segments in proportion to their length, kg.
    pub body_mass_kg: f64,
    /// Distance of the front and rear hips from the trunk's centre, m (on robot5 no
    /// less than its front segment needs to hold them).
    pub hip_x_m: f64,
    /// The front legs point forward from the sideways direction by this angle in the
    /// standing pose, the rear legs backward by as much (the middle legs sideways), rad.
    pub leg_angle_rad: f64,
    /// Horizontal reach of the femur, outwards from the hip, m.
    pub femur_m: f64,
    /// Drop of the tibia from the femur's end to the foot, m.
    pub tibia_m: f64,
    /// Outward offset of the foot from the femur's end in the standing pose, m.
    pub tibia_out_m: f64,
    pub femur_mass_kg: f64,
    pub tibia_mass_kg: f64,
    /// Fore–aft hip swing (about the vertical axis), ± rad.
    pub hip_range_rad: f64,
    /// Hip lift of robot4's front legs (roll at the hip), ± rad.
    pub lift_range_rad: f64,
    /// Knee (roll at the femur's end, or at the hip for two-joint legs when
    /// `knee_at_hip`), ± rad.
    pub knee_range_rad: f64,
    /// Two-joint legs lift at the hip instead of bending at the femur's end.
    pub knee_at_hip: bool,
    /// Sideways bend of the spine joints, ± rad.
    pub spine_range_rad: f64,
    pub spine_gap_m: f64,
    /// The servos of the hip swings, the knees, robot4's hip lifts and the spine joints.
    pub hip_servo: Servo,
    pub knee_servo: Servo,
    pub lift_servo: Servo,
    pub spine_servo: Servo,
    pub leg_radius_m: f64,
}

impl Default for Design {
    fn default() -> Self {
        Design {
            body_length_m: 0.6,
            body_width_m: 0.16,
            body_height_m: 0.05,
            body_mass_kg: 1.2,
            hip_x_m: 0.08,
            leg_angle_rad: 0.35,
            femur_m: 0.32,
            tibia_m: 0.11,
            tibia_out_m: 0.04,
            femur_mass_kg: 0.1,
            tibia_mass_kg: 0.05,
            hip_range_rad: 0.9,
            lift_range_rad: 0.1,
            knee_range_rad: 0.6,
            knee_at_hip: false,
            spine_range_rad: 0.5,
            spine_gap_m: 0.03,
            hip_servo: HOBBY_SERVO,
            knee_servo: HOBBY_SERVO,
            // The lift holds robot4's front on the long femur: a stiffer position loop keeps
            // the sag under load (about 1.4 N·m standing) below 1 cm.
            lift_servo: Servo {
                kp: 80.0,
                ..HOBBY_SERVO
            },
            spine_servo: HOBBY_SERVO,
            leg_radius_m: 0.012,
        }
    }
}

impl Design {
    /// Turns a vector of a sideways-pointing left leg so that the leg points forward by
    /// `heading` rad.
    fn turned(heading: f64, v: Vector3<f64>) -> Vector3<f64> {
        Rotation3::from_axis_angle(&Vector3::z_axis(), -heading) * v
    }

    fn femur(&self, heading: f64) -> Link {
        Link {
            vector_m: Self::turned(heading, Vector3::new(0.0, self.femur_m, 0.0)),
            mass_kg: self.femur_mass_kg,
        }
    }

    fn tibia(&self, heading: f64) -> Link {
        Link {
            vector_m: Self::turned(heading, Vector3::new(0.0, self.tibia_out_m, -self.tibia_m)),
            mass_kg: self.tibia_mass_kg,
        }
    }

    /// The hip swing: about the vertical axis.
    fn hip(&self, links: Vec<Link>) -> LegJoint {
        LegJoint {
            name: "hip",
            axis: axis::yaw(),
            range_rad: self.hip_range_rad,
            servo: self.hip_servo.clone(),
            links,
        }
    }

    /// A joint that raises the leg: about the horizontal axis across the leg.
    fn raise(
        name: &'static str,
        heading: f64,
        range_rad: f64,
        servo: &Servo,
        links: Vec<Link>,
    ) -> LegJoint {
        LegJoint {
            name,
            axis: Self::turned(heading, axis::roll()),
            range_rad,
            servo: servo.clone(),
            links,
        }
    }

    /// Hip swing only: a rigid leg (robot2's rear legs).
    fn one_joint_leg(&self, heading: f64) -> Vec<LegJoint> {
        vec![self.hip(vec![self.femur(heading), self.tibia(heading)])]
    }

    /// Hip swing and a knee that raises the foot.
    fn two_joint_leg(&self, heading: f64) -> Vec<LegJoint> {
        let k = self.knee_range_rad;
        if self.knee_at_hip {
            vec![
                self.hip(vec![]),
                Self::raise(
                    "knee",
                    heading,
                    k,
                    &self.knee_servo,
                    vec![self.femur(heading), self.tibia(heading)],
                ),
            ]
        } else {
            vec![
                self.hip(vec![self.femur(heading)]),
                Self::raise(
                    "knee",
                    heading,
                    k,
                    &self.knee_servo,
                    vec![self.tibia(heading)],
                ),
            ]
        }
    }

    /// Hip swing, hip lift and knee (robot4's front legs).
    fn three_joint_leg(&self, heading: f64) -> Vec<LegJoint> {
        vec![
            self.hip(vec![]),
            Self::raise(
                "lift",
                heading,
                self.lift_range_rad,
                &self.lift_servo,
                vec![self.femur(heading)],
            ),
            Self::raise(
                "knee",
                heading,
                self.knee_range_rad,
                &self.knee_servo,
                vec![self.tibia(heading)],
            ),
        ]
    }

    fn spine(&self) -> SpineJoint {
        SpineJoint {
            axis: axis::yaw(),
            range_rad: self.spine_range_rad,
            servo: self.spine_servo.clone(),
            gap_m: self.spine_gap_m,
        }
    }

    /// `n` equal trunk segments with `n − 1` spine joints between them.
    fn segments(&self, n: usize) -> (Vec<Segment>, Vec<SpineJoint>) {
        let gaps = (n - 1) as f64 * self.spine_gap_m;
        let length_m = (self.body_length_m - gaps) / n as f64;
        let segment = Segment {
            length_m,
            width_m: self.body_width_m,
            height_m: self.body_height_m,
            mass_kg: self.body_mass_kg * length_m / (self.body_length_m - gaps),
        };
        (vec![segment; n], vec![self.spine(); n - 1])
    }

    /// A leg pair on segment `segment` of `segments`, at `x_m` along the whole trunk
    /// (from its centre, positive forward).
    fn pair(
        &self,
        name: &'static str,
        segments: &[Segment],
        segment: usize,
        x_m: f64,
        joints: Vec<LegJoint>,
    ) -> LegPair {
        // Centre of the segment along the trunk.
        let front = self.body_length_m / 2.0;
        let before: f64 = segments[..segment]
            .iter()
            .map(|s| s.length_m + self.spine_gap_m)
            .sum();
        let centre = front - before - segments[segment].length_m / 2.0;
        LegPair {
            name,
            segment,
            x_m: x_m - centre,
            joints,
        }
    }

    fn robot(
        &self,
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
            leg_radius_m: self.leg_radius_m,
            friction: 0.3,
            contact_solref: [0.02, 1.0],
            timestep_s: 1.0 / 128.0,
        }
    }

    /// The robot called `name` in this design, or `None` for an unknown name.
    pub fn build(&self, name: &str) -> Option<Robot> {
        let hip_x = self.hip_x_m;
        let (front, rear) = (self.leg_angle_rad, -self.leg_angle_rad);
        let r = match name {
            // Front legs hip + knee, rear legs hip only: 3 pairs.
            "robot2" => {
                let (seg, spine) = self.segments(1);
                let legs = vec![
                    self.pair("front", &seg, 0, hip_x, self.two_joint_leg(front)),
                    self.pair("rear", &seg, 0, -hip_x, self.one_joint_leg(rear)),
                ];
                self.robot("robot2", seg, spine, legs)
            }
            // Front and rear segment joined by one spine joint; hip + knee legs: 4 pairs + 1.
            "robot3" => {
                let (seg, spine) = self.segments(2);
                let legs = vec![
                    self.pair("front", &seg, 0, hip_x, self.two_joint_leg(front)),
                    self.pair("rear", &seg, 1, -hip_x, self.two_joint_leg(rear)),
                ];
                self.robot("robot3", seg, spine, legs)
            }
            // Front legs hip swing + hip lift + knee, rear legs hip + knee: 5 pairs.
            "robot4" => {
                let (seg, spine) = self.segments(1);
                let legs = vec![
                    self.pair("front", &seg, 0, hip_x, self.three_joint_leg(front)),
                    self.pair("rear", &seg, 0, -hip_x, self.two_joint_leg(rear)),
                ];
                self.robot("robot4", seg, spine, legs)
            }
            // Three segments, two spine joints, six hip + knee legs: 6 pairs + 2.
            "robot5" => {
                let (seg, spine) = self.segments(3);
                // The front and rear hips stay on the end segments, 1 cm from their inner ends.
                let hip_x = hip_x.max(seg[0].length_m / 2.0 + self.spine_gap_m + 0.01);
                let legs = vec![
                    self.pair("front", &seg, 0, hip_x, self.two_joint_leg(front)),
                    self.pair("middle", &seg, 1, 0.0, self.two_joint_leg(0.0)),
                    self.pair("rear", &seg, 2, -hip_x, self.two_joint_leg(rear)),
                ];
                self.robot("robot5", seg, spine, legs)
            }
            _ => return None,
        };
        Some(r)
    }
}

/// The robot called `name`, or `None` for an unknown name.
pub fn robot(name: &str) -> Option<Robot> {
    Design::default().build(name)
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
    fn legs_sit_on_their_segments() {
        for name in ROBOT_NAMES {
            let r = robot(name).unwrap();
            for l in &r.legs {
                let s = &r.segments[l.segment];
                assert!(l.x_m.abs() <= s.length_m / 2.0, "{name} {}", l.name);
            }
            assert!((r.body_length_m() - Design::default().body_length_m).abs() < 1e-12);
        }
    }

    #[test]
    fn unknown_robot_is_none() {
        assert!(robot("robot6").is_none());
    }
}
