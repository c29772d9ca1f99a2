//! Robot morphologies (docs/experiment.md, "Robots"): a robot description — trunk segments,
//! spine joints, legs as chains of joints and links, servos, or a MuJoCo model of one's own
//! with the genome layout it needs — read from a TOML file ([`description`]), and its
//! translation into MJCF. The paper's four robots are such files, embedded in the binary
//! ([`robots`]).
//!
//! Conventions: x forward, y left, z up. A leg is described once, as the left member of
//! its pair, in the trunk's frame at the standing pose; the right member is its mirror
//! image through the x–z plane (points y → −y; rotation axes, being axial vectors,
//! (x, y, z) → (−x, y, −z)), so the same set point moves the two legs as mirror images.
//! All joints at 0 is the standing pose; joint ranges are symmetric about 0. The torso is
//! the front segment; see [`Legged::front_segment_centre_x_m`] for its origin.
//! This module does not simulate anything; `sim` compiles what it writes and
//! [`crate::model`] checks a model of one's own.

pub mod description;
mod mjcf;
pub mod robots;

use nalgebra::Vector3;

pub use description::{RobotError, Source, load};
pub use mjcf::to_mjcf;
pub use robots::{ROBOT_NAMES, robot};

/// Rotation axes of joints, in the trunk's frame at the standing pose (left side).
pub mod axis {
    use nalgebra::Vector3;

    /// About y: swings a hanging leg fore and aft, or pitches a spine.
    pub fn pitch() -> Vector3<f64> {
        Vector3::y()
    }
    /// About x: raises or lowers a leg that reaches out sideways (positive: the left foot
    /// goes up).
    pub fn roll() -> Vector3<f64> {
        Vector3::x()
    }
    /// About z: swings a sprawled leg fore and aft (positive: the left foot goes
    /// backwards), or bends a spine sideways.
    pub fn yaw() -> Vector3<f64> {
        Vector3::z()
    }
}

/// Left or right member of a symmetric pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Side {
    Left,
    Right,
}

impl Side {
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }

    /// +1 on the left (positive y), −1 on the right.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    /// A point (or link vector) of the left leg, as this side's leg has it.
    pub(crate) fn point(self, left: Vector3<f64>) -> Vector3<f64> {
        match self {
            Side::Left => left,
            Side::Right => Vector3::new(left.x, -left.y, left.z),
        }
    }

    /// A rotation axis of the left leg, as this side's leg has it: the reflection of an
    /// axial vector, so that equal joint angles give mirror-image poses.
    pub fn axis(self, left: Vector3<f64>) -> Vector3<f64> {
        match self {
            Side::Left => left,
            Side::Right => Vector3::new(-left.x, left.y, -left.z),
        }
    }
}

/// A rigid body segment of the trunk, front to rear, centred on the hips' height.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    pub length_m: f64,
    pub width_m: f64,
    pub height_m: f64,
    pub mass_kg: f64,
}

/// A midline joint between trunk segment `i` and `i + 1`.
#[derive(Debug, Clone, PartialEq)]
pub struct SpineJoint {
    /// Unit rotation axis.
    pub axis: Vector3<f64>,
    pub range_rad: f64,
    pub servo: Servo,
    /// Gap between the two segments, where the servo sits.
    pub gap_m: f64,
}

/// A straight piece of a leg (a capsule of the robot's leg radius).
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// From the start of the piece to its end, left leg, standing pose, m.
    pub vector_m: Vector3<f64>,
    pub mass_kg: f64,
}

/// One joint of a leg and the rigid links it moves, up to the next joint. A joint without
/// links shares its body with the next joint (e.g. a hip lift in front of a hip swing).
#[derive(Debug, Clone, PartialEq)]
pub struct LegJoint {
    /// Short name: `hip`, `lift`, `knee`.
    pub name: String,
    /// Unit rotation axis, left leg, standing pose.
    pub axis: Vector3<f64>,
    pub range_rad: f64,
    pub servo: Servo,
    pub links: Vec<Link>,
}

impl LegJoint {
    /// Where the next joint sits, relative to this one (standing pose, left leg).
    pub fn reach_m(&self) -> Vector3<f64> {
        self.links.iter().map(|l| l.vector_m).sum()
    }
}

/// A left/right pair of legs attached to one trunk segment, at its sides.
#[derive(Debug, Clone, PartialEq)]
pub struct LegPair {
    /// `front`, `middle`, `rear`.
    pub name: String,
    pub segment: usize,
    /// Attachment along the segment, from its centre (positive forward).
    pub x_m: f64,
    pub joints: Vec<LegJoint>,
}

/// A hobby servo: a position loop whose output saturates at the stall torque, and the
/// motor's back-EMF as joint damping, so that the joint turns at most at the no-load speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Servo {
    /// Position gain, N·m/rad.
    pub kp: f64,
    /// Stall torque, N·m: the actuator's force range.
    pub stall_torque_nm: f64,
    /// Speed at which the back-EMF cancels the stall torque, rad/s.
    pub no_load_speed_rad_s: f64,
    /// Reflected rotor inertia, kg·m².
    pub armature: f64,
}

