//! Writes a [`Robot`] as an MJCF document with quick-xml (a robot of one's own MJCF is
//! its own document). Only elements and attributes
//! that mean the same in MuJoCo 2.2 and 3.x are used, so the files also load in newer
//! versions.

use nalgebra::Vector3;

use super::{Body, LegPair, Legged, Robot, Servo, Side};
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};

/// A minimal element tree, serialised in one pass.
struct Element {
    name: &'static str,
    attrs: Vec<(&'static str, String)>,
    children: Vec<Element>,
}

impl Element {
    fn new(name: &'static str) -> Element {
        Element {
            name,
            attrs: Vec::new(),
            children: Vec::new(),
        }
    }
    fn attr(mut self, key: &'static str, value: impl Into<String>) -> Element {
        self.attrs.push((key, value.into()));
        self
    }
    fn child(mut self, c: Element) -> Element {
        self.children.push(c);
        self
    }
    fn push(&mut self, c: Element) {
        self.children.push(c);
    }

    fn write(&self, w: &mut Writer<Vec<u8>>) -> std::io::Result<()> {
        let mut start = BytesStart::new(self.name);
        for (k, v) in &self.attrs {
            start.push_attribute((*k, v.as_str()));
        }
        if self.children.is_empty() {
            w.write_event(Event::Empty(start))
        } else {
            w.write_event(Event::Start(start))?;
            for c in &self.children {
                c.write(w)?;
            }
            w.write_event(Event::End(BytesEnd::new(self.name)))
        }
    }
}

/// A number as MJCF wants it: shortest decimal form, rounded to 1e-9 so that sums of
/// lengths print cleanly (0.3, not 0.30000000000000004).
fn num(x: f64) -> String {
    let r = (x * 1e9).round() / 1e9;
    let s = format!("{r}");
    if s == "-0" { "0".into() } else { s }
}

fn vec3(v: Vector3<f64>) -> String {
    format!("{} {} {}", num(v.x), num(v.y), num(v.z))
}

/// Hinge joint with its servo's damping and armature, limited to ±range.
fn hinge(name: &str, axis: Vector3<f64>, range_rad: f64, servo: &Servo) -> Element {
    Element::new("joint")
        .attr("name", name)
        .attr("type", "hinge")
        .attr("axis", vec3(axis))
        .attr("limited", "true")
        .attr("range", format!("{} {}", num(-range_rad), num(range_rad)))
        .attr("damping", num(servo.damping()))
        .attr("armature", num(servo.armature))
}

fn position_servo(joint: &str, range_rad: f64, servo: &Servo) -> Element {
    let t = servo.stall_torque_nm;
    Element::new("position")
        .attr("name", joint)
        .attr("joint", joint)
        .attr("kp", num(servo.kp))
        .attr("ctrllimited", "true")
        .attr(
            "ctrlrange",
            format!("{} {}", num(-range_rad), num(range_rad)),
        )
        .attr("forcelimited", "true")
        .attr("forcerange", format!("{} {}", num(-t), num(t)))
}

/// The leg chain as nested bodies, one per joint that moves links; a joint with no links
/// shares its body with the next. The right leg mirrors the left one's points and axes.
fn leg(robot: &Legged, leg: &LegPair, side: Side, attach: Vector3<f64>) -> Element {
    let mut bodies: Vec<Element> = Vec::new();
    let mut current = Element::new("body")
        .attr("name", format!("{}_{}", leg.name, side.name()))
        .attr("pos", vec3(attach));
    for j in &leg.joints {
        let name = Legged::leg_joint_name(leg, side, j);
        current.push(hinge(&name, side.axis(j.axis), j.range_rad, &j.servo));
        if j.links.is_empty() {
            continue;
        }
        let mut from = Vector3::zeros();
        for (k, l) in j.links.iter().enumerate() {
            let to = from + side.point(l.vector_m);
            current.push(
                Element::new("geom")
                    .attr("name", format!("{name}_link{k}"))
                    .attr("type", "capsule")
                    .attr("fromto", format!("{} {}", vec3(from), vec3(to)))
                    .attr("size", num(robot.leg_radius_m))
                    .attr("mass", num(l.mass_kg))
                    .attr("rgba", "0.2 0.2 0.25 1"),
            );
            from = to;
        }
        let next = Element::new("body")
            .attr("name", format!("{name}_end"))
            .attr("pos", vec3(from));
        bodies.push(std::mem::replace(&mut current, next));
    }
    // The last body (past the last link) holds nothing: fold the chain without it.
    let mut chain = bodies.pop().expect("a leg has at least one link");
    while let Some(mut parent) = bodies.pop() {
        parent.push(chain);
        chain = parent;
    }
    chain
}

/// The contents of trunk segment `i` (its box and its legs) in the frame of the body that
/// holds it, with the segment centred at `centre_x`; the following segments come nested in
/// a child body behind their spine joint.
fn segment_parts(robot: &Legged, i: usize, centre_x: f64) -> Vec<Element> {
    let s = &robot.segments[i];
    let mut parts = vec![
        Element::new("geom")
            .attr("name", format!("segment{i}"))
            .attr("type", "box")
            .attr("pos", vec3(Vector3::new(centre_x, 0.0, 0.0)))
            .attr(
                "size",
                vec3(Vector3::new(s.length_m, s.width_m, s.height_m) / 2.0),
            )
            .attr("mass", num(s.mass_kg))
            .attr("rgba", "0.85 0.45 0.1 1"),
    ];
    for l in robot.legs.iter().filter(|l| l.segment == i) {
        for side in [Side::Left, Side::Right] {
            let y = side.sign() * s.width_m / 2.0;
            parts.push(leg(robot, l, side, Vector3::new(centre_x + l.x_m, y, 0.0)));
        }
    }
    if let Some(sp) = robot.spine.get(i) {
        let joint_x = centre_x - s.length_m / 2.0 - sp.gap_m / 2.0;
        let next_centre = -sp.gap_m / 2.0 - robot.segments[i + 1].length_m / 2.0;
        let mut next = Element::new("body")
            .attr("name", format!("segment{}_body", i + 1))
            .attr("pos", vec3(Vector3::new(joint_x, 0.0, 0.0)))
            .child(hinge(
                &Legged::spine_joint_name(i),
                sp.axis,
                sp.range_rad,
                &sp.servo,
            ));
        for p in segment_parts(robot, i + 1, next_centre) {
            next.push(p);
        }
        parts.push(next);
    }
    parts
}

/// The MJCF document of `robot`, ready for `sim::Model::from_xml`.
pub fn to_mjcf(robot: &Robot) -> String {
    match &robot.body {
        Body::Legged(legged) => legged_mjcf(robot, legged),
        Body::Mjcf(own) => own.xml.clone(),
    }
}

/// A legged robot's MJCF document: options, defaults, floor, light, body tree, actuators.
fn legged_mjcf(whole: &Robot, robot: &Legged) -> String {
    let doc = Element::new("mujoco")
        .attr("model", whole.name.as_str())
        .child(Element::new("compiler").attr("angle", "radian"))
        .child(
            Element::new("option")
                .attr("timestep", num(robot.timestep_s))
                .attr("gravity", "0 0 -9.81")
                .attr("integrator", "Euler"),
        )
        .child(contact_defaults(robot))
        .child(floor_assets())
        .child(
            Element::new("worldbody")
                .child(
                    Element::new("light")
                        .attr("directional", "true")
                        .attr("pos", "0 0 3")
                        .attr("dir", "0 0 -1"),
                )
                .child(floor(robot))
                .child(torso(robot)),
        )
        .child(actuators(robot));
    serialise(&doc, &generated_comment(whole))
}

/// The free-floating torso just above the floor, holding the trunk segments and legs.
fn torso(robot: &Legged) -> Element {
    let mut torso = Element::new("body")
        .attr("name", "torso")
        .attr(
            "pos",
            vec3(Vector3::new(0.0, 0.0, robot.standing_height_m() + 0.002)),
        )
        .child(
            Element::new("joint")
                .attr("name", "root")
                .attr("type", "free")
                .attr("limited", "false")
                .attr("damping", "0")
                .attr("armature", "0"),
        );
    for p in segment_parts(robot, 0, robot.front_segment_centre_x_m()) {
        torso.push(p);
    }
    torso
}

/// One position servo per joint: each leg's joints (left, then right), then the spine's.
fn actuators(robot: &Legged) -> Element {
    let mut actuators = Element::new("actuator");
    for l in &robot.legs {
        for j in &l.joints {
            for side in [Side::Left, Side::Right] {
                actuators.push(position_servo(
                    &Legged::leg_joint_name(l, side, j),
                    j.range_rad,
                    &j.servo,
                ));
            }
        }
    }
    for (i, sp) in robot.spine.iter().enumerate() {
        actuators.push(position_servo(
            &Legged::spine_joint_name(i),
            sp.range_rad,
            &sp.servo,
        ));
    }
    actuators
}

/// The default geom: contact softness and friction; the robot's geoms touch only the floor.
fn contact_defaults(robot: &Legged) -> Element {
    Element::new("default").child(
        Element::new("geom")
            .attr("contype", "1")
            .attr("conaffinity", "0")
            .attr("condim", "3")
            .attr(
                "solref",
                format!(
                    "{} {}",
                    num(robot.contact_solref[0]),
                    num(robot.contact_solref[1])
                ),
            )
            .attr("friction", format!("{} 0.005 0.0001", num(robot.friction))),
    )
}

/// The floor's checker texture and material.
fn floor_assets() -> Element {
    Element::new("asset")
        .child(
            Element::new("texture")
                .attr("name", "grid")
                .attr("type", "2d")
                .attr("builtin", "checker")
                .attr("width", "512")
                .attr("height", "512")
                .attr("rgb1", "0.25 0.3 0.35")
                .attr("rgb2", "0.35 0.4 0.45")
                .attr("mark", "edge")
                .attr("markrgb", "0.5 0.55 0.6"),
        )
        .child(
            // Uniform: one texture (2 × 2 squares) per metre wherever the robot
            // walks, so 0.5 m squares measure speed and turning in the videos.
            Element::new("material")
                .attr("name", "grid")
                .attr("texture", "grid")
                .attr("texuniform", "true")
                .attr("texrepeat", "2 2")
                .attr("reflectance", "0.1"),
        )
}

/// The floor plane, with the robot's friction.
fn floor(robot: &Legged) -> Element {
    // Planes are infinite for collisions; the size only sets how it is
    // drawn: 50 m × 50 m, so a camera following the robot never sees its
    // edge, in quads of 0.5 m (finer ones are slow in software rendering).
    Element::new("geom")
        .attr("name", "floor")
        .attr("type", "plane")
        .attr("size", "25 25 0.5")
        .attr("material", "grid")
        .attr("contype", "0")
        .attr("conaffinity", "1")
        .attr("friction", format!("{} 0.005 0.0001", num(robot.friction)))
}

/// The comment at the top of a generated file: what made it and what to edit instead.
fn generated_comment(whole: &Robot) -> String {
    // The built-in robots' files keep the words they had before the descriptions moved
    // out of the source, so that `models/` stays byte for byte what it was.
    if whole.seed_key() == whole.name {
        format!(
            " {} — generated by `gaitmap models`; edit src/morphology, not this file ",
            whole.name
        )
    } else {
        format!(
            " {} — generated by gaitmap from {}; edit the description, not this file ",
            whole.name,
            // "--" may not appear inside an XML comment.
            whole.source.origin.replace("--", "- -")
        )
    }
}

/// `doc` as an indented XML file: declaration, `comment`, the tree, a final newline.
fn serialise(doc: &Element, comment: &str) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("utf-8"), None)))
        .and_then(|_| w.write_event(Event::Comment(quick_xml::events::BytesText::new(comment))))
        .and_then(|_| doc.write(&mut w))
        .expect("writing XML into a Vec cannot fail");
    let mut s = String::from_utf8(w.into_inner()).expect("all our text is UTF-8");
    s.push('\n');
    s
}
