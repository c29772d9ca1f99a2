//! Bad input as a hostile but honest user gives it (the first hostile battery): models of
//! one's own that abort MuJoCo or would give normal-looking nonsense, values out of range,
//! damaged files. Each case must end in one line naming the problem and a non-zero exit
//! (never 134, a hang or a half-written file), or, inside a run, in an evaluation marked
//! unstable.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Arc;

const LIZARD_XML: &str = include_str!("../../robots/examples/lizard.xml");
const LIZARD_TOML: &str = include_str!("../../robots/examples/lizard-mjcf.toml");
const CRAB_TOML: &str = include_str!("../../robots/examples/crab.toml");

use crate::common;
use common::{fails_with_one_line, gaitmap};

/// gaitmap under an address-space limit (`ulimit -v`, KiB), as the machine had:
/// a model that asks for tens of GB then fails instead of swapping the machine.
fn gaitmap_limited(kib: u64, args: &[&str]) -> Output {
    Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {kib}; exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_gaitmap"))
        .args(args)
        .output()
        .unwrap()
}

/// A copy of the lizard example in `dir` named `name`, its MJCF edited by `edit`; the
/// path of its description.
fn own_robot(dir: &Path, name: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let xml = dir.join(format!("{name}.xml"));
    std::fs::write(&xml, edit(LIZARD_XML)).unwrap();
    let toml = dir.join(format!("{name}.toml"));
    std::fs::write(
        &toml,
        LIZARD_TOML
            .replace("lizard.xml", &format!("{name}.xml"))
            .replace("name = \"lizard\"", &format!("name = \"{name}\"")),
    )
    .unwrap();
    toml
}

/// A `<size>` that leaves room for too few contacts while four feet stand on the floor:
/// `legacy` on MuJoCo 2.2, which sizes the contact list by `nconmax`; from 3.0 on contacts live in the arena
/// of `memory`, and `nconmax`/`njmax` are legacy sizes it ignores (4 KiB was measured to
/// drop the lizard's contacts on MuJoCo 4.2.0: CONTACTFULL and CNSTRFULL, no error).
fn starved_contacts(legacy: &'static str) -> &'static str {
    if gaitmap::sim::engine::MODERN {
        "memory=\"4K\""
    } else {
        legacy
    }
}

fn with_size(size: &str) -> impl Fn(&str) -> String {
    move |xml: &str| {
        xml.replace(
            "<compiler angle=\"radian\"/>",
            &format!("<compiler angle=\"radian\"/><size {size}/>"),
        )
    }
}

#[test]
fn models_that_made_mujoco_abort_give_one_line_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let empty = own_robot(dir.path(), "empty", |_| String::new());
    let empty = empty.to_str().unwrap();
    let config = dir.path().join("sweep.toml");
    std::fs::write(&config, format!("[sweep]\nrobots = [{empty:?}]\n")).unwrap();
    for args in [
        vec!["models", "--list", "--robot", empty],
        vec!["eval", "--robot", empty, "--random", "1"],
        vec!["sweep", "--dry-run", "--config", config.to_str().unwrap()],
    ] {
        fails_with_one_line(&gaitmap(&args), &["empty.xml", "empty"], &args.join(" "));
    }
    // Tens of GB of keyframes: refused before compiling, with the limit.
    let nkey = own_robot(dir.path(), "nkey", with_size("nkey=\"100000000\""));
    fails_with_one_line(
        &gaitmap_limited(
            4_000_000,
            &["models", "--list", "--robot", nkey.to_str().unwrap()],
        ),
        &["nkey.xml", "nkey", "10000"],
        "nkey",
    );
    // The same count behind a character reference is read as MuJoCo reads it (MuJoCo 2.2
    // threw std::bad_alloc, which the shim caught; 4.2 makes the keyframes one by one for
    // minutes): refused before compiling on both engines.
    let hidden = own_robot(dir.path(), "hidden", with_size("nkey=\"&#49;00000000\""));
    fails_with_one_line(
        &gaitmap_limited(
            4_000_000,
            &["models", "--list", "--robot", hidden.to_str().unwrap()],
        ),
        &["hidden.xml", "nkey", "10000"],
        "nkey behind an entity",
    );
    // MuJoCo's parser errors come over several lines: one line now, naming the file.
    let broken = own_robot(dir.path(), "broken", |x| {
        x.replacen("<worldbody>", "<worldbody><body>", 1)
    });
    fails_with_one_line(
        &gaitmap(&["models", "--list", "--robot", broken.to_str().unwrap()]),
        &["broken.xml", "XML"],
        "malformed",
    );
}

