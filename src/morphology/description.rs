//! Robot description files (TOML): what [`super::Robot`] holds, as data. Either a legged
//! robot (trunk segments, spine joints, leg pairs with their joints and links, named
//! servos, friction, contact softness, time step) or a MuJoCo model of one's own (`[mjcf]`:
//! the MJCF file, its torso and which actuators form the genome's pairs and midline
//! units). `robots/*.toml` holds the four built-in robots in this form, and
//! docs/own-robot.md walks through a file.
//!
//! Everything is checked when a file is read, and every error is one line naming the
//! file and the field (`robots/x.toml: legs[0].joints[1].range_rad: …`). What can only
//! be checked against a compiled model (actuator kinds, joint ranges of one's own MJCF)
//! is [`crate::model`]'s business; this module reads text and compiles nothing.

use std::collections::{BTreeMap, BTreeSet};

use crate::fsutil::{limits, read_text_bounded};
use std::path::{Path, PathBuf};

use nalgebra::{Rotation3, Vector3};
use serde::{Deserialize, Serialize};

use super::{
    Body, ControlUnit, LegJoint, LegPair, Legged, Link, OwnMjcf, Robot, Segment, Servo, SpineJoint,
    robots,
};

/// The period the time step must divide: the gait's set-point cycle (docs/experiment.md,
/// "Evaluation", 1 s), so that every period is a whole number of physics steps.
pub(crate) const CONTROL_PERIOD_S: f64 = 1.0;

/// Plausible ranges of a servo-driven robot's physical values, a few orders of magnitude
/// around the built-in robots' (docs/own-robot.md): beyond them a description is a
/// typo or a trick, and the simulation would be unstable or take forever.
/// Time step, s: from 1/10 000 s (a paper sweep's run is then 10⁹ steps) to 1/16 s; the
/// built-in robots use 1/128 s, lizard 1/200 s.
pub(crate) const TIMESTEP_RANGE_S: (f64, f64) = (1e-4, 0.0625);
/// Masses of segments and links, kg (built-in: 0.03–1.2).
pub(crate) const MASS_RANGE_KG: (f64, f64) = (1e-3, 100.0);
/// Lengths, widths, heights, gaps, link lengths and the leg radius, m (built-in: 0.01–0.6).
pub(crate) const LENGTH_RANGE_M: (f64, f64) = (1e-3, 10.0);
/// Servo position gain, N·m/rad (built-in: 25–80).
pub(crate) const KP_RANGE: (f64, f64) = (0.01, 1e4);
/// Servo stall torque, N·m (built-in: 1.5–3).
pub(crate) const STALL_TORQUE_RANGE_NM: (f64, f64) = (0.01, 1000.0);
/// Servo no-load speed, rad/s, when finite (built-in: 6–8).
pub(crate) const NO_LOAD_SPEED_RANGE_RAD_S: (f64, f64) = (0.1, 1000.0);
/// Reflected rotor inertia, kg·m² (built-in: 0.005–0.01).
pub(crate) const ARMATURE_RANGE: (f64, f64) = (0.0, 10.0);
/// Sliding friction coefficient (built-in: 0.3–0.5).
pub(crate) const FRICTION_RANGE: (f64, f64) = (0.01, 10.0);
/// Contact time constant, s (built-in: 0.02), and damping ratio (built-in: 1).
pub(crate) const SOLREF_TIME_RANGE_S: (f64, f64) = (1e-3, 1.0);
pub(crate) const SOLREF_DAMPING_RANGE: (f64, f64) = (0.01, 100.0);

/// Deserializes a fixed-length array of numbers, refusing extra or missing elements:
/// serde's own `[f64; N]` takes the first N elements of a longer TOML array and drops the
/// rest without a word (`contact_solref = [0.02, 1, 3]`). For
/// `#[serde(deserialize_with = "exactly")]`, here and in `config`.
pub fn exactly<'de, D, const N: usize>(d: D) -> Result<[f64; N], D::Error>
where
    D: serde::Deserializer<'de>,
{
    let v = Vec::<f64>::deserialize(d)?;
    <[f64; N]>::try_from(v.as_slice()).map_err(|_| {
        serde::de::Error::invalid_length(v.len(), &format!("exactly {N} numbers").as_str())
    })
}

/// [`exactly`] for an optional field (with `#[serde(default)]`).
fn exactly_optional<'de, D, const N: usize>(d: D) -> Result<Option<[f64; N]>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    exactly(d).map(Some)
}

