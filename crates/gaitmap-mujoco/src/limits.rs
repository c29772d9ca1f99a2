//! What an MJCF document may ask of MuJoCo before it is compiled: the counts of its
//! `<size>` element and how deep its bodies nest. MuJoCo 2.2's compiler takes whatever
//! a document asks (`<size nkey="100000000"/>` is tens of GB of keyframes, allocated by
//! the compiler's own containers, which no allocator bound reaches), so those sizes are
//! refused here with their limit. The limits are orders of magnitude beyond what a
//! legged robot needs. Not a validator: a document this scan cannot read is left to
//! MuJoCo's own parser and its message.

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};

/// The `<size>` counts MuJoCo 2.2 reads and the largest value each may have.
const SIZE_LIMITS: [(&str, f64); 13] = [
    ("njmax", 1e6),
    ("nconmax", 1e6),
    ("nstack", 1e8),
    ("nuserdata", 1e7),
    ("nkey", 1e4),
    ("nuser_body", 1e3),
    ("nuser_jnt", 1e3),
    ("nuser_geom", 1e3),
    ("nuser_site", 1e3),
    ("nuser_cam", 1e3),
    ("nuser_tendon", 1e3),
    ("nuser_actuator", 1e3),
    ("nuser_sensor", 1e3),
];

/// How deep `<body>` elements may nest (MuJoCo's compiler and engine recurse over the
/// tree and run out of stack far below 10 000).
pub(crate) const MAX_BODY_DEPTH: usize = 1000;

/// The first thing `xml` asks beyond a limit, as one sentence; None when nothing does
/// (or when the scan cannot read the document: MuJoCo's parser then says why).
pub(crate) fn excess(xml: &str) -> Option<String> {
    let mut reader = Reader::from_str(xml);
    let mut depth = 0usize;
    loop {
        match reader.read_event() {
            Ok(Event::Start(e)) => {
                if let Some(m) = size_excess(&e) {
                    return Some(m);
                }
                if e.local_name().as_ref() == "body" {
                    depth += 1;
                    if depth > MAX_BODY_DEPTH {
                        return Some(format!(
                            "bodies nested more than {MAX_BODY_DEPTH} deep (at most {MAX_BODY_DEPTH})"
                        ));
                    }
                }
            }
            Ok(Event::Empty(e)) => {
                if let Some(m) = size_excess(&e) {
                    return Some(m);
                }
            }
            Ok(Event::End(e)) if e.local_name().as_ref() == "body" => {
                depth = depth.saturating_sub(1);
            }
            Ok(Event::Eof) | Err(_) => return None,
            Ok(_) => {}
        }
    }
}

fn size_excess(e: &BytesStart) -> Option<String> {
    if e.local_name().as_ref() != "size" {
        return None;
    }
    for a in e.attributes().flatten() {
        let key = a.key.local_name().as_ref().to_string();
        let Some(&(_, limit)) = SIZE_LIMITS.iter().find(|(k, _)| *k == key) else {
            continue;
        };
        // Unescaped, as MuJoCo's parser reads it: `&#49;00000000` is 100000000 (MuJoCo 2.2
        // then threw std::bad_alloc, which the shim catches; MuJoCo 4.2 spends minutes
        // making the keyframes one by one).
        let Ok(value) = a.normalized_value(quick_xml::XmlVersion::default()) else {
            continue;
        };
        let Ok(n) = value.trim().parse::<f64>() else {
            continue;
        };
        if n > limit {
            return Some(format!(
                "<size {key}=\"{}\"> is beyond the limit {limit}",
                value.trim()
            ));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_nesting_beyond_their_limits_are_named() {
        assert_eq!(excess("<mujoco><size nkey=\"10\"/></mujoco>"), None);
        let m = excess("<mujoco><size njmax=\"10\" nkey=\"100000000\"/></mujoco>").unwrap();
        assert!(m.contains("nkey") && m.contains("10000"), "{m}");
        let deep = format!(
            "<mujoco><worldbody>{}{}</worldbody></mujoco>",
            "<body>".repeat(MAX_BODY_DEPTH + 1),
            "</body>".repeat(MAX_BODY_DEPTH + 1)
        );
        assert!(excess(&deep).unwrap().contains("nested"));
        let wide = format!(
            "<mujoco><worldbody>{}</worldbody></mujoco>",
            "<body></body>".repeat(MAX_BODY_DEPTH + 1)
        );
        assert_eq!(excess(&wide), None);
        // Not XML: left to MuJoCo.
        assert_eq!(excess("<mujoco><size nkey="), None);
        // A count behind a character reference is the same count.
        let m = excess("<mujoco><size nkey=\"&#49;00000000\"/></mujoco>").unwrap();
        assert!(m.contains("nkey") && m.contains("100000000"), "{m}");
    }
}