#[test]
fn own_models_that_break_spec_section_1_are_refused_naming_the_check() {
    type Edit = Box<dyn Fn(&str) -> String>;
    let dir = tempfile::tempdir().unwrap();
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "upward",
            Box::new(|x: &str| x.replace("gravity=\"0 0 -9.81\"", "gravity=\"0 0 9.81\"")),
            "gravity",
        ),
        (
            "floorless",
            Box::new(|x: &str| {
                x.lines()
                    .filter(|l| !l.contains("name=\"floor\""))
                    .collect::<Vec<_>>()
                    .join("\n")
            }),
            "floor",
        ),
        (
            "nan",
            Box::new(|x: &str| {
                x.replace(
                    "<body name=\"base\" pos=\"0 0 0.115\">",
                    "<body name=\"base\" pos=\"0 0 nan\">",
                )
            }),
            "finite values",
        ),
        (
            "nangravity",
            Box::new(|x: &str| x.replace("gravity=\"0 0 -9.81\"", "gravity=\"0 0 nan\"")),
            "finite values",
        ),
        (
            "heavy",
            Box::new(|x: &str| x.replace("mass=\"1.0\"", "mass=\"1e30\"")),
            "standing",
        ),
        (
            "fullcontacts",
            Box::new(with_size(starved_contacts("nconmax=\"1\" njmax=\"3\""))),
            "standing",
        ),
        (
            "tinystep",
            Box::new(|x: &str| x.replace("timestep=\"0.005\"", "timestep=\"1e-6\"")),
            "time step",
        ),
        (
            "nostep",
            Box::new(|x: &str| x.replace("timestep=\"0.005\"", "timestep=\"0\"")),
            "time step",
        ),
    ];
    for (name, edit, check) in cases {
        let robot = own_robot(dir.path(), name, edit);
        let robot = robot.to_str().unwrap();
        for args in [
            vec!["models", "--list", "--robot", robot],
            vec!["eval", "--robot", robot, "--random", "1"],
        ] {
            fails_with_one_line(
                &gaitmap(&args),
                &[&format!("{name}.xml"), check],
                &format!("{name}: {}", args.join(" ")),
            );
        }
    }
    // The example itself passes every check.
    let fine = own_robot(dir.path(), "fine", str::to_string);
    let out = gaitmap(&["models", "--list", "--robot", fine.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn full_contact_buffers_make_an_evaluation_unstable() {
    // A model that skips the checks (the safe layer compiles anything): room for two
    // contacts, four feet on the floor. MuJoCo drops contacts (CONTACTFULL) and the torso
    // sinks; the evaluation must say its numbers mean nothing.
    let robot = gaitmap::morphology::load("robots/examples/lizard-mjcf.toml").unwrap();
    let xml = with_size(starved_contacts("nconmax=\"2\""))(LIZARD_XML);
    let model = Arc::new(gaitmap::sim::Model::from_xml("lizard", &xml).unwrap());
    let mut ev = gaitmap::evaluation::Evaluator::new(
        &robot,
        model,
        Default::default(),
        Default::default(),
        Default::default(),
    )
    .unwrap();
    let neutral = gaitmap::controller::neutral_genome(&robot);
    let e = ev.evaluate(&neutral).unwrap();
    assert!(e.unstable, "{e:?}");
    assert_eq!(ev.unstable_evaluations(), 1);
    // With the example's own buffers the same evaluation is stable.
    let model = Arc::new(gaitmap::sim::Model::from_xml("lizard", LIZARD_XML).unwrap());
    let mut ev = gaitmap::evaluation::Evaluator::new(
        &robot,
        model,
        Default::default(),
        Default::default(),
        Default::default(),
    )
    .unwrap();
    assert!(!ev.evaluate(&neutral).unwrap().unstable);
}

#[test]
fn fixed_length_arrays_and_physical_values_are_checked_in_descriptions_and_configs() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "solref",
            (
                "contact_solref = [0.02, 1.0]",
                "contact_solref = [0.02, 1, 3]",
            ),
            &[
                "solref.toml",
                "contact_solref",
                "invalid length 3, expected exactly 2",
            ][..],
        ),
        (
            "axis",
            ("axis = [0, 0, 1]", "axis = [0, 0, 1, 99]"),
            &["axis.toml", "axis", "invalid length 4, expected exactly 3"][..],
        ),
        (
            "junk",
            (
                "range_rad = [-0.7, 0.7]",
                "range_rad = [-0.7, 0.7, \"junk\"]",
            ),
            &["junk.toml", "range_rad", "junk"][..],
        ),
        (
            "short",
            ("vector_m = [0, 0.18, 0]", "vector_m = [0, 0.18]"),
            &[
                "short.toml",
                "links",
                "invalid length 2, expected exactly 3",
            ][..],
        ),
        (
            "heavy",
            ("mass_kg = 0.6", "mass_kg = 1e30"),
            &["heavy.toml", "segments[0].mass_kg", "[0.001, 100] kg"][..],
        ),
        (
            "tinystep",
            ("timestep_s = 0.0078125", "timestep_s = 1e-9"),
            &["tinystep.toml", "timestep_s", "[0.0001, 0.0625] s"][..],
        ),
        (
            "long",
            ("length_m = 0.3", "length_m = 3000"),
            &["long.toml", "segments[0].length_m", "[0.001, 10] m"][..],
        ),
    ];
    for (name, (from, to), want) in cases {
        assert!(CRAB_TOML.contains(from), "{from}");
        let path = dir.path().join(format!("{name}.toml"));
        std::fs::write(&path, CRAB_TOML.replacen(from, to, 1)).unwrap();
        fails_with_one_line(
            &gaitmap(&["models", "--list", "--robot", path.to_str().unwrap()]),
            want,
            name,
        );
    }
    let config = dir.path().join("extent.toml");
    std::fs::write(&config, "[map_elites]\nturn_rate_extent = [-3, 3, 9]\n").unwrap();
    fails_with_one_line(
        &gaitmap(&["sweep", "--dry-run", "--config", config.to_str().unwrap()]),
        &["turn_rate_extent", "invalid length 3, expected exactly 2"],
        "config extent",
    );
}
