//! Robot description files: every bad description is refused with one line that names
//! the file and the field, and the two examples under `robots/examples/` (a legged
//! robot and a model of one's own MJCF) load, compile and pass their checks.
//!
//! The bad files are the examples with one thing broken, written to a temporary folder;
//! `cargo test --release --test it robot_descriptions:: -- --nocapture` prints each file with
//! its message.

use std::path::Path;

use gaitmap::morphology::{Body, load};
use gaitmap::run::compile_robot;

const CRAB: &str = include_str!("../../robots/examples/crab.toml");
const LIZARD: &str = include_str!("../../robots/examples/lizard-mjcf.toml");
const LIZARD_XML: &str = include_str!("../../robots/examples/lizard.xml");

/// `text` with the first `from` replaced by `to` (which must be there).
fn edit(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{from:?} not in the example");
    text.replacen(from, to, 1)
}

/// The error of loading and compiling `text` written as `dir/name`, with the folder
/// taken out of the message.
fn error_of(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let reference = path.to_str().unwrap();
    let message = match compile_robot(reference) {
        Ok(_) => panic!("{name} was accepted"),
        Err(e) => e.to_string(),
    };
    message.replace(&format!("{}/", dir.display()), "")
}

#[test]
fn every_bad_description_gets_one_line_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let crab_without_legs = &CRAB[..CRAB.find("[[legs]]").unwrap()];
    let front_knee_links = "links = [{ vector_m = [0, 0.03, -0.08], mass_kg = 0.03 }]";
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "misspelt-key.toml",
            edit(CRAB, "length_m = 0.3", "lenght_m = 0.3"),
            "misspelt-key.toml:22:1: [[segments]] lenght_m: unknown field `lenght_m`",
        ),
        (
            "unknown-key.toml",
            edit(CRAB, "friction = 0.5", "friction = 0.5\ncolour = \"red\""),
            "unknown field `colour`",
        ),
        (
            "missing-key.toml",
            edit(CRAB, "armature = 0.005\n", ""),
            "missing-key.toml:14:1: [servos.micro]: missing field `armature`",
        ),
        (
            "wrong-type.toml",
            edit(CRAB, "friction = 0.5", "friction = \"high\""),
            "wrong-type.toml:8:12: friction: invalid type: string \"high\", expected f64",
        ),
        (
            "not-toml.toml",
            "name = crab\n[[legs".to_string(),
            "not-toml.toml:2:7: [[legs: unclosed array table",
        ),
        (
            "bad-name.toml",
            edit(CRAB, "name = \"crab\"", "name = \"my crab\""),
            "bad-name.toml: name: \"my crab\" is not a name",
        ),
        (
            "negative-length.toml",
            edit(CRAB, "length_m = 0.3", "length_m = -0.3"),
            "negative-length.toml: segments[0].length_m: -0.3 m is outside the plausible range [0.001, 10] m",
        ),
        (
            "zero-mass.toml",
            edit(CRAB, "mass_kg = 0.05", "mass_kg = 0"),
            "zero-mass.toml: legs[0].joints[0].links[0].mass_kg: 0 kg is outside the plausible range [0.001, 100] kg",
        ),
        (
            "zero-link.toml",
            edit(CRAB, "vector_m = [0, 0.18, 0]", "vector_m = [0, 0, 0]"),
            "zero-link.toml: legs[0].joints[0].links[0].vector_m: a link needs a positive, finite length",
        ),
        (
            "asymmetric-range.toml",
            edit(CRAB, "range_rad = [-0.7, 0.7]", "range_rad = [-0.7, 0.9]"),
            "asymmetric-range.toml: legs[0].joints[0].range_rad: asymmetric range [-0.7, 0.9]",
        ),
        (
            "empty-range.toml",
            edit(CRAB, "range_rad = [-0.5, 0.5]", "range_rad = [0.5, -0.5]"),
            "empty-range.toml: legs[0].joints[1].range_rad: empty range [0.5, -0.5]",
        ),
        (
            "no-legs.toml",
            crab_without_legs.to_string(),
            "no-legs.toml: legs: a robot needs at least one leg pair",
        ),
        (
            "no-segments.toml",
            edit(
                CRAB,
                "[[segments]]\nlength_m = 0.3\nwidth_m = 0.2\nheight_m = 0.04\nmass_kg = 0.6\n",
                "",
            ),
            "no-segments.toml: segments: a robot needs at least one trunk segment",
        ),
        (
            "timestep.toml",
            edit(CRAB, "timestep_s = 0.0078125", "timestep_s = 0.007"),
            "timestep.toml: timestep_s: 0.007 s is not a whole fraction of the 1 s control period",
        ),
        (
            "unknown-servo.toml",
            edit(CRAB, "servo = \"micro\"", "servo = \"mikro\""),
            "unknown-servo.toml: legs[0].joints[0].servo: unknown servo \"mikro\" (the [servos] tables define: micro)",
        ),
        (
            "weak-servo.toml",
            edit(CRAB, "kp = 25.0", "kp = -25.0"),
            "weak-servo.toml: servos.micro.kp: -25 N·m/rad is outside the plausible range [0.01, 10000] N·m/rad",
        ),
        (
            "off-segment.toml",
            edit(CRAB, "x_m = 0.1", "x_m = 0.4"),
            "off-segment.toml: legs[0].x_m: 0.4 m is off segment 0 (within ±0.15 m of its centre)",
        ),
        (
            "no-such-segment.toml",
            edit(CRAB, "segment = 0", "segment = 3"),
            "no-such-segment.toml: legs[0].segment: no segment 3 (the robot has 1, from 0)",
        ),
        (
            "spine-count.toml",
            edit(
                CRAB,
                "[[legs]]",
                "[[spine]]\naxis = [0, 0, 1]\nrange_rad = [-0.5, 0.5]\nservo = \"micro\"\ngap_m = 0.03\n\n[[legs]]",
            ),
            "spine-count.toml: spine: 1 spine joints for 1 segments",
        ),
        (
            "two-fronts.toml",
            edit(CRAB, "name = \"rear\"", "name = \"front\""),
            "two-fronts.toml: legs[1].name: \"front\" names two leg pairs",
        ),
        (
            "zero-axis.toml",
            edit(CRAB, "axis = [0, 0, 1]", "axis = [0, 0, 0]"),
            "zero-axis.toml: legs[0].joints[0].axis: [0, 0, 0] is not a direction",
        ),
        (
            "last-joint-without-links.toml",
            edit(CRAB, front_knee_links, ""),
            "last-joint-without-links.toml: legs[0].joints[1].links: the last joint of a leg must move at least one link",
        ),
    ];
    for (name, text, expected) in &cases {
        let message = error_of(dir.path(), name, text);
        println!("{name}: {message}");
        assert_eq!(message.lines().count(), 1, "{name}: {message}");
        assert!(message.contains(name), "{name}: names the file: {message}");
        assert!(
            message.contains(expected),
            "{name}: {message:?} does not contain {expected:?}"
        );
    }
}