#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    #[error(
        "unknown robot {0:?} (built-in: robot2, robot3, robot4, robot5; or the path of a robot description such as robots/examples/crab.toml)"
    )]
    Unknown(String),
    #[error("cannot read {}: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    /// Not TOML, an unknown key, a missing one, a value of the wrong type. `place` is
    /// the table and key at the position (`[[legs.joints]] range_rad`), when there is one.
    #[error("{origin}:{line}:{column}: {}{message}", place.as_ref().map_or(String::new(), |p| format!("{p}: ")))]
    Syntax {
        origin: String,
        line: usize,
        column: usize,
        place: Option<String>,
        message: String,
    },
    #[error("{origin}: {field}: {message}")]
    Invalid {
        origin: String,
        field: String,
        message: String,
    },
    #[error("{origin}: recorded content hash {recorded} but the recorded text hashes to {actual}")]
    HashMismatch {
        origin: String,
        recorded: String,
        actual: String,
    },
}

/// Where a robot came from: the description's text (and its MJCF file's, if any) and
/// their content hash. `meta.json` records it, so a run folder can always rebuild its
/// robot, and the hash is part of a run's identity (see [`Robot::seed_key`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Source {
    /// `built-in`, or the path the description was read from.
    pub origin: String,
    /// BLAKE3 (64 hex digits) of the description's bytes, then (for `[mjcf]`) a NUL and
    /// the MJCF file's bytes.
    pub hash: String,
    /// The description file's text.
    pub description: String,
    /// The MJCF file's text, for a model of one's own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mjcf: Option<String>,
}

impl Source {
    pub fn new(origin: &str, description: &str, mjcf: Option<&str>) -> Source {
        Source {
            origin: origin.to_string(),
            hash: content_hash(description, mjcf),
            description: description.to_string(),
            mjcf: mjcf.map(str::to_string),
        }
    }
}

/// See [`Source::hash`].
pub(crate) fn content_hash(description: &str, mjcf: Option<&str>) -> String {
    let mut hasher = blake3::Hasher::new();
    hasher.update(description.as_bytes());
    if let Some(x) = mjcf {
        hasher.update(&[0]);
        hasher.update(x.as_bytes());
    }
    hasher.finalize().to_hex().to_string()
}

/// Whether a robot argument names a file rather than a built-in robot: it contains a
/// path separator or ends in `.toml`.
pub(crate) fn is_path(reference: &str) -> bool {
    reference.contains('/')
        || reference.contains(std::path::MAIN_SEPARATOR)
        || reference.ends_with(".toml")
}

/// The robot a command-line or configuration value names: a built-in robot's name, or
/// the path of a description file (relative paths from the current folder; an `[mjcf]`
/// file relative to the description).
pub fn load(reference: &str) -> Result<Robot, RobotError> {
    if !is_path(reference) {
        return robots::robot(reference).ok_or_else(|| RobotError::Unknown(reference.into()));
    }
    let path = Path::new(reference);
    let text = read(path)?;
    let file = parse(&text, reference)?;
    let mjcf = match &file.mjcf {
        Some(m) if !m.file.is_empty() => {
            let dir = path.parent().unwrap_or(Path::new("."));
            let xml = dir.join(&m.file);
            Some(read_text_bounded(&xml, limits::MJCF, false).map_err(|e| {
                invalid(
                    reference,
                    "mjcf.file",
                    format!("cannot read {}: {e}", xml.display()),
                )
            })?)
        }
        _ => None,
    };
    build(file, Source::new(reference, &text, mjcf.as_deref()))
}

/// Rebuilds a robot from its recorded source (a run folder's `meta.json`), checking the
/// hash against the text.
pub(crate) fn from_source(source: &Source) -> Result<Robot, RobotError> {
    let actual = content_hash(&source.description, source.mjcf.as_deref());
    if actual != source.hash {
        return Err(RobotError::HashMismatch {
            origin: source.origin.clone(),
            recorded: source.hash.clone(),
            actual,
        });
    }
    let file = parse(&source.description, &source.origin)?;
    if file.mjcf.is_some() && source.mjcf.is_none() {
        return Err(invalid(
            &source.origin,
            "mjcf.file",
            "the record holds no MJCF text",
        ));
    }
    build(file, source.clone())
}

/// Parses and checks a description held in memory (the built-in ones); `[mjcf]` is not
/// allowed, having no folder to resolve its file against.
pub(crate) fn from_text(text: &str, origin: &str) -> Result<Robot, RobotError> {
    let file = parse(text, origin)?;
    if file.mjcf.is_some() {
        return Err(invalid(
            origin,
            "mjcf",
            "a description held in memory cannot point at a file",
        ));
    }
    build(file, Source::new(origin, text, None))
}

