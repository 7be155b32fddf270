//! The `.xmlskel` skeleton reader (the database's `default.xmlskel`, docs/formats.md):
//! the file is read by the crate's one XML reader ([`crate::io::xml`], shared with ELAN
//! `.eaf`), then its `<joint>` elements — nested as the skeleton is, each with a `<name>`
//! and a `<position>` (three numbers, mm) — are checked against the GraspDB14 topology
//! ([`PARENTS`]). `<units><length>` must say `mm`; everything else is ignored. Errors name
//! the file, the line and the problem.
use super::{HandModel, Vec3, JOINT_NAMES, N_JOINTS, PARENTS};
use crate::io::graspdb14::{ParseError, MAX_TEXT_BYTES};
use crate::io::xml::{self, Element};

/// One `<joint>` as read: its name, position and enclosing joint (an index into the list).
struct Joint {
    name: Option<String>,
    position: Option<Vec3>,
    parent: Option<usize>,
    line: usize,
}

pub(super) fn parse(file: &str, text: &str) -> Result<HandModel, ParseError> {
    if text.len() > MAX_TEXT_BYTES {
        return Err(ParseError {
            file: file.to_string(),
            line: None,
            message: format!("file is {} bytes; the limit is {MAX_TEXT_BYTES}", text.len()),
        });
    }
    let root = xml::parse(file, text)?;
    let mut joints = Vec::new();
    walk(file, &root, None, None, None, &mut joints)?;
    assemble(file, &joints)
}

/// Reads `el` and its descendants in document order. `parent` is the name of the element
/// holding `el`; `owner` the joint whose direct child `el` is (its `<name>` and
/// `<position>` belong to it); `around` the innermost joint holding `el` at any depth (a
/// nested `<joint>` hangs under it).
fn walk(file: &str, el: &Element, parent: Option<&str>, owner: Option<usize>, around: Option<usize>, joints: &mut Vec<Joint>) -> Result<(), ParseError> {
    let err = |message: String| ParseError { file: file.to_string(), line: Some(el.line), message };
    let value = el.text.trim();
    match (el.name.as_str(), parent, owner) {
        ("length", Some("units"), _) if !value.is_empty() && value != "mm" => {
            return Err(err(format!("length unit '{value}': only mm is supported")));
        }
        ("name", _, Some(j)) if !value.is_empty() => joints[j].name = Some(value.to_string()),
        ("position", _, Some(j)) if !value.is_empty() => {
            let nums: Vec<&str> = value.split_ascii_whitespace().collect();
            if nums.len() != 3 {
                return Err(err(format!("<position> needs 3 numbers, found {}", nums.len())));
            }
            let mut p = [0.0; 3];
            for (slot, tok) in p.iter_mut().zip(&nums) {
                *slot = tok
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| err(format!("<position> value '{tok}' is not a finite number")))?;
            }
            joints[j].position = Some(p);
        }
        _ => {}
    }
    let this = (el.name == "joint").then(|| {
        joints.push(Joint { name: None, position: None, parent: around, line: el.line });
        joints.len() - 1
    });
    for child in &el.children {
        walk(file, child, Some(&el.name), this, this.or(around), joints)?;
    }
    if let Some(j) = this {
        if joints[j].name.is_none() || joints[j].position.is_none() {
            return Err(err("joint without <name> or <position>".to_string()));
        }
    }
    Ok(())
}

fn assemble(file: &str, joints: &[Joint]) -> Result<HandModel, ParseError> {
    let fail = |line: Option<usize>, message: String| ParseError { file: file.to_string(), line, message };
    let index_of = |n: &str| JOINT_NAMES.iter().position(|&k| k == n);
    let mut rest: [Option<Vec3>; N_JOINTS] = [None; N_JOINTS];
    for joint in joints {
        let name = joint.name.as_deref().unwrap_or("");
        let Some(k) = index_of(name) else {
            return Err(fail(Some(joint.line), format!("unknown joint '{name}'")));
        };
        if rest[k].is_some() {
            return Err(fail(Some(joint.line), format!("joint '{name}' appears twice")));
        }
        let parent = joint.parent.and_then(|p| joints[p].name.as_deref()).and_then(index_of);
        if parent != PARENTS[k] {
            let expected = PARENTS[k].map_or("none", |p| JOINT_NAMES[p]);
            let found = joint.parent.and_then(|p| joints[p].name.as_deref()).unwrap_or("none");
            return Err(fail(Some(joint.line), format!("joint '{name}' is under '{found}', expected '{expected}'")));
        }
        rest[k] = joint.position;
    }
    let mut rest_mm = [[0.0; 3]; N_JOINTS];
    for (k, slot) in rest_mm.iter_mut().enumerate() {
        *slot = rest[k].ok_or_else(|| fail(None, format!("joint '{}' is missing", JOINT_NAMES[k])))?;
    }
    HandModel::from_rest_mm(rest_mm).map_err(|m| fail(None, m))
}