impl Servo {
    /// Joint damping, N·m·s/rad: stall torque / no-load speed (0 for an unlimited speed).
    pub(crate) fn damping(&self) -> f64 {
        if self.no_load_speed_rad_s.is_finite() {
            self.stall_torque_nm / self.no_load_speed_rad_s
        } else {
            0.0
        }
    }
}

/// A robot: its name, its body (described here, or a MuJoCo model of one's own), and the
/// description it was read from.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub name: String,
    pub body: Body,
    /// The description's text and content hash (recorded in `meta.json`).
    pub source: Source,
}

/// What a robot is made of.
#[derive(Debug, Clone, PartialEq)]
pub enum Body {
    /// Segments, spine and legs, written as MJCF by [`to_mjcf`].
    Legged(Legged),
    /// A MuJoCo model of one's own and the genome layout over its actuators.
    Mjcf(OwnMjcf),
}

/// A robot described as trunk segments, spine joints and leg pairs.
#[derive(Debug, Clone, PartialEq)]
pub struct Legged {
    pub segments: Vec<Segment>,
    /// `segments.len() - 1` joints.
    pub spine: Vec<SpineJoint>,
    pub legs: Vec<LegPair>,
    pub leg_radius_m: f64,
    pub friction: f64,
    /// Contact softness, MuJoCo's `solref` (time constant s, damping ratio).
    pub contact_solref: [f64; 2],
    pub timestep_s: f64,
}

/// A robot that already exists as MJCF: the document and which of its actuators form the
/// genome's units. [`crate::model::compile`] checks the two against each other.
#[derive(Debug, Clone, PartialEq)]
pub struct OwnMjcf {
    /// The MJCF document (self-contained: no includes or mesh files).
    pub xml: String,
    /// Where the document was read from (the description's folder joined with
    /// `mjcf.file`), for messages.
    pub file: String,
    /// The free-floating body whose pose the behaviour descriptors follow.
    pub torso: String,
    /// Left/right actuator pairs, then midline actuators, in genome order.
    pub units: Vec<ControlUnit>,
}

/// A unit of the symmetric genome encoding (docs/experiment.md, "Controller and genome"):
/// either a left/right joint pair that shares d, v0, v1 and differs in phase, or a midline
/// joint.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ControlUnit {
    /// Joint names of the left and right member.
    Pair {
        name: String,
        left: String,
        right: String,
    },
    Midline {
        name: String,
        joint: String,
    },
}

impl ControlUnit {
    pub fn genes(&self) -> usize {
        match self {
            ControlUnit::Pair { .. } => 5,
            ControlUnit::Midline { .. } => 4,
        }
    }
}

impl Robot {
    /// The torso's body name in the compiled model.
    pub fn torso(&self) -> &str {
        match &self.body {
            Body::Legged(_) => "torso",
            Body::Mjcf(m) => &m.torso,
        }
    }

    /// The legged description, or None for a model of one's own.
    pub fn legged(&self) -> Option<&Legged> {
        match &self.body {
            Body::Legged(l) => Some(l),
            Body::Mjcf(_) => None,
        }
    }

    pub fn legged_mut(&mut self) -> Option<&mut Legged> {
        match &mut self.body {
            Body::Legged(l) => Some(l),
            Body::Mjcf(_) => None,
        }
    }

    /// Actuated joints: two per pair unit, one per midline unit.
    pub fn joint_count(&self) -> usize {
        self.control_units()
            .iter()
            .map(|u| match u {
                ControlUnit::Pair { .. } => 2,
                ControlUnit::Midline { .. } => 1,
            })
            .sum()
    }

    /// The controller's units in genome order: leg pairs front to rear (each leg's joints
    /// from the hip outwards), then the spine joints front to rear; for a model of one's
    /// own, its pairs then its midline actuators as the description lists them.
    pub(crate) fn control_units(&self) -> Vec<ControlUnit> {
        match &self.body {
            Body::Legged(l) => l.control_units(),
            Body::Mjcf(m) => m.units.clone(),
        }
    }

    /// Genome length k (docs/experiment.md, "Controller and genome"): 5 genes per pair, 4
    /// per midline joint.
    pub fn genome_len(&self) -> usize {
        self.control_units().iter().map(ControlUnit::genes).sum()
    }

    /// What the run's seed is derived from in place of the bare name: the name for the
    /// four built-in descriptions as embedded (their seeds predate content hashes), the
    /// name and the content hash for every other description, so that two versions of a
    /// robot never share seeds.
    pub fn seed_key(&self) -> String {
        seed_key(&self.name, &self.source.hash)
    }
}

/// See [`Robot::seed_key`].
pub fn seed_key(name: &str, hash: &str) -> String {
    if robots::builtin_hash(name).is_some_and(|h| h == hash) {
        name.to_string()
    } else {
        format!("{name}@{hash}")
    }
}

impl Legged {
    /// Name of a leg joint as it appears in the MJCF (joint and actuator alike).
    pub(crate) fn leg_joint_name(leg: &LegPair, side: Side, joint: &LegJoint) -> String {
        format!("{}_{}_{}", leg.name, side.name(), joint.name)
    }

