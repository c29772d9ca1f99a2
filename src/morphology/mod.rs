//! Robot morphologies (SPEC §1): a plain Rust description of a legged robot — body
//! segments, spine joints, legs with their joints and links, servos — and its translation
//! into MJCF. The four robots of the paper are in [`robots`].
//!
//! Conventions: x forward, y left, z up; legs come in left/right mirror pairs; all joints at
//! 0 is the standing pose (legs straight down); joint ranges are symmetric about 0.
//! This module does not simulate anything; `sim` compiles what it writes.

mod mjcf;
pub mod robots;

pub use mjcf::to_mjcf;
pub use robots::{ROBOT_NAMES, robot};

/// Rotation axis of a joint in its parent body's frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// About y: swings a leg fore and aft, or pitches a spine.
    Pitch,
    /// About x: lifts a leg sideways (abduction).
    Roll,
    /// About z: bends a spine sideways.
    Yaw,
}

impl Axis {
    pub fn vector(self) -> [f64; 3] {
        match self {
            Axis::Pitch => [0.0, 1.0, 0.0],
            Axis::Roll => [1.0, 0.0, 0.0],
            Axis::Yaw => [0.0, 0.0, 1.0],
        }
    }
}

/// A rigid body segment of the trunk, front to rear.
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
    pub axis: Axis,
    pub range_rad: f64,
    /// Gap between the two segments, where the servo sits.
    pub gap_m: f64,
}

/// One joint of a leg and the link (a capsule) that hangs below it; a joint with
/// `link_m == 0` shares its body with the next joint (e.g. hip-lift before hip-swing).
#[derive(Debug, Clone, PartialEq)]
pub struct LegJoint {
    /// Short name: `hip`, `lift`, `knee`.
    pub name: &'static str,
    pub axis: Axis,
    pub range_rad: f64,
    pub link_m: f64,
    pub link_mass_kg: f64,
}

/// A left/right pair of legs attached to one trunk segment.
#[derive(Debug, Clone, PartialEq)]
pub struct LegPair {
    /// `front`, `middle`, `rear`.
    pub name: &'static str,
    pub segment: usize,
    /// Attachment along the segment, from its centre (positive forward).
    pub x_m: f64,
    /// Outward tilt of the legs in the standing pose (a wider, steadier stance), rad.
    pub splay_rad: f64,
    pub joints: Vec<LegJoint>,
}

/// The hobby-servo model shared by every joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Servo {
    /// Position gain, N·m/rad.
    pub kp: f64,
    /// Stall torque, N·m: the actuator's force range.
    pub stall_torque_nm: f64,
    /// Joint damping, N·m·s/rad.
    pub damping: f64,
    /// Reflected rotor inertia, kg·m².
    pub armature: f64,
}

/// The whole robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub name: &'static str,
    pub segments: Vec<Segment>,
    /// `segments.len() - 1` joints.
    pub spine: Vec<SpineJoint>,
    pub legs: Vec<LegPair>,
    pub servo: Servo,
    pub leg_radius_m: f64,
    pub friction: f64,
    /// Contact softness, MuJoCo's `solref` (time constant s, damping ratio).
    pub contact_solref: [f64; 2],
    pub timestep_s: f64,
}

/// Left or right member of a symmetric pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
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
}

/// A unit of the symmetric genome encoding (SPEC §2): either a left/right joint pair that
/// shares d, v0, v1 and differs in phase, or a midline joint.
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
    /// Name of a leg joint as it appears in the MJCF (joint and actuator alike).
    pub fn leg_joint_name(leg: &LegPair, side: Side, joint: &LegJoint) -> String {
        format!("{}_{}_{}", leg.name, side.name(), joint.name)
    }

    pub fn spine_joint_name(index: usize) -> String {
        format!("spine{index}")
    }

    pub fn leg_count(&self) -> usize {
        2 * self.legs.len()
    }

    pub fn joint_count(&self) -> usize {
        self.spine.len() + self.legs.iter().map(|l| 2 * l.joints.len()).sum::<usize>()
    }

    /// The controller's units in genome order: leg pairs front to rear (each leg's joints
    /// from the hip down), then the spine joints front to rear.
    pub fn control_units(&self) -> Vec<ControlUnit> {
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

    /// Genome length k (SPEC §2): 5 genes per pair, 4 per midline joint.
    pub fn genome_len(&self) -> usize {
        self.control_units().iter().map(ControlUnit::genes).sum()
    }

    /// Total mass of segments and links.
    pub fn mass_kg(&self) -> f64 {
        let trunk: f64 = self.segments.iter().map(|s| s.mass_kg).sum();
        let legs: f64 = self
            .legs
            .iter()
            .flat_map(|l| &l.joints)
            .map(|j| 2.0 * j.link_mass_kg)
            .sum();
        trunk + legs
    }

    /// Height of the torso origin over the ground in the standing pose: the longest leg's
    /// vertical reach plus the foot's radius.
    pub fn standing_height_m(&self) -> f64 {
        self.legs
            .iter()
            .map(|l| l.splay_rad.cos() * l.joints.iter().map(|j| j.link_m).sum::<f64>())
            .fold(0.0, f64::max)
            + self.leg_radius_m
    }
}