#[test]
fn every_bad_own_mjcf_gets_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let with_xml = |xml: String| {
        std::fs::write(dir.path().join("lizard.xml"), xml).unwrap();
    };
    let tail_actuator = r#"<position name="tail" joint="tail" ctrlrange="-0.7 0.7"/>"#;
    let cases: Vec<(&str, String, String, &str)> = vec![
        (
            "no-torso.toml",
            edit(LIZARD, "torso = \"base\"", "torso = \"body\""),
            LIZARD_XML.to_string(),
            "the model has no body named \"body\" (mjcf.torso)",
        ),
        (
            "fixed-torso.toml",
            edit(LIZARD, "torso = \"base\"", "torso = \"tail\""),
            LIZARD_XML.to_string(),
            "body \"tail\" is not free-floating",
        ),
        (
            "no-such-actuator.toml",
            edit(LIZARD, "midline = [\"tail\"]", "midline = [\"tial\"]"),
            LIZARD_XML.to_string(),
            "the model has no actuator named \"tial\"",
        ),
        (
            "motor.toml",
            LIZARD.to_string(),
            edit(
                LIZARD_XML,
                tail_actuator,
                r#"<motor name="tail" joint="tail" ctrlrange="-0.7 0.7" ctrllimited="true"/>"#,
            ),
            "actuator \"tail\" is not a position servo on a joint",
        ),
        (
            "asymmetric-joint.toml",
            LIZARD.to_string(),
            edit(
                LIZARD_XML,
                r#"<joint name="tail" axis="0 0 1" range="-0.7 0.7"/>"#,
                r#"<joint name="tail" axis="0 0 1" range="-0.7 0.2"/>"#,
            ),
            "joint \"tail\" of actuator \"tail\" has range [-0.7, 0.2]",
        ),
        (
            "asymmetric-ctrl.toml",
            LIZARD.to_string(),
            edit(
                LIZARD_XML,
                tail_actuator,
                r#"<position name="tail" joint="tail" ctrlrange="-0.7 0.3"/>"#,
            ),
            "actuator \"tail\" has ctrlrange [-0.7, 0.3]",
        ),
        (
            "left-out.toml",
            edit(LIZARD, "midline = [\"tail\"]", ""),
            LIZARD_XML.to_string(),
            "actuator \"tail\" is in neither mjcf.pairs nor mjcf.midline",
        ),
        (
            "twice.toml",
            edit(
                LIZARD,
                "midline = [\"tail\"]",
                "midline = [\"tail\", \"fl_hip\"]",
            ),
            LIZARD_XML.to_string(),
            "twice.toml: mjcf.midline[1]: actuator \"fl_hip\" is listed twice",
        ),
        (
            "mjcf-and-legs.toml",
            edit(LIZARD, "[mjcf]", "friction = 0.4\n\n[mjcf]"),
            LIZARD_XML.to_string(),
            "mjcf-and-legs.toml: friction: not used with [mjcf]",
        ),
        (
            "timestep.toml",
            LIZARD.to_string(),
            edit(LIZARD_XML, r#"timestep="0.005""#, r#"timestep="0.003""#),
            "time step 0.003 s is not a whole fraction of the 1 s control period",
        ),
        (
            "missing-xml.toml",
            edit(LIZARD, "file = \"lizard.xml\"", "file = \"gecko.xml\""),
            LIZARD_XML.to_string(),
            "missing-xml.toml: mjcf.file: cannot read gecko.xml",
        ),
    ];
    for (name, text, xml, expected) in &cases {
        with_xml(xml.clone());
        let message = error_of(dir.path(), name, text);
        println!("{name}: {message}");
        assert_eq!(message.lines().count(), 1, "{name}: {message}");
        assert!(
            message.contains(expected),
            "{name}: {message:?} does not contain {expected:?}"
        );
    }
}

#[test]
fn the_examples_load_and_compile() {
    let (crab, model) = compile_robot("robots/examples/crab.toml").unwrap();
    assert_eq!(crab.name, "crab");
    assert_eq!(crab.genome_len(), 20);
    assert_eq!(model.nu(), 8);
    let (lizard, model) = compile_robot("robots/examples/lizard-mjcf.toml").unwrap();
    assert_eq!(lizard.name, "lizard");
    assert!(matches!(lizard.body, Body::Mjcf(_)));
    assert_eq!(lizard.genome_len(), 4 * 5 + 4);
    assert_eq!(model.nu(), 9);
    assert_eq!(lizard.source.mjcf.as_deref(), Some(LIZARD_XML));
    // A file holding a built-in description is that robot, with its seeds.
    let dir = tempfile::tempdir().unwrap();
    let copy = dir.path().join("robot3.toml");
    std::fs::write(&copy, include_str!("../../robots/robot3.toml")).unwrap();
    let r = load(copy.to_str().unwrap()).unwrap();
    assert_eq!(r.seed_key(), "robot3");
    assert_eq!(crab.seed_key(), format!("crab@{}", crab.source.hash));
}
