//! Checks of the XML text that name the culprit where `urdf-rs` alone would not: well-formedness
//! with the enclosing elements, the root element, joint types, and (after `urdf-rs` fails) the
//! attributes and elements it needs.

use xml::{Element, Event, Parser};

use super::error::UrdfError;

/// Joint types `urdf-rs` reads (`spherical` is its extension).
const KNOWN_TYPES: [&str; 7] = ["revolute", "continuous", "prismatic", "fixed", "floating", "planar", "spherical"];

/// Deepest element nesting accepted (a URDF needs about six levels; `urdf-rs` recurses on depth).
const MAX_DEPTH: usize = 64;

/// Well-formed XML whose root element is `<robot>`, and a known `type` on every top-level joint.
pub(super) fn check_structure(text: &str) -> Result<(), UrdfError> {
    let mut parser = Parser::new();
    parser.feed_str(text);
    // (tag name, description) of the open elements.
    let mut open: Vec<(String, String)> = Vec::new();
    for event in parser {
        match event {
            Err(e) => {
                return Err(UrdfError::Parse(format!(
                    "line {}, column {}: {}{}",
                    e.line,
                    e.col,
                    e.msg.trim_end_matches('.'),
                    inside(&open)
                )))
            }
            Ok(Event::ElementStart(tag)) => {
                let attr = |k: &str| tag.attributes.get(&(k.to_string(), None)).cloned();
                if open.is_empty() && tag.name != "robot" {
                    return Err(UrdfError::Parse(format!("the root element is <{}>, not <robot>", tag.name)));
                }
                if open.len() == 1 && tag.name == "joint" {
                    let joint = attr("name").unwrap_or_default();
                    match attr("type") {
                        None => return Err(UrdfError::Parse(format!("joint `{joint}` has no type attribute"))),
                        Some(kind) if !KNOWN_TYPES.contains(&kind.as_str()) => {
                            return Err(UrdfError::UnknownJointType { joint, kind })
                        }
                        Some(_) => {}
                    }
                }
                let describe = match attr("name") {
                    Some(name) => format!("<{} name=\"{name}\">", tag.name),
                    None => format!("<{}>", tag.name),
                };
                if open.len() >= MAX_DEPTH {
                    return Err(UrdfError::Parse(format!(
                        "{describe} is nested deeper than {MAX_DEPTH} elements (inside {} > …)",
                        open[0].1
                    )));
                }
                open.push((tag.name, describe));
            }
            Ok(Event::ElementEnd(tag)) => {
                let Some((name, last)) = open.pop() else {
                    return Err(UrdfError::Parse(format!("closing tag </{}> without an opening tag", tag.name)));
                };
                if name != tag.name {
                    return Err(UrdfError::Parse(format!(
                        "closing tag </{}> does not match the open element {last}{}",
                        tag.name,
                        inside(&open)
                    )));
                }
                if open.is_empty() {
                    return Ok(());
                }
            }
            Ok(_) => {}
        }
    }
    match open.split_last() {
        Some(((_, last), outer)) => Err(UrdfError::Parse(format!("element {last} is not closed{}", inside(outer)))),
        None => Err(UrdfError::Parse("no <robot> element".into())),
    }
}

fn inside(open: &[(String, String)]) -> String {
    if open.is_empty() {
        String::new()
    } else {
        format!(" (inside {})", open.iter().map(|(_, d)| d.as_str()).collect::<Vec<_>>().join(" > "))
    }
}

