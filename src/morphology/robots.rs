//! The paper's four morphologies (docs/experiment.md, "Robots"), our own design, as the description
//! files `robots/robot2.toml` … `robot5.toml` embedded in the binary: robot2 (4 legs, 6
//! joints), robot3 (4 legs, 9 joints, one spine joint), robot4 (4 legs, 10 joints,
//! three-joint front legs), robot5 (6 legs, 14 joints, two spine joints).
//!
//! All four share one design family, a sprawled posture as in many hexapods
//! and insects: a long, low trunk; legs that reach out sideways (the femur) and then down
//! to the ground (the tibia); a hip that swings each leg fore and aft about the vertical
//! axis, and a knee across the leg at the femur's end that raises the foot. Why these
//! numbers (measured with `gaitmap probe` and `scripts/robot-reach`):
//!
//! - **Reach, calibrated on the paper's robot3.** At the fixed 1 s period a gait makes one
//!   stride per second, so speed and turn rate are stride length and turn per stride.
//!   Long femurs (0.32 m) swinging ±0.6 rad give strides of up to about 0.35 m, and hips
//!   close to the trunk's middle (±0.08 m) make the feet sweep nearly around the centre,
//!   which is what turning on the spot needs. The hip range sets how far one mutation
//!   moves a gait: at ±0.9 rad (the design before) one all-hard mutation at σ 0.05 moved
//!   b_F by 0.28 of a 5 × 5 cell, σ 0.05 roamed half the map and σ 0.2 filled it as fast
//!   as σ 0.8; at ±0.6 rad the step is 0.12 of a cell (0.23 with the short tibia below)
//!   and σ 0.05 stays near the initial population's cells, as the paper's robot3 did
//!   (`gaitmap probe`'s noise and step lines; docs/robots.md, "Calibrating a robot on the
//!   paper's boxes"). robot3's knees turn ±0.3 rad (robot4's and robot5's ±0.6): with them robot3's
//!   coverage rises with σ at every step of the paper's sweep and 23 of its 30 boxes hold
//!   our medians (20 with ±0.6 rad knees). By operator, all-soft covers less at σ 0.05–0.2
//!   and some-hard more at σ 0.1–0.2; all-hard covers as before. robot5's hips swing
//!   ±0.5 rad and its two spine joints ±0.25 (robot3's one ±0.5): with ±0.6 rad hips and a
//!   ±0.5 rad spine its elites ran at up to 0.60 m/s and its σ 0.4 filled 15 of the 25
//!   cells of the 5 × 5 map, where robot3's regime asks for at most half; with ±0.5 rad
//!   hips and the ±0.5 rad spine its probe still reached 0.63 m/s and σ 0.4 still filled
//!   15 cells in 2 of 3 runs, and halving the spine's range brought it to 0.44 m/s.
//!   robot2's hips swing ±0.45 rad and its knees ±0.3, so that it covers less and is more
//!   precise than the others, as the paper's robot2 is (docs/robots.md, "The robots in
//!   the experiment itself").
//! - **No tipping over.** The front legs point 0.35 rad forward of sideways and the rear
//!   legs as far back, so that even at the ends of their swing no foot comes near the
//!   midline and the front feet stay ahead of the rear ones: the support never collapses
//!   to a line across or along the trunk. The trunk is long (0.6 m), so a nose-down or
//!   tail-down lurch ends on its end, not over it. robot4's hip lift acts on the long
//!   femur like a lever that can lift the trunk off its feet; its range is kept small
//!   (±0.1 rad, the foot moves ±3 cm).
//! - **Fitness.** The tibia is short (0.06 m), so the hips (the torso's origin, the
//!   reference point of docs/experiment.md, "Robots") stand 0.072 m high and the height
//!   term 10^(−h̄/0.05) of the penalty is 0.036: it caps the fitness of a perfectly steady
//!   gait at about 7 and puts the steady small-σ maps near the paper's precision of ≈ 5
//!   (at 0.12 m, the design before, the term was 0.004 and σ 0.05 maps reached ≈ 6.7 after
//!   3 000 evaluations).

use super::Robot;
use super::description::{Source, from_text};

/// Names accepted by [`robot`], in the paper's order.
pub const ROBOT_NAMES: [&str; 4] = ["robot2", "robot3", "robot4", "robot5"];

/// The built-in descriptions, as `robots/` holds them.
const DESCRIPTIONS: [(&str, &str); 4] = [
    ("robot2", include_str!("../../robots/robot2.toml")),
    ("robot3", include_str!("../../robots/robot3.toml")),
    ("robot4", include_str!("../../robots/robot4.toml")),
    ("robot5", include_str!("../../robots/robot5.toml")),
];

/// The origin recorded for a built-in robot's [`Source`].
pub(crate) const BUILT_IN: &str = "built-in";

/// The text of the built-in description called `name`.
pub(crate) fn builtin_description(name: &str) -> Option<&'static str> {
    DESCRIPTIONS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
}

/// The content hash of the built-in description called `name`.
pub(crate) fn builtin_hash(name: &str) -> Option<String> {
    builtin_description(name).map(|text| Source::new(BUILT_IN, text, None).hash)
}

/// The built-in robot called `name`, or `None` for an unknown name.
pub fn robot(name: &str) -> Option<Robot> {
    let text = builtin_description(name)?;
    Some(from_text(text, BUILT_IN).unwrap_or_else(|e| panic!("built-in {name}: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn structure_matches_the_paper_table() {
        // (legs, joints, genome length) from docs/experiment.md, "Robots" and "Controller
        // and genome".
        let expected = [(4, 6, 15), (4, 9, 24), (4, 10, 25), (6, 14, 38)];
        for (name, (legs, joints, k)) in ROBOT_NAMES.iter().zip(expected) {
            let r = robot(name).unwrap();
            assert_eq!(r.legged().unwrap().leg_count(), legs, "{name} legs");
            assert_eq!(r.joint_count(), joints, "{name} joints");
            assert_eq!(r.genome_len(), k, "{name} genome length");
        }
    }

    #[test]
    fn every_trunk_is_0_6_m_long_and_named_as_its_file() {
        for name in ROBOT_NAMES {
            let r = robot(name).unwrap();
            assert_eq!(r.name, name);
            let l = r.legged().unwrap();
            assert!((l.body_length_m() - 0.6).abs() < 1e-12, "{name}");
        }
    }

    #[test]
    fn the_built_in_descriptions_write_the_checked_in_models() {
        // models/ was written by the Rust design code these files replaced; the same MJCF
        // means the same physics (MuJoCo sees nothing else).
        let checked_in = [
            include_str!("../../models/robot2.xml"),
            include_str!("../../models/robot3.xml"),
            include_str!("../../models/robot4.xml"),
            include_str!("../../models/robot5.xml"),
        ];
        for (name, xml) in ROBOT_NAMES.iter().zip(checked_in) {
            assert_eq!(super::super::to_mjcf(&robot(name).unwrap()), xml, "{name}");
        }
    }

    #[test]
    fn unknown_robot_is_none() {
        assert!(robot("robot6").is_none());
    }
}