    pub(crate) fn spine_joint_name(index: usize) -> String {
        format!("spine{index}")
    }

    pub fn leg_count(&self) -> usize {
        2 * self.legs.len()
    }

    fn control_units(&self) -> Vec<ControlUnit> {
        let mut units = Vec::new();
        for leg in &self.legs {
            for j in &leg.joints {
                units.push(ControlUnit::Pair {
                    name: format!("{}_{}", leg.name, j.name),
                    left: Self::leg_joint_name(leg, Side::Left, j),
                    right: Self::leg_joint_name(leg, Side::Right, j),
                });
            }
        }
        for i in 0..self.spine.len() {
            let name = Self::spine_joint_name(i);
            units.push(ControlUnit::Midline {
                name: name.clone(),
                joint: name,
            });
        }
        units
    }

    /// Total mass of segments and links.
    pub fn mass_kg(&self) -> f64 {
        let trunk: f64 = self.segments.iter().map(|s| s.mass_kg).sum();
        let legs: f64 = self
            .legs
            .iter()
            .flat_map(|l| &l.joints)
            .flat_map(|j| &j.links)
            .map(|l| 2.0 * l.mass_kg)
            .sum();
        trunk + legs
    }

    /// The lowest point of a leg in the standing pose, relative to its hip, m (≤ 0).
    pub(crate) fn leg_depth_m(leg: &LegPair) -> f64 {
        let mut z = 0.0_f64;
        let mut lowest = 0.0_f64;
        for l in leg.joints.iter().flat_map(|j| &j.links) {
            z += l.vector_m.z;
            lowest = lowest.min(z);
        }
        lowest
    }

    /// Height of the torso origin (the hips' height) over the ground in the standing pose:
    /// the deepest leg's reach plus the foot's radius.
    pub fn standing_height_m(&self) -> f64 {
        -self.legs.iter().map(Self::leg_depth_m).fold(0.0, f64::min) + self.leg_radius_m
    }

    /// Every joint's servo, leg joints (left legs stand for their pair) then spine.
    pub fn servos_mut(&mut self) -> impl Iterator<Item = &mut Servo> {
        let legs = self
            .legs
            .iter_mut()
            .flat_map(|l| l.joints.iter_mut())
            .map(|j| &mut j.servo);
        legs.chain(self.spine.iter_mut().map(|s| &mut s.servo))
    }

    /// The servo that drives the joint (or actuator) called `joint`.
    pub fn servo_of(&self, joint: &str) -> Option<&Servo> {
        for l in &self.legs {
            for j in &l.joints {
                if [Side::Left, Side::Right]
                    .iter()
                    .any(|&side| Self::leg_joint_name(l, side, j) == joint)
                {
                    return Some(&j.servo);
                }
            }
        }
        (0..self.spine.len())
            .find(|&i| Self::spine_joint_name(i) == joint)
            .map(|i| &self.spine[i].servo)
    }

    /// Where the front segment's centre lies in the torso's frame, m. The torso's origin
    /// is the body reference point of docs/experiment.md, "Robots": on a one-segment trunk
    /// its centre; with a spine, the first spine joint's axis, near the middle of the
    /// robot, so that turning on the spot moves the reference point little.
    pub(crate) fn front_segment_centre_x_m(&self) -> f64 {
        match self.spine.first() {
            Some(sp) => self.segments[0].length_m / 2.0 + sp.gap_m / 2.0,
            None => 0.0,
        }
    }

    /// Total length of the trunk, segments and gaps, m.
    pub fn body_length_m(&self) -> f64 {
        self.segments.iter().map(|s| s.length_m).sum::<f64>()
            + self.spine.iter().map(|s| s.gap_m).sum::<f64>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_right_side_is_the_mirror_image_of_the_left() {
        // Rotating a left point about a left axis, then mirroring, equals mirroring both and
        // rotating the mirrored point about the mirrored axis by the same angle.
        use nalgebra::{Rotation3, Unit};
        let p = Vector3::new(0.1, 0.2, -0.05);
        let tilted = Vector3::new(0.3, -0.5, 0.8).normalize();
        for a in [axis::pitch(), axis::roll(), axis::yaw(), tilted] {
            for angle in [-0.7, 0.3, 1.1] {
                let left = Rotation3::from_axis_angle(&Unit::new_normalize(a), angle);
                let right =
                    Rotation3::from_axis_angle(&Unit::new_normalize(Side::Right.axis(a)), angle);
                let mirrored = Side::Right.point(left * p);
                let direct = right * Side::Right.point(p);
                assert!((mirrored - direct).norm() < 1e-12, "{a:?} {angle}");
            }
        }
    }

    #[test]
    fn servo_damping_is_stall_torque_over_no_load_speed() {
        let s = Servo {
            kp: 20.0,
            stall_torque_nm: 3.0,
            no_load_speed_rad_s: 6.0,
            armature: 0.01,
        };
        assert_eq!(s.damping(), 0.5);
        let free = Servo {
            no_load_speed_rad_s: f64::INFINITY,
            ..s
        };
        assert_eq!(free.damping(), 0.0);
    }
}