fn read(path: &Path) -> Result<String, RobotError> {
    read_text_bounded(path, limits::SMALL_TEXT, false).map_err(|source| RobotError::Read {
        path: path.to_path_buf(),
        source,
    })
}

fn invalid(origin: &str, field: impl Into<String>, message: impl Into<String>) -> RobotError {
    RobotError::Invalid {
        origin: origin.to_string(),
        field: field.into(),
        message: message.into(),
    }
}

fn parse(text: &str, origin: &str) -> Result<RobotFile, RobotError> {
    toml::from_str(text).map_err(|e| {
        let start = e.span().map_or(0, |s| s.start).min(text.len());
        let before = &text[..start];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        RobotError::Syntax {
            origin: origin.to_string(),
            line,
            column,
            place: place(text, start),
            message: e.message().trim().replace('\n', " "),
        }
    })
}

/// The table header and key of the line holding byte `at` of `text`, as a reader finds
/// them: `friction`, `[servos.micro]`, `[[legs.joints]] range_rad`.
fn place(text: &str, at: usize) -> Option<String> {
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let line = text[line_start..].lines().next().unwrap_or("").trim();
    if line.starts_with('[') {
        return Some(line.to_string());
    }
    let key = line.split_once('=').map(|(k, _)| k.trim().to_string())?;
    let table = text[..line_start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['));
    Some(match table {
        Some(t) => format!("{t} {key}"),
        None => key,
    })
}

// ---- The file format: one struct per table, unknown keys refused. ----

/// A robot description file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    /// Names run folders, MJCF models and report entries: letters, digits, `-`, `_`.
    name: String,
    timestep_s: Option<f64>,
    friction: Option<f64>,
    #[serde(default, deserialize_with = "exactly_optional")]
    contact_solref: Option<[f64; 2]>,
    leg_radius_m: Option<f64>,
    #[serde(default)]
    servos: BTreeMap<String, ServoFile>,
    #[serde(default)]
    segments: Vec<SegmentFile>,
    #[serde(default)]
    spine: Vec<SpineFile>,
    #[serde(default)]
    legs: Vec<LegPairFile>,
    mjcf: Option<MjcfFile>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ServoFile {
    kp: f64,
    stall_torque_nm: f64,
    no_load_speed_rad_s: f64,
    armature: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentFile {
    length_m: f64,
    width_m: f64,
    height_m: f64,
    mass_kg: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpineFile {
    #[serde(deserialize_with = "exactly")]
    axis: [f64; 3],
    #[serde(deserialize_with = "exactly")]
    range_rad: [f64; 2],
    servo: String,
    gap_m: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct LegPairFile {
    name: String,
    segment: usize,
    /// Attachment along the segment, from its centre (positive forward), m.
    x_m: f64,
    /// The joints' axes and the links are given for a leg pointing sideways (+y) and
    /// turned forward about the vertical by this angle.
    #[serde(default)]
    heading_rad: f64,
    joints: Vec<LegJointFile>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct LegJointFile {
    name: String,
    #[serde(deserialize_with = "exactly")]
    axis: [f64; 3],
    #[serde(deserialize_with = "exactly")]
    range_rad: [f64; 2],
    servo: String,
    #[serde(default)]
    links: Vec<LinkFile>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct LinkFile {
    #[serde(deserialize_with = "exactly")]
    vector_m: [f64; 3],
    mass_kg: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct MjcfFile {
    /// Relative to the description file.
    file: String,
    torso: String,
    #[serde(default)]
    pairs: Vec<PairFile>,
    #[serde(default)]
    midline: Vec<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct PairFile {
    name: String,
    left: String,
    right: String,
}

// ---- Checks and translation. ----

struct Checker<'a> {
    origin: &'a str,
}

impl Checker<'_> {
    fn fail(&self, field: impl Into<String>, message: impl Into<String>) -> RobotError {
        invalid(self.origin, field, message)
    }

    /// `x` if it lies in `[lo, hi]` (a plausible range, see [`MASS_RANGE_KG`] and the
    /// others).
    fn within(
        &self,
        field: &str,
        x: f64,
        (lo, hi): (f64, f64),
        unit: &str,
    ) -> Result<f64, RobotError> {
        if x.is_finite() && (lo..=hi).contains(&x) {
            Ok(x)
        } else {
            Err(self.fail(
                field,
                format!("{x} {unit} is outside the plausible range [{lo}, {hi}] {unit}"),
            ))
        }
    }

    /// The half range of a `[lo, hi]` joint range, which must be symmetric about the
    /// standing pose.
    fn range(&self, field: &str, [lo, hi]: [f64; 2]) -> Result<f64, RobotError> {
        if !(lo.is_finite() && hi.is_finite()) {
            return Err(self.fail(
                field,
                format!("[{lo}, {hi}] is not a pair of finite numbers"),
            ));
        }
        if hi <= lo {
            return Err(self.fail(
                field,
                format!("empty range [{lo}, {hi}]: the upper end must be above the lower"),
            ));
        }
        if lo != -hi {
            return Err(self.fail(
                field,
                format!("asymmetric range [{lo}, {hi}]: joint ranges are symmetric about the standing pose 0, e.g. [{}, {}]", -hi.max(-lo), hi.max(-lo)),
            ));
        }
        if hi > std::f64::consts::PI {
            return Err(self.fail(field, format!("range ±{hi} rad is beyond ±π")));
        }
        Ok(hi)
    }

    fn axis(&self, field: &str, [x, y, z]: [f64; 3]) -> Result<Vector3<f64>, RobotError> {
        let v = Vector3::new(x, y, z);
        if v.iter().all(|c| c.is_finite()) && v.norm() > 0.0 {
            Ok(v)
        } else {
            Err(self.fail(
                field,
                format!("[{x}, {y}, {z}] is not a direction (finite, not zero)"),
            ))
        }
    }

    fn name(&self, field: &str, s: &str) -> Result<(), RobotError> {
        if s.len() > MAX_NAME_BYTES {
            return Err(self.fail(
                field,
                format!(
                    "a name of {} bytes is longer than the {MAX_NAME_BYTES} a name may have",
                    s.len()
                ),
            ));
        }
        let ok = !s.is_empty()
            && s.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
        if ok {
            Ok(())
        } else {
            Err(self.fail(
                field,
                format!("{s:?} is not a name (letters, digits, '-' and '_'; it names files and MJCF elements)"),
            ))
        }
    }

    fn servo(
        &self,
        field: &str,
        servos: &BTreeMap<String, Servo>,
        name: &str,
    ) -> Result<Servo, RobotError> {
        servos.get(name).cloned().ok_or_else(|| {
            let defined: Vec<&str> = servos.keys().map(String::as_str).collect();
            self.fail(
                field,
                format!(
                    "unknown servo {name:?} (the [servos] tables define: {})",
                    if defined.is_empty() {
                        "none".to_string()
                    } else {
                        defined.join(", ")
                    }
                ),
            )
        })
    }

    fn timestep(&self, dt_s: f64) -> Result<f64, RobotError> {
        let dt_s = self.within("timestep_s", dt_s, TIMESTEP_RANGE_S, "s")?;
        let steps = CONTROL_PERIOD_S / dt_s;
        if (steps - steps.round()).abs() > 1e-9 * steps.max(1.0) {
            return Err(self.fail(
                "timestep_s",
                format!("{dt_s} s is not a whole fraction of the {CONTROL_PERIOD_S} s control period (e.g. 0.0078125 = 1/128)"),
            ));
        }
        Ok(dt_s)
    }
}

/// Turns a vector of a sideways-pointing left leg so that the leg points forward by
/// `heading` rad.
fn turned(heading_rad: f64, v: Vector3<f64>) -> Vector3<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), -heading_rad) * v
}

/// The longest name of a robot, a unit, a servo, a leg or an actuator, in bytes: names
/// become folder names and CSV column names.
pub(crate) const MAX_NAME_BYTES: usize = 64;

/// The longest genome: with names of [`MAX_NAME_BYTES`], an `archive.csv` header or row
/// stays far within the line length every reader of gaitmap's files accepts
/// ([`crate::fsutil::MAX_LINE_BYTES`]), so gaitmap never writes a file it would refuse.
pub(crate) const MAX_GENES: usize = 400;

fn build(file: RobotFile, source: Source) -> Result<Robot, RobotError> {
    let c = Checker {
        origin: &source.origin,
    };
    c.name("name", &file.name)?;
    let body = match &file.mjcf {
        Some(m) => Body::Mjcf(own_mjcf(&c, &file, m, &source)?),
        None => Body::Legged(legged(&c, &file)?),
    };
    let genes: usize = match &body {
        Body::Mjcf(m) => m.units.iter().map(ControlUnit::genes).sum(),
        Body::Legged(_) => 0,
    };
    if genes > MAX_GENES {
        return Err(c.fail(
            "mjcf",
            format!("a genome of {genes} genes is more than the {MAX_GENES} gaitmap takes"),
        ));
    }
    let robot = Robot {
        name: file.name,
        body,
        source,
    };
    if robot.genome_len() > MAX_GENES {
        return Err(RobotError::Invalid {
            origin: robot.source.origin.clone(),
            field: "legs".into(),
            message: format!(
                "a genome of {} genes is more than the {MAX_GENES} gaitmap takes",
                robot.genome_len()
            ),
        });
    }
    Ok(robot)
}

/// A model of one's own (`[mjcf]`): its table checked, its control units listed.
fn own_mjcf(
    c: &Checker,
    file: &RobotFile,
    m: &MjcfFile,
    source: &Source,
) -> Result<OwnMjcf, RobotError> {
    refuse_legged_fields(c, file)?;
    check_mjcf_table(c, m)?;
    let units = control_units(c, m)?;
    let xml = source
        .mjcf
        .clone()
        .ok_or_else(|| c.fail("mjcf.file", "the MJCF text is missing"))?;
    if let Some(reference) = external_reference(&xml) {
        return Err(c.fail(
            "mjcf.file",
            format!(
                "{reference} refers to another file, which would be neither hashed nor \
                 recorded with the runs: gaitmap takes self-contained MJCF only (inline \
                 included files; use built-in geom shapes instead of meshes and height fields)"
            ),
        ));
    }
    if let Some(constraint) = world_attachment(&xml) {
        return Err(c.fail(
            "mjcf.file",
            format!(
                "{constraint} holds the robot to the world (or to a mocap body), so every \
                 gait would score without walking: remove the constraint"
            ),
        ));
    }
    let file = Path::new(&source.origin)
        .parent()
        .unwrap_or(Path::new(""))
        .join(&m.file)
        .display()
        .to_string();
    Ok(OwnMjcf {
        xml,
        file,
        torso: m.torso.clone(),
        units,
    })
}

/// The first place where `xml` refers to another file, as `<element attribute="value">`:
/// an `<include>`, a mesh, height field, texture or skin read from a file, or a
/// `<compiler>` folder for them. MuJoCo would read those bytes behind the robot's hash,
/// so that editing them changed a recorded robot without changing its identity.
pub(crate) fn external_reference(xml: &str) -> Option<String> {
    use quick_xml::events::Event;
    const FILE_ATTRIBUTES: [&str; 11] = [
        "file",
        "meshdir",
        "texturedir",
        "assetdir",
        "fileright",
        "fileleft",
        "fileup",
        "filedown",
        "filefront",
        "fileback",
        "filename",
    ];
    let mut reader = quick_xml::Reader::from_str(xml);
    loop {
        match reader.read_event() {
            Ok(Event::Start(e) | Event::Empty(e)) => {
                let element = e.name().into_inner().to_string();
                for attr in e.attributes().flatten() {
                    let key = attr.key.into_inner().to_string();
                    if FILE_ATTRIBUTES.contains(&key.as_str()) {
                        let value = attr.value.to_string();
                        return Some(format!("<{element} {key}=\"{value}\">"));
                    }
                }
                if element == "include" {
                    return Some("<include>".into());
                }
            }
            // A malformed document is MuJoCo's to refuse, with its own message.
            Ok(Event::Eof) | Err(_) => return None,
            Ok(_) => {}
        }
    }
}

/// The first equality constraint of `xml` that ties a body to the world or to a mocap
/// body (a weld or connect naming one body only, or naming `world`), as
/// `<weld body1="…">`: with one, the torso never falls and every gait scores as standing.
pub(crate) fn world_attachment(xml: &str) -> Option<String> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut mocap = BTreeSet::new();
    let mut constraints = Vec::new();
    loop {
        match reader.read_event() {
            Ok(Event::Start(e) | Event::Empty(e)) => {
                let element = e.name().into_inner().to_string();
                let attr = |key: &str| {
                    e.attributes()
                        .flatten()
                        .find(|a| a.key.into_inner() == key)
                        .map(|a| a.value.to_string())
                };
                if element == "body" && attr("mocap").as_deref() == Some("true") {
                    mocap.extend(attr("name"));
                }
                if element == "weld" || element == "connect" {
                    constraints.push((element, attr("body1"), attr("body2")));
                }
            }
            Ok(Event::Eof) | Err(_) => break,
            Ok(_) => {}
        }
    }
    constraints.into_iter().find_map(|(element, b1, b2)| {
        let pinned =
            |b: &Option<String>| b.as_ref().is_none_or(|n| n == "world" || mocap.contains(n));
        // Site-based constraints (MuJoCo 3) name no bodies: refused alike, as unchecked.
        (pinned(&b1) || pinned(&b2)).then(|| {
            let named = |k: &str, b: &Option<String>| {
                b.as_ref()
                    .map_or(String::new(), |n| format!(" {k}=\"{n}\""))
            };
            format!("<{element}{}{}>", named("body1", &b1), named("body2", &b2))
        })
    })
}

/// Refuses the first legged-robot field given beside `[mjcf]`.
fn refuse_legged_fields(c: &Checker, file: &RobotFile) -> Result<(), RobotError> {
    let unused = [
        ("timestep_s", file.timestep_s.is_some()),
        ("friction", file.friction.is_some()),
        ("contact_solref", file.contact_solref.is_some()),
        ("leg_radius_m", file.leg_radius_m.is_some()),
        ("servos", !file.servos.is_empty()),
        ("segments", !file.segments.is_empty()),
        ("spine", !file.spine.is_empty()),
        ("legs", !file.legs.is_empty()),
    ];
    if let Some((field, _)) = unused.iter().find(|(_, given)| *given) {
        return Err(c.fail(
            *field,
            "not used with [mjcf]: the MJCF file describes the body",
        ));
    }
    Ok(())
}

/// Checks that `[mjcf]` names its file, its torso and at least one actuator.
fn check_mjcf_table(c: &Checker, m: &MjcfFile) -> Result<(), RobotError> {
    if m.file.is_empty() {
        return Err(c.fail(
            "mjcf.file",
            "give the MJCF file, relative to this description",
        ));
    }
    if m.torso.is_empty() {
        return Err(c.fail(
            "mjcf.torso",
            "give the name of the model's free-floating torso body",
        ));
    }
    if m.pairs.is_empty() && m.midline.is_empty() {
        return Err(c.fail(
            "mjcf",
            "no actuators in the genome: give pairs (left/right) or midline",
        ));
    }
    Ok(())
}

/// The genome's control units of an own model: its pairs, then its midline actuators.
fn control_units(c: &Checker, m: &MjcfFile) -> Result<Vec<ControlUnit>, RobotError> {
    let mut seen = BTreeSet::new();
    let mut once = |field: String, actuator: &str| -> Result<(), RobotError> {
        if actuator.is_empty() {
            return Err(c.fail(field, "give an actuator name"));
        }
        if actuator.len() > MAX_NAME_BYTES
            || actuator
                .chars()
                .any(|ch| ch.is_control() || ch == '"' || ch == ',')
        {
            return Err(c.fail(
                field,
                format!(
                    "{:?} is not an actuator name gaitmap takes (at most {MAX_NAME_BYTES} \
                     bytes, no control characters, quotes or commas: it names CSV columns)",
                    actuator.chars().take(80).collect::<String>()
                ),
            ));
        }
        if !seen.insert(actuator.to_string()) {
            return Err(c.fail(field, format!("actuator {actuator:?} is listed twice")));
        }
        Ok(())
    };
    let mut units = Vec::new();
    let mut names = BTreeSet::new();
    for (i, p) in m.pairs.iter().enumerate() {
        c.name(&format!("mjcf.pairs[{i}].name"), &p.name)?;
        if !names.insert(p.name.clone()) {
            return Err(c.fail(
                format!("mjcf.pairs[{i}].name"),
                format!("{:?} names two pairs", p.name),
            ));
        }
        once(format!("mjcf.pairs[{i}].left"), &p.left)?;
        once(format!("mjcf.pairs[{i}].right"), &p.right)?;
        units.push(ControlUnit::Pair {
            name: p.name.clone(),
            left: p.left.clone(),
            right: p.right.clone(),
        });
    }
    for (i, a) in m.midline.iter().enumerate() {
        once(format!("mjcf.midline[{i}]"), a)?;
        units.push(ControlUnit::Midline {
            name: a.clone(),
            joint: a.clone(),
        });
    }
    Ok(units)
}

/// A legged robot, checked in the file's order: body values, servos, segments, spine, legs.
fn legged(c: &Checker, file: &RobotFile) -> Result<Legged, RobotError> {
    let required = |field: &str, x: Option<f64>| {
        x.ok_or_else(|| {
            c.fail(
                field,
                "missing (required unless the description has [mjcf])",
            )
        })
    };
    let timestep_s = c.timestep(required("timestep_s", file.timestep_s)?)?;
    let friction = c.within(
        "friction",
        required("friction", file.friction)?,
        FRICTION_RANGE,
        "",
    )?;
    let leg_radius_m = c.within(
        "leg_radius_m",
        required("leg_radius_m", file.leg_radius_m)?,
        LENGTH_RANGE_M,
        "m",
    )?;
    let [tau, zeta] = file.contact_solref.ok_or_else(|| {
        c.fail(
            "contact_solref",
            "missing (required unless the description has [mjcf])",
        )
    })?;
    let contact_solref = [
        c.within("contact_solref[0]", tau, SOLREF_TIME_RANGE_S, "s")?,
        c.within("contact_solref[1]", zeta, SOLREF_DAMPING_RANGE, "")?,
    ];
    let servos = servos(c, &file.servos)?;
    let segments = segments(c, &file.segments)?;
    let spine = spine(c, &file.spine, segments.len(), &servos)?;
    let legs = leg_pairs(c, &file.legs, &segments, &servos)?;
    Ok(Legged {
        segments,
        spine,
        legs,
        leg_radius_m,
        friction,
        contact_solref,
        timestep_s,
    })
}

/// The `[servos]` tables, by name.
fn servos(
    c: &Checker,
    files: &BTreeMap<String, ServoFile>,
) -> Result<BTreeMap<String, Servo>, RobotError> {
    let mut servos = BTreeMap::new();
    for (name, s) in files {
        let f = |k: &str| format!("servos.{name}.{k}");
        c.name(&format!("servos.{name}"), name)?;
        if s.no_load_speed_rad_s != f64::INFINITY {
            c.within(
                &f("no_load_speed_rad_s"),
                s.no_load_speed_rad_s,
                NO_LOAD_SPEED_RANGE_RAD_S,
                "rad/s (or inf: no limit)",
            )?;
        }
        servos.insert(
            name.clone(),
            Servo {
                kp: c.within(&f("kp"), s.kp, KP_RANGE, "N·m/rad")?,
                stall_torque_nm: c.within(
                    &f("stall_torque_nm"),
                    s.stall_torque_nm,
                    STALL_TORQUE_RANGE_NM,
                    "N·m",
                )?,
                no_load_speed_rad_s: s.no_load_speed_rad_s,
                armature: c.within(&f("armature"), s.armature, ARMATURE_RANGE, "kg·m²")?,
            },
        );
    }
    Ok(servos)
}

/// The trunk segments (`[[segments]]`), at least one.
fn segments(c: &Checker, files: &[SegmentFile]) -> Result<Vec<Segment>, RobotError> {
    if files.is_empty() {
        return Err(c.fail(
            "segments",
            "a robot needs at least one trunk segment ([[segments]])",
        ));
    }
    let mut segments = Vec::new();
    for (i, s) in files.iter().enumerate() {
        let f = |k: &str| format!("segments[{i}].{k}");
        segments.push(Segment {
            length_m: c.within(&f("length_m"), s.length_m, LENGTH_RANGE_M, "m")?,
            width_m: c.within(&f("width_m"), s.width_m, LENGTH_RANGE_M, "m")?,
            height_m: c.within(&f("height_m"), s.height_m, LENGTH_RANGE_M, "m")?,
            mass_kg: c.within(&f("mass_kg"), s.mass_kg, MASS_RANGE_KG, "kg")?,
        });
    }
    Ok(segments)
}

/// The spine joints (`[[spine]]`), one between each two of `segment_count` segments.
fn spine(
    c: &Checker,
    files: &[SpineFile],
    segment_count: usize,
    servos: &BTreeMap<String, Servo>,
) -> Result<Vec<SpineJoint>, RobotError> {
    if files.len() + 1 != segment_count {
        return Err(c.fail(
            "spine",
            format!(
                "{} spine joints for {} segments: there is one between each two segments",
                files.len(),
                segment_count
            ),
        ));
    }
    let mut spine = Vec::new();
    for (i, s) in files.iter().enumerate() {
        let f = |k: &str| format!("spine[{i}].{k}");
        spine.push(SpineJoint {
            axis: c.axis(&f("axis"), s.axis)?,
            range_rad: c.range(&f("range_rad"), s.range_rad)?,
            servo: c.servo(&f("servo"), servos, &s.servo)?,
            gap_m: c.within(&f("gap_m"), s.gap_m, LENGTH_RANGE_M, "m")?,
        });
    }
    Ok(spine)
}

/// The leg pairs (`[[legs]]`), at least one, each named once.
fn leg_pairs(
    c: &Checker,
    files: &[LegPairFile],
    segments: &[Segment],
    servos: &BTreeMap<String, Servo>,
) -> Result<Vec<LegPair>, RobotError> {
    if files.is_empty() {
        return Err(c.fail("legs", "a robot needs at least one leg pair ([[legs]])"));
    }
    let mut legs = Vec::new();
    let mut leg_names = BTreeSet::new();
    for (i, l) in files.iter().enumerate() {
        c.name(&format!("legs[{i}].name"), &l.name)?;
        if !leg_names.insert(l.name.clone()) {
            return Err(c.fail(
                format!("legs[{i}].name"),
                format!("{:?} names two leg pairs", l.name),
            ));
        }
        legs.push(leg_pair(c, i, l, segments, servos)?);
    }
    Ok(legs)
}

/// Leg pair `i`: where it sits on its segment, and its joints.
fn leg_pair(
    c: &Checker,
    i: usize,
    l: &LegPairFile,
    segments: &[Segment],
    servos: &BTreeMap<String, Servo>,
) -> Result<LegPair, RobotError> {
    let f = |k: &str| format!("legs[{i}].{k}");
    let Some(segment) = segments.get(l.segment) else {
        return Err(c.fail(
            f("segment"),
            format!(
                "no segment {} (the robot has {}, from 0)",
                l.segment,
                segments.len()
            ),
        ));
    };
    if !(l.x_m.is_finite() && l.x_m.abs() <= segment.length_m / 2.0) {
        return Err(c.fail(
            f("x_m"),
            format!(
                "{} m is off segment {} (within ±{} m of its centre)",
                l.x_m,
                l.segment,
                segment.length_m / 2.0
            ),
        ));
    }
    if !l.heading_rad.is_finite() {
        return Err(c.fail(f("heading_rad"), "must be a finite number"));
    }
    if l.joints.is_empty() {
        return Err(c.fail(
            f("joints"),
            "a leg needs at least one joint ([[legs.joints]])",
        ));
    }
    let mut joints = Vec::new();
    let mut joint_names = BTreeSet::new();
    for (k, j) in l.joints.iter().enumerate() {
        let name_field = format!("legs[{i}].joints[{k}].name");
        c.name(&name_field, &j.name)?;
        if !joint_names.insert(j.name.clone()) {
            return Err(c.fail(
                name_field,
                format!("{:?} names two joints of this leg", j.name),
            ));
        }
        joints.push(leg_joint(c, (i, k), j, l.heading_rad, servos)?);
    }
    if joints.last().is_some_and(|j| j.links.is_empty()) {
        return Err(c.fail(
            format!("legs[{i}].joints[{}].links", joints.len() - 1),
            "the last joint of a leg must move at least one link",
        ));
    }
    Ok(LegPair {
        name: l.name.clone(),
        segment: l.segment,
        x_m: l.x_m,
        joints,
    })
}

/// Joint `k` of leg pair `i` and its links, turned by the leg's heading.
fn leg_joint(
    c: &Checker,
    (i, k): (usize, usize),
    j: &LegJointFile,
    heading_rad: f64,
    servos: &BTreeMap<String, Servo>,
) -> Result<LegJoint, RobotError> {
    let f = |key: &str| format!("legs[{i}].joints[{k}].{key}");
    let mut links = Vec::new();
    for (n, link) in j.links.iter().enumerate() {
        let g = |key: &str| format!("legs[{i}].joints[{k}].links[{n}].{key}");
        let v = c
            .axis(&g("vector_m"), link.vector_m)
            .map_err(|_| c.fail(g("vector_m"), "a link needs a positive, finite length"))?;
        c.within(&g("vector_m"), v.norm(), LENGTH_RANGE_M, "m long")?;
        links.push(Link {
            vector_m: turned(heading_rad, v),
            mass_kg: c.within(&g("mass_kg"), link.mass_kg, MASS_RANGE_KG, "kg")?,
        });
    }
    Ok(LegJoint {
        name: j.name.clone(),
        axis: turned(heading_rad, c.axis(&f("axis"), j.axis)?),
        range_rad: c.range(&f("range_rad"), j.range_rad)?,
        servo: c.servo(&f("servo"), servos, &j.servo)?,
        links,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_recorded_source_rebuilds_its_robot_and_a_tampered_one_is_refused() {
        let r = robots::robot("robot3").unwrap();
        assert_eq!(from_source(&r.source).unwrap(), r);
        let tampered = Source {
            description: r
                .source
                .description
                .replace("friction = 0.3", "friction = 0.4"),
            ..r.source.clone()
        };
        assert!(matches!(
            from_source(&tampered),
            Err(RobotError::HashMismatch { .. })
        ));
    }

    #[test]
    fn syntax_errors_name_the_table_and_key_of_their_line() {
        let text = "name = \"x\"\nfriction = \"high\"\n[servos.a]\nkp = 1\n";
        assert_eq!(place(text, 13).as_deref(), Some("friction"));
        assert_eq!(place(text, 30).as_deref(), Some("[servos.a]"));
        assert_eq!(place(text, 40).as_deref(), Some("[servos.a] kp"));
    }

    #[test]
    fn paths_and_names() {
        assert!(is_path("robots/examples/crab.toml"));
        assert!(is_path("crab.toml"));
        assert!(!is_path("robot2"));
        assert!(matches!(load("robot9"), Err(RobotError::Unknown(_))));
    }
}