/// After `urdf-rs` fails on a structurally valid text: the first missing or unparsable attribute
/// or element of a link or joint, named with its element; `None` if none is found.
pub(super) fn diagnose(text: &str) -> Option<String> {
    let robot: Element = text.parse().ok()?;
    for link in robot.get_children("link", None) {
        let Some(name) = link.get_attribute("name", None) else {
            return Some("a <link> has no name attribute".into());
        };
        let at = |what: String| Some(format!("link `{name}`: {what}"));
        for shape in link.get_children("visual", None).chain(link.get_children("collision", None)) {
            if let Some(e) = check_origin(shape).or_else(|| check_geometry(shape)) {
                return at(format!("<{}>: {e}", shape.name));
            }
        }
        if let Some(inertial) = link.get_child("inertial", None) {
            if let Some(e) = check_origin(inertial) {
                return at(format!("<inertial>: {e}"));
            }
            match inertial.get_child("mass", None) {
                None => return at("<inertial> has no <mass>".into()),
                Some(m) => {
                    if let Some(e) = scalar(m, "mass", "value", true) {
                        return at(e);
                    }
                }
            }
            let Some(i) = inertial.get_child("inertia", None) else {
                return at("<inertial> has no <inertia>".into());
            };
            for k in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"] {
                if let Some(e) = scalar(i, "inertia", k, true) {
                    return at(e);
                }
            }
        }
    }
    for joint in robot.get_children("joint", None) {
        let Some(name) = joint.get_attribute("name", None) else {
            return Some("a <joint> has no name attribute".into());
        };
        let at = |what: String| Some(format!("joint `{name}`: {what}"));
        for tag in ["parent", "child"] {
            match joint.get_child(tag, None) {
                None => return at(format!("no <{tag}> element")),
                Some(e) if e.get_attribute("link", None).is_none() => {
                    return at(format!("<{tag}> has no link attribute"))
                }
                Some(_) => {}
            }
        }
        if let Some(e) = check_origin(joint) {
            return at(e);
        }
        if let Some(axis) = joint.get_child("axis", None) {
            if let Some(e) = vec3(axis, "axis", "xyz", true) {
                return at(e);
            }
        }
        if let Some(limit) = joint.get_child("limit", None) {
            for (k, required) in [("lower", false), ("upper", false), ("effort", false), ("velocity", true)] {
                if let Some(e) = scalar(limit, "limit", k, required) {
                    return at(e);
                }
            }
        }
    }
    None
}

fn check_geometry(shape: &Element) -> Option<String> {
    let Some(geometry) = shape.get_child("geometry", None) else {
        return Some("no <geometry>".into());
    };
    let Some(g) = geometry.children.iter().find_map(|c| match c {
        xml::Xml::ElementNode(e) => Some(e),
        _ => None,
    }) else {
        return Some("<geometry> has no shape".into());
    };
    let tag = g.name.as_str();
    match tag {
        "box" => vec3(g, tag, "size", true),
        "sphere" => scalar(g, tag, "radius", true),
        "cylinder" | "capsule" => scalar(g, tag, "radius", true).or_else(|| scalar(g, tag, "length", true)),
        "mesh" if g.get_attribute("filename", None).is_none() => Some("<mesh> has no filename attribute".into()),
        "mesh" => vec3(g, tag, "scale", false),
        _ => Some(format!("<geometry> has an unknown shape <{tag}>")),
    }
}

fn check_origin(parent: &Element) -> Option<String> {
    let origin = parent.get_child("origin", None)?;
    vec3(origin, "origin", "xyz", false).or_else(|| vec3(origin, "origin", "rpy", false))
}

/// A number, parsed as `urdf-rs` does.
fn scalar(e: &Element, tag: &str, key: &str, required: bool) -> Option<String> {
    match e.get_attribute(key, None) {
        None if required => Some(format!("<{tag}> has no {key} attribute")),
        None => None,
        Some(v) if v.trim().parse::<f64>().is_err() => Some(format!("<{tag} {key}=\"{v}\">: not a number")),
        Some(_) => None,
    }
}

/// Three numbers separated by spaces, parsed as `urdf-rs` does.
fn vec3(e: &Element, tag: &str, key: &str, required: bool) -> Option<String> {
    match e.get_attribute(key, None) {
        None if required => Some(format!("<{tag}> has no {key} attribute")),
        None => None,
        Some(v) if v.split_whitespace().filter(|s| s.parse::<f64>().is_ok()).count() != 3 => {
            Some(format!("<{tag} {key}=\"{v}\">: not three numbers"))
        }
        Some(_) => None,
    }
}
