//! The schematic hand model of GraspDB14 (paper §4.1, Fig. 4): the database's default
//! skeleton (`default.xmlskel`) and its forward kinematics, computed as the database's own
//! tools compute joint positions from the 23 CyberGlove angles (docs/method.md §2).
//!
//! Conventions (the tools'):
//! - Rest pose: a flat right hand in the x/y plane, wrist (root) at the origin, fingers
//!   along −y, thumb towards +x, z = 0; positions in mm.
//! - Local frames: every joint starts from the identity and turns about z by
//!   `sign(q_z)·asin|q|` with `q = b × ŷ`, `b` the unit bone from its parent. So local y
//!   lies on the bone's line (for these −y-pointing bones it points back to the parent)
//!   and local x, the flexion axis, is close to +x. th-tmc takes the root's frame; the
//!   root's is the identity. Local x = flexion, y = roll ("pron"), z = abduction.
//! - Each sensor value rotates the **descendants** of its joint (positions and frames, not
//!   the joint's own frame) about the joint's current local axis through the joint's
//!   current position by the **negated** value, right-hand rule. Flexion is stored
//!   negative, so a flexed finger moves to −z, the palmar side.
//! - Order: sensor order ([`SENSOR_TO_JOINT`]): per chain the flexions (thumb roll
//!   first), then that chain's MCP abduction; the wrist flexion, then abduction, last.
//!   I-AA and P-Arch are not applied; MI-AA abducts the index (the middle never abducts).
//! - [`WristMode::Full`] applies the wrist rotations, [`WristMode::FixedRoot`] skips them.
use crate::io::graspdb14::{ParseError, MAX_TEXT_BYTES, N_SENSORS};

/// Joints of the GraspDB14 skeleton: the root, 4 thumb joints and 5 per finger.
pub const N_JOINTS: usize = 25;

/// Joint names in skeleton (depth-first) order.
pub const JOINT_NAMES: [&str; N_JOINTS] = [
    "root", "th-tmc", "th-mcp", "th-ip", "th-tip", "if-cmc", "if-mcp", "if-pip", "if-dip",
    "if-tip", "mf-cmc", "mf-mcp", "mf-pip", "mf-dip", "mf-tip", "rf-cmc", "rf-mcp", "rf-pip",
    "rf-dip", "rf-tip", "lf-cmc", "lf-mcp", "lf-pip", "lf-dip", "lf-tip",
];

/// Index of the root (wrist) joint.
pub const ROOT: usize = 0;

/// Feature joints of paper §4.1: th-tip, if-dip, mf-dip, rf-dip, lf-dip.
pub const FEATURE_JOINTS: [usize; 5] = [4, 8, 13, 18, 23];

/// Parent of each joint in [`JOINT_NAMES`] order (`None` for the root).
pub const PARENTS: [Option<usize>; N_JOINTS] = [
    None,
    Some(0),
    Some(1),
    Some(2),
    Some(3),
    Some(0),
    Some(5),
    Some(6),
    Some(7),
    Some(8),
    Some(0),
    Some(10),
    Some(11),
    Some(12),
    Some(13),
    Some(0),
    Some(15),
    Some(16),
    Some(17),
    Some(18),
    Some(0),
    Some(20),
    Some(21),
    Some(22),
    Some(23),
];

/// Rest positions of `default.xmlskel`, mm, root frame (docs/method.md §2 table).
pub const DEFAULT_REST_MM: [[f64; 3]; N_JOINTS] = [
    [0.0, 0.0, 0.0],
    [27.0, -31.0, 0.0],
    [51.0, -71.0, 0.0],
    [67.0, -98.0, 0.0],
    [81.0, -121.0, 0.0],
    [14.0, -35.0, 0.0],
    [22.0, -105.0, 0.0],
    [27.0, -145.0, 0.0],
    [30.0, -167.0, 0.0],
    [33.0, -187.0, 0.0],
    [0.0, -37.0, 0.0],
    [0.0, -104.0, 0.0],
    [0.0, -151.0, 0.0],
    [0.0, -179.0, 0.0],
    [0.0, -200.0, 0.0],
    [-11.0, -36.0, 0.0],
    [-18.0, -97.0, 0.0],
    [-23.0, -140.0, 0.0],
    [-26.0, -166.0, 0.0],
    [-28.0, -189.0, 0.0],
    [-18.0, -32.0, 0.0],
    [-33.0, -86.0, 0.0],
    [-42.0, -119.0, 0.0],
    [-47.0, -136.0, 0.0],
    [-53.0, -156.0, 0.0],
];

/// Local axis a sensor rotates about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Local x: flexion/extension.
    Flex,
    /// Local y: roll along the bone ("pron").
    Roll,
    /// Local z: abduction/adduction.
    Abd,
}

impl Axis {
    fn column(self) -> usize {
        match self {
            Axis::Flex => 0,
            Axis::Roll => 1,
            Axis::Abd => 2,
        }
    }
}

/// Sensor → (joint, axis), in the order the rotations are applied (docs/method.md §2; the
/// database tools' map). `None`: I-AA (never measured) and P-Arch (off in the tools).
pub const SENSOR_TO_JOINT: [Option<(usize, Axis)>; N_SENSORS] = [
    Some((1, Axis::Roll)),    // T-TMCJ → th-tmc
    Some((2, Axis::Flex)),    // T-MCPJ → th-mcp
    Some((3, Axis::Flex)),    // T-IPJ → th-ip
    Some((2, Axis::Abd)),     // TI-AA → th-mcp
    Some((6, Axis::Flex)),    // I-MCPJ
    Some((7, Axis::Flex)),    // I-PIPJ
    Some((8, Axis::Flex)),    // I-DIPJ
    None,                     // I-AA
    Some((11, Axis::Flex)),   // M-MCPJ
    Some((12, Axis::Flex)),   // M-PIPJ
    Some((13, Axis::Flex)),   // M-DIPJ
    Some((6, Axis::Abd)),     // MI-AA → if-mcp
    Some((16, Axis::Flex)),   // R-MCPJ
    Some((17, Axis::Flex)),   // R-PIPJ
    Some((18, Axis::Flex)),   // R-DIPJ
    Some((16, Axis::Abd)),    // RM-AA → rf-mcp
    Some((21, Axis::Flex)),   // L-MCPJ
    Some((22, Axis::Flex)),   // L-PIPJ
    Some((23, Axis::Flex)),   // L-DIPJ
    Some((21, Axis::Abd)),    // LR-AA → lf-mcp
    None,                     // P-Arch
    Some((ROOT, Axis::Flex)), // W-FE
    Some((ROOT, Axis::Abd)),  // W-AA
];

/// Whether the wrist rotations (W-FE, W-AA) are applied (the tools offer both; the
/// paper does not say which it used).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WristMode {
    /// Wrist flexion and abduction rotate the whole hand about the root (default).
    #[default]
    Full,
    /// The wrist sensors are ignored: the hand stays in the root's frame.
    FixedRoot,
}

type Vec3 = [f64; 3];
/// 3×3 matrix stored by columns: `m[c]` is column `c` (a local frame's axis `c`).
type Mat3 = [Vec3; 3];

const IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: Vec3) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Rotation matrix (rows) about unit axis `u` by `angle`, right-hand rule (Rodrigues).
fn rotation(u: Vec3, angle: f64) -> [Vec3; 3] {
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    let [x, y, z] = u;
    [
        [c + t * x * x, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, c + t * y * y, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, c + t * z * z],
    ]
}

fn apply(r: &[Vec3; 3], v: Vec3) -> Vec3 {
    [
        r[0][0] * v[0] + r[0][1] * v[1] + r[0][2] * v[2],
        r[1][0] * v[0] + r[1][1] * v[1] + r[1][2] * v[2],
        r[2][0] * v[0] + r[2][1] * v[1] + r[2][2] * v[2],
    ]
}

/// The GraspDB14 hand: rest positions, parents and local frames, ready for forward
/// kinematics (paper Fig. 4).
#[derive(Debug, Clone, PartialEq)]
pub struct HandModel {
    rest_mm: [Vec3; N_JOINTS],
    parents: [Option<usize>; N_JOINTS],
    frames: [Mat3; N_JOINTS],
    /// Bit `d` of `descendants[j]` is set when joint `d` lies below joint `j`.
    descendants: [u32; N_JOINTS],
    /// Bit `j` of `frames_read_after[s]` is set when a sensor after `s` turns about joint
    /// `j`'s frame: only those frames need carrying along (positions always are).
    frames_read_after: [u32; N_SENSORS],
}

impl HandModel {
    /// The database's default skeleton (`default.xmlskel`), built in.
    pub fn graspdb14_default() -> HandModel {
        // The built-in positions have no zero-length bone, so this cannot fail.
        HandModel::from_rest_mm(DEFAULT_REST_MM).unwrap_or_else(|_| unreachable!())
    }

    /// A model with the standard topology ([`PARENTS`]) and the given rest positions
    /// (mm, root frame; the root is moved to the origin). Fails on a zero-length bone.
    pub fn from_rest_mm(rest_mm: [Vec3; N_JOINTS]) -> Result<HandModel, String> {
        let origin = rest_mm[ROOT];
        let rest_mm = rest_mm.map(|p| sub(p, origin));
        let mut frames = [IDENTITY; N_JOINTS];
        for j in 0..N_JOINTS {
            let Some(p) = PARENTS[j] else { continue };
            let bone = sub(rest_mm[j], rest_mm[p]);
            let len = norm(bone);
            if len <= 1e-9 || !len.is_finite() {
                return Err(format!(
                    "joint {} has a zero-length bone from {}",
                    JOINT_NAMES[j], JOINT_NAMES[p]
                ));
            }
            let b = bone.map(|v| v / len);
            // q = b × ŷ = (−b_z, 0, b_x); angle = sign(q_z)·asin|q| (the tools' fix_llc).
            let q_norm = (b[2] * b[2] + b[0] * b[0]).sqrt().min(1.0);
            let angle = if b[0] < 0.0 {
                -q_norm.asin()
            } else {
                q_norm.asin()
            };
            let (s, c) = angle.sin_cos();
            frames[j] = [[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]];
        }
        frames[1] = frames[ROOT]; // th-tmc takes the root's frame
        let mut descendants = [0u32; N_JOINTS];
        for (d, &parent) in PARENTS.iter().enumerate() {
            let mut a = parent;
            while let Some(j) = a {
                descendants[j] |= 1 << d;
                a = PARENTS[j];
            }
        }
        let mut frames_read_after = [0u32; N_SENSORS];
        for s in (0..N_SENSORS - 1).rev() {
            let next = SENSOR_TO_JOINT[s + 1].map_or(0, |(j, _)| 1u32 << j);
            frames_read_after[s] = frames_read_after[s + 1] | next;
        }
        Ok(HandModel {
            rest_mm,
            parents: PARENTS,
            frames,
            descendants,
            frames_read_after,
        })
    }

    /// Reads a `.xmlskel` skeleton (the database tools' format: nested `<joint>` elements
    /// with `<name>` and absolute `<position>` in mm). It must hold exactly the 25 joints
    /// of [`JOINT_NAMES`] nested as in [`PARENTS`]; limits are ignored.
    pub fn from_xmlskel(name: &str, text: &str) -> Result<HandModel, ParseError> {
        xmlskel::parse(name, text)
    }

    /// Parent of each joint (`None` for the root), for drawing bones.
    pub fn parents(&self) -> &[Option<usize>] {
        &self.parents
    }

    /// Rest positions, one `[x, y, z]` per joint, mm, root at the origin.
    pub fn rest_positions_mm(&self) -> &[[f64; 3]] {
        &self.rest_mm
    }

    /// Length of the bone from joint `j`'s parent to `j`, mm (0 for the root or `j` out of range).
    pub fn bone_length_mm(&self, j: usize) -> f64 {
        match self.parents.get(j).copied().flatten() {
            Some(p) => norm(sub(self.rest_mm[j], self.rest_mm[p])),
            None => 0.0,
        }
    }

    /// One frame: [`N_SENSORS`] sensor angles (rad) → joint positions, `N_JOINTS * 3` mm
    /// in the root (wrist) frame, joint-major `[x, y, z]`. Missing sensor values count as
    /// 0; extra values are ignored; `out_mm` receives as many coordinates as fit.
    pub fn joint_positions_mm(&self, angles_rad: &[f64], mode: WristMode, out_mm: &mut [f64]) {
        let mut pos = self.rest_mm;
        let mut frames = self.frames;
        for (s, step) in SENSOR_TO_JOINT.iter().enumerate() {
            let Some((j, axis)) = *step else { continue };
            if j == ROOT && mode == WristMode::FixedRoot {
                continue;
            }
            let value = angles_rad.get(s).copied().unwrap_or(0.0);
            if value == 0.0 {
                continue;
            }
            let r = rotation(frames[j][axis.column()], -value);
            let centre = pos[j];
            let mut mask = self.descendants[j];
            while mask != 0 {
                let d = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let rel = apply(&r, sub(pos[d], centre));
                pos[d] = [rel[0] + centre[0], rel[1] + centre[1], rel[2] + centre[2]];
            }
            let mut mask = self.descendants[j] & self.frames_read_after[s];
            while mask != 0 {
                let d = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                frames[d] = frames[d].map(|col| apply(&r, col));
            }
        }
        for (o, v) in out_mm.iter_mut().zip(pos.iter().flatten()) {
            *o = *v;
        }
    }
}

/// All frames: `angles_rad` frame-major `n_frames * N_SENSORS` (rad; a trailing partial
/// frame is ignored) → frame-major `n_frames * N_JOINTS * 3` joint positions, mm, root frame.
pub fn trial_joint_positions_mm(
    model: &HandModel,
    angles_rad: &[f64],
    mode: WristMode,
) -> Vec<f64> {
    let n_frames = angles_rad.len() / N_SENSORS;
    let mut out = vec![0.0; n_frames * N_JOINTS * 3];
    for (frame, dst) in angles_rad
        .chunks_exact(N_SENSORS)
        .zip(out.chunks_exact_mut(N_JOINTS * 3))
    {
        model.joint_positions_mm(frame, mode, dst);
    }
    out
}

/// A tiny reader for the `.xmlskel` format: elements, text, comments; no attributes needed.
mod xmlskel {
    use super::{HandModel, Vec3, JOINT_NAMES, MAX_TEXT_BYTES, N_JOINTS, PARENTS};
    use crate::io::graspdb14::ParseError;

    struct Joint {
        name: Option<String>,
        position: Option<Vec3>,
        parent: Option<usize>,
        line: usize,
    }

    pub(super) fn parse(file: &str, text: &str) -> Result<HandModel, ParseError> {
        // (offset, line there) of the last query: joints are met in order, so counting
        // from there keeps line numbers O(n) in total (a skeleton of 3000 joints stays fast).
        let mark = std::cell::Cell::new((0usize, 1usize));
        let line_at = |offset: usize| {
            let (mut from, mut line) = mark.get();
            if offset < from {
                (from, line) = (0, 1);
            }
            line += text.get(from..offset).map_or(0, |t| t.matches('\n').count());
            mark.set((offset, line));
            line
        };
        let err = |offset: usize, msg: String| ParseError {
            file: file.to_string(),
            line: Some(line_at(offset)),
            message: msg,
        };
        if text.len() > MAX_TEXT_BYTES {
            return Err(ParseError {
                file: file.to_string(),
                line: None,
                message: format!(
                    "file is {} bytes; the limit is {MAX_TEXT_BYTES}",
                    text.len()
                ),
            });
        }
        let mut elements: Vec<&str> = Vec::new();
        let mut joints: Vec<Joint> = Vec::new();
        let mut open_joints: Vec<usize> = Vec::new();
        let mut at = 0usize;
        while at < text.len() {
            let rest = &text[at..];
            let Some(lt) = rest.find('<') else {
                text_node(rest, at, &elements, &mut joints, &open_joints, &err)?;
                break;
            };
            text_node(&rest[..lt], at, &elements, &mut joints, &open_joints, &err)?;
            let tag_at = at + lt;
            let tag = &text[tag_at..];
            let (close, skip) = if tag.starts_with("<!--") {
                ("-->", true)
            } else if tag.starts_with("<?") {
                ("?>", true)
            } else if tag.starts_with("<!") {
                (">", true)
            } else {
                (">", false)
            };
            let Some(end) = tag.find(close) else {
                return Err(err(tag_at, "unclosed tag or comment".to_string()));
            };
            at = tag_at + end + close.len();
            if skip {
                continue;
            }
            let inner = &tag[1..end];
            let self_closing = inner.ends_with('/');
            let inner = inner.trim_end_matches('/');
            if let Some(closing) = inner.strip_prefix('/') {
                let closing = closing.trim();
                match elements.pop() {
                    Some(open) if open == closing => {}
                    Some(open) => return Err(err(tag_at, format!("</{closing}> closes <{open}>"))),
                    None => {
                        return Err(err(tag_at, format!("</{closing}> without an open element")))
                    }
                }
                if closing == "joint" {
                    if let Some(j) = open_joints.pop() {
                        let joint = &joints[j];
                        if joint.name.is_none() || joint.position.is_none() {
                            return Err(err(
                                tag_at,
                                "joint without <name> or <position>".to_string(),
                            ));
                        }
                    }
                }
                continue;
            }
            let name = inner.split_ascii_whitespace().next().unwrap_or("");
            if name.is_empty() {
                return Err(err(tag_at, "empty tag".to_string()));
            }
            if self_closing {
                continue;
            }
            if name == "joint" {
                joints.push(Joint {
                    name: None,
                    position: None,
                    parent: open_joints.last().copied(),
                    line: line_at(tag_at),
                });
                open_joints.push(joints.len() - 1);
            }
            elements.push(name);
        }
        if let Some(open) = elements.last() {
            return Err(ParseError {
                file: file.to_string(),
                line: None,
                message: format!("<{open}> is never closed"),
            });
        }
        assemble(file, &joints)
    }

    fn text_node(
        raw: &str,
        offset: usize,
        elements: &[&str],
        joints: &mut [Joint],
        open_joints: &[usize],
        err: &dyn Fn(usize, String) -> ParseError,
    ) -> Result<(), ParseError> {
        let value = raw.trim();
        if value.is_empty() {
            return Ok(());
        }
        let inside = |names: &[&str]| {
            elements.len() >= names.len() && elements[elements.len() - names.len()..] == *names
        };
        if inside(&["units", "length"]) && value != "mm" {
            return Err(err(
                offset,
                format!("length unit '{value}': only mm is supported"),
            ));
        }
        let Some(&j) = open_joints.last() else {
            return Ok(());
        };
        if inside(&["joint", "name"]) {
            joints[j].name = Some(value.to_string());
        } else if inside(&["joint", "position"]) {
            let nums: Vec<&str> = value.split_ascii_whitespace().collect();
            let mut p = [0.0; 3];
            if nums.len() != 3 {
                return Err(err(
                    offset,
                    format!("<position> needs 3 numbers, found {}", nums.len()),
                ));
            }
            for (slot, tok) in p.iter_mut().zip(&nums) {
                *slot = tok
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        err(
                            offset,
                            format!("<position> value '{tok}' is not a finite number"),
                        )
                    })?;
            }
            joints[j].position = Some(p);
        }
        Ok(())
    }

    fn assemble(file: &str, joints: &[Joint]) -> Result<HandModel, ParseError> {
        let fail = |line: Option<usize>, message: String| ParseError {
            file: file.to_string(),
            line,
            message,
        };
        let index_of = |n: &str| JOINT_NAMES.iter().position(|&k| k == n);
        let mut rest: [Option<Vec3>; N_JOINTS] = [None; N_JOINTS];
        for joint in joints {
            let name = joint.name.as_deref().unwrap_or("");
            let Some(k) = index_of(name) else {
                return Err(fail(Some(joint.line), format!("unknown joint '{name}'")));
            };
            if rest[k].is_some() {
                return Err(fail(
                    Some(joint.line),
                    format!("joint '{name}' appears twice"),
                ));
            }
            let parent = joint
                .parent
                .and_then(|p| joints[p].name.as_deref())
                .and_then(index_of);
            if parent != PARENTS[k] {
                let expected = PARENTS[k].map_or("none", |p| JOINT_NAMES[p]);
                let found = joint
                    .parent
                    .and_then(|p| joints[p].name.as_deref())
                    .unwrap_or("none");
                return Err(fail(
                    Some(joint.line),
                    format!("joint '{name}' is under '{found}', expected '{expected}'"),
                ));
            }
            rest[k] = joint.position;
        }
        let mut rest_mm = [[0.0; 3]; N_JOINTS];
        for (k, slot) in rest_mm.iter_mut().enumerate() {
            *slot = rest[k]
                .ok_or_else(|| fail(None, format!("joint '{}' is missing", JOINT_NAMES[k])))?;
        }
        HandModel::from_rest_mm(rest_mm).map_err(|m| fail(None, m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fk(angles: &[(usize, f64)], mode: WristMode) -> Vec<[f64; 3]> {
        let mut a = [0.0; N_SENSORS];
        for &(s, v) in angles {
            a[s] = v;
        }
        let mut out = [0.0; N_JOINTS * 3];
        HandModel::graspdb14_default().joint_positions_mm(&a, mode, &mut out);
        out.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
    }

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        (0..3).all(|k| (a[k] - b[k]).abs() < 1e-9)
    }

    fn assert_at(p: &[[f64; 3]], joint: &str, want: [f64; 3]) {
        let j = JOINT_NAMES.iter().position(|&n| n == joint).unwrap();
        assert!(close(p[j], want), "{joint}: {:?} != {want:?}", p[j]);
    }

    const FRAC_PI_2: f64 = std::f64::consts::FRAC_PI_2;

    #[test]
    fn zero_angles_give_the_rest_pose() {
        for mode in [WristMode::Full, WristMode::FixedRoot] {
            let p = fk(&[], mode);
            for j in 0..N_JOINTS {
                assert_eq!(p[j], DEFAULT_REST_MM[j]);
            }
        }
        // Sensors that are not applied change nothing.
        assert_eq!(
            fk(&[(7, 0.8), (20, -0.9)], WristMode::Full),
            fk(&[], WristMode::Full)
        );
    }

    #[test]
    fn local_frames_follow_the_tools() {
        let m = HandModel::graspdb14_default();
        // Middle finger bones run along −y: identity frames.
        assert_eq!(m.frames[12], IDENTITY);
        // if-mcp: bone (8, −70) from if-cmc → turned by asin(8/|b|); x ≈ +x, y = −bone.
        let len = (8.0f64 * 8.0 + 70.0 * 70.0).sqrt();
        let f = m.frames[6];
        assert!(
            close(f[0], [70.0 / len, 8.0 / len, 0.0]) && close(f[1], [-8.0 / len, 70.0 / len, 0.0]),
            "{f:?}"
        );
        // th-tmc takes the root's (identity) frame.
        assert_eq!(m.frames[1], IDENTITY);
    }

    #[test]
    fn middle_mcp_flexion_folds_the_finger_to_the_palm() {
        // M-MCPJ = −π/2 (flexion, stored negative): +π/2 about x through mf-mcp.
        let p = fk(&[(8, -FRAC_PI_2)], WristMode::Full);
        assert_at(&p, "mf-mcp", [0.0, -104.0, 0.0]);
        assert_at(&p, "mf-pip", [0.0, -104.0, -47.0]);
        assert_at(&p, "mf-dip", [0.0, -104.0, -75.0]);
        assert_at(&p, "mf-tip", [0.0, -104.0, -96.0]);
        assert_at(&p, "if-pip", [27.0, -145.0, 0.0]);
        // Then M-PIPJ = −π/2 turns the distal part about the (now flexed) pip x axis.
        let p = fk(&[(8, -FRAC_PI_2), (9, -FRAC_PI_2)], WristMode::Full);
        assert_at(&p, "mf-dip", [0.0, -76.0, -47.0]);
        assert_at(&p, "mf-tip", [0.0, -55.0, -47.0]);
    }

    #[test]
    fn index_mcp_flexion_moves_its_descendants_palmar_by_their_bone_offsets() {
        let p = fk(&[(4, -FRAC_PI_2)], WristMode::Full);
        let mcp = [22.0, -105.0, 0.0];
        let len = (8.0f64 * 8.0 + 70.0 * 70.0).sqrt();
        let u = [70.0 / len, 8.0 / len, 0.0];
        for (j, rest) in [
            (7, [27.0, -145.0, 0.0]),
            (8, [30.0, -167.0, 0.0]),
            (9, [33.0, -187.0, 0.0]),
        ] {
            let v = sub(rest, mcp);
            // +90° about u in the plane: v → (u·v)u + u × v; u × v = (0, 0, u_x v_y − u_y v_x).
            let along = u[0] * v[0] + u[1] * v[1];
            let z = u[0] * v[1] - u[1] * v[0];
            let want = [mcp[0] + along * u[0], mcp[1] + along * u[1], z];
            assert!(
                close(p[j], want),
                "{}: {:?} != {want:?}",
                JOINT_NAMES[j],
                p[j]
            );
            assert!(z < -39.0, "palmar side");
        }
        assert_at(&p, "mf-dip", [0.0, -179.0, 0.0]);
    }

    #[test]
    fn wrist_flexion_moves_everything_unless_the_root_is_fixed() {
        // W-FE = −π/2: +π/2 about x through the root: (x, y, 0) → (x, 0, y).
        let p = fk(&[(21, -FRAC_PI_2)], WristMode::Full);
        assert_at(&p, "root", [0.0, 0.0, 0.0]);
        for j in 1..N_JOINTS {
            let [x, y, _] = DEFAULT_REST_MM[j];
            assert!(close(p[j], [x, 0.0, y]), "{}", JOINT_NAMES[j]);
        }
        assert_eq!(
            fk(&[(21, -FRAC_PI_2)], WristMode::FixedRoot),
            fk(&[], WristMode::Full)
        );
        // W-AA = π/2: −π/2 about z: (x, y) → (y, −x).
        let p = fk(&[(22, FRAC_PI_2)], WristMode::Full);
        assert_at(&p, "mf-tip", [-200.0, 0.0, 0.0]);
        // Wrist flexion happens after the fingers: a flexed middle finger is carried along.
        let p = fk(&[(8, -FRAC_PI_2), (21, -FRAC_PI_2)], WristMode::Full);
        assert_at(&p, "mf-tip", [0.0, 96.0, -104.0]);
    }

    #[test]
    fn thumb_roll_turns_the_thumb_about_y_through_th_tmc() {
        // T-TMCJ = −π/2: +π/2 about y through (27, −31, 0): (dx, dy, 0) → (0, dy, −dx).
        let p = fk(&[(0, -FRAC_PI_2)], WristMode::Full);
        assert_at(&p, "th-tmc", [27.0, -31.0, 0.0]);
        assert_at(&p, "th-mcp", [27.0, -71.0, -24.0]);
        assert_at(&p, "th-tip", [27.0, -121.0, -54.0]);
        assert_at(&p, "if-tip", [33.0, -187.0, 0.0]);
    }

    #[test]
    fn thumb_abduction_uses_the_mcp_axis_unturned_by_its_own_flexion() {
        // T-MCPJ = −π/2 about th-mcp's x, then TI-AA = −π/2 about th-mcp's z (still +z).
        let p = fk(&[(1, -FRAC_PI_2), (3, -FRAC_PI_2)], WristMode::Full);
        let l = (24.0f64 * 24.0 + 40.0 * 40.0).sqrt();
        let u = [40.0 / l, 24.0 / l];
        let v = [16.0, -27.0];
        let along = u[0] * v[0] + u[1] * v[1];
        let flexed = [along * u[0], along * u[1], u[0] * v[1] - u[1] * v[0]];
        let want = [51.0 - flexed[1], -71.0 + flexed[0], flexed[2]];
        assert_at(&p, "th-ip", want);
        assert!((want[0] - 51.0882).abs() < 1e-3 && (want[2] + 31.384).abs() < 1e-3);
    }

    #[test]
    fn bone_lengths_are_preserved() {
        let m = HandModel::graspdb14_default();
        let angles: Vec<f64> = (0..N_SENSORS * 50)
            .map(|i| ((i * 37 % 101) as f64 / 50.0 - 1.0) * 1.5)
            .collect();
        for mode in [WristMode::Full, WristMode::FixedRoot] {
            let all = trial_joint_positions_mm(&m, &angles, mode);
            assert_eq!(all.len(), 50 * N_JOINTS * 3);
            for frame in all.chunks_exact(N_JOINTS * 3) {
                for j in 1..N_JOINTS {
                    let p = PARENTS[j].unwrap();
                    let d = norm(sub(
                        [frame[3 * j], frame[3 * j + 1], frame[3 * j + 2]],
                        [frame[3 * p], frame[3 * p + 1], frame[3 * p + 2]],
                    ));
                    assert!((d - m.bone_length_mm(j)).abs() < 1e-9);
                }
            }
        }
    }

    /// The tools' procedure, literally: quaternions `q p q⁻¹`, every descendant's position
    /// and frame rotated at every step, descendants found by walking the parents.
    fn oracle(angles: &[f64], mode: WristMode) -> Vec<[f64; 3]> {
        type Quat = [f64; 4];
        let mul = |a: Quat, b: Quat| -> Quat {
            [
                a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
                a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
                a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
                a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
            ]
        };
        let turn = |q: Quat, v: [f64; 3]| -> [f64; 3] {
            let r = mul(mul(q, [0.0, v[0], v[1], v[2]]), [q[0], -q[1], -q[2], -q[3]]);
            [r[1], r[2], r[3]]
        };
        let m = HandModel::graspdb14_default();
        let mut pos = m.rest_mm.to_vec();
        let mut frames = m.frames.to_vec();
        let below = |d: usize, j: usize| {
            let mut a = PARENTS[d];
            while let Some(k) = a {
                if k == j {
                    return true;
                }
                a = PARENTS[k];
            }
            false
        };
        for (s, step) in SENSOR_TO_JOINT.iter().enumerate() {
            let Some((j, axis)) = *step else { continue };
            if j == ROOT && mode == WristMode::FixedRoot {
                continue;
            }
            let u = frames[j][axis.column()];
            let half = -angles[s] / 2.0;
            let q = [
                half.cos(),
                u[0] * half.sin(),
                u[1] * half.sin(),
                u[2] * half.sin(),
            ];
            let centre = pos[j];
            for d in (0..N_JOINTS).filter(|&d| below(d, j)) {
                let r = turn(q, sub(pos[d], centre));
                pos[d] = [r[0] + centre[0], r[1] + centre[1], r[2] + centre[2]];
                frames[d] = frames[d].map(|c| turn(q, c));
            }
        }
        pos
    }

    #[test]
    fn matches_the_tools_procedure_on_random_poses() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        for _ in 0..300 {
            let mut a = [0.0; N_SENSORS];
            for v in a.iter_mut() {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                *v = (state % 4001) as f64 / 1000.0 - 2.0;
            }
            for mode in [WristMode::Full, WristMode::FixedRoot] {
                let want = oracle(&a, mode);
                let mut out = [0.0; N_JOINTS * 3];
                HandModel::graspdb14_default().joint_positions_mm(&a, mode, &mut out);
                for j in 0..N_JOINTS {
                    assert!(
                        close([out[3 * j], out[3 * j + 1], out[3 * j + 2]], want[j]),
                        "{a:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn short_input_and_output_do_not_panic() {
        let m = HandModel::graspdb14_default();
        let mut out = [f64::NAN; 7];
        m.joint_positions_mm(&[0.3], WristMode::Full, &mut out);
        assert_eq!(&out[..3], &[0.0, 0.0, 0.0]);
        assert_eq!(
            trial_joint_positions_mm(&m, &[0.0; N_SENSORS + 5], WristMode::Full).len(),
            N_JOINTS * 3
        );
        assert_eq!(m.bone_length_mm(99), 0.0);
    }

    const SKEL: &str = "<skeleton><units><length>mm</length></units>
<joint><name>root</name><position>0 0 0</position>
 <joint><name>th-tmc</name><position>27 -31 0</position><joint><name>th-mcp</name><position>51 -71 0</position><joint><name>th-ip</name><position>67 -98 0</position><joint><name>th-tip</name><position>81 -121 0</position></joint></joint></joint></joint>
 <joint><name>if-cmc</name><position>14 -35 0</position><joint><name>if-mcp</name><position>22 -105 0</position><joint><name>if-pip</name><position>27 -145 0</position><joint><name>if-dip</name><position>30 -167 0</position><joint><name>if-tip</name><position>33 -187 0</position></joint></joint></joint></joint></joint>
 <joint><name>mf-cmc</name><position>0 -37 0</position><joint><name>mf-mcp</name><position>0 -104 0</position><joint><name>mf-pip</name><position>0 -151 0</position><joint><name>mf-dip</name><position>0 -179 0</position><joint><name>mf-tip</name><position>0 -200 0</position></joint></joint></joint></joint></joint>
 <joint><name>rf-cmc</name><position>-11 -36 0</position><joint><name>rf-mcp</name><position>-18 -97 0</position><joint><name>rf-pip</name><position>-23 -140 0</position><joint><name>rf-dip</name><position>-26 -166 0</position><joint><name>rf-tip</name><position>-28 -189 0</position></joint></joint></joint></joint></joint>
 <joint><name>lf-cmc</name><position>-18 -32 0</position><joint><name>lf-mcp</name><position>-33 -86 0</position><joint><name>lf-pip</name><position>-42 -119 0</position><joint><name>lf-dip</name><position>-47 -136 0</position><joint><name>lf-tip</name><position>-53 -156 0</position></joint></joint></joint></joint></joint>
</joint></skeleton>";

    #[test]
    fn xmlskel_reads_the_default_layout_and_reports_problems() {
        let m = HandModel::from_xmlskel("s.xmlskel", SKEL).unwrap();
        assert_eq!(m, HandModel::graspdb14_default());
        let moved = SKEL.replace(
            "<position>0 0 0</position>",
            "<position>10 10 10</position>",
        );
        assert_eq!(
            HandModel::from_xmlskel("s", &moved)
                .unwrap()
                .rest_positions_mm()[4],
            [71.0, -131.0, -10.0]
        );
        let cases = [
            (
                SKEL.replace("mm</length>", "cm</length>"),
                Some(1),
                "only mm",
            ),
            (
                SKEL.replace("27 -31 0", "27 -31"),
                Some(3),
                "needs 3 numbers, found 2",
            ),
            (
                SKEL.replace("27 -31 0", "27 x 0"),
                Some(3),
                "'x' is not a finite number",
            ),
            (
                SKEL.replace("<name>if-tip</name>", "<name>if-nail</name>"),
                Some(4),
                "unknown joint 'if-nail'",
            ),
            (
                SKEL.replace("<name>if-tip</name>", "<name>th-tip</name>"),
                Some(4),
                "'th-tip' appears twice",
            ),
            (
                SKEL.replace("</skeleton>", ""),
                None,
                "<skeleton> is never closed",
            ),
            (
                SKEL.replace("</name><position>0 -37 0", "</nome><position>0 -37 0"),
                Some(5),
                "</nome> closes <name>",
            ),
            (
                SKEL.replace("-33 -86 0", "-18 -32 0"),
                None,
                "zero-length bone",
            ),
            (
                SKEL.replacen("<joint><name>th-mcp", "<!-- unclosed", 1),
                Some(3),
                "unclosed",
            ),
        ];
        for (text, line, needle) in cases {
            let e = HandModel::from_xmlskel("s", &text).unwrap_err();
            assert_eq!(e.line, line, "{e}");
            assert!(e.message.contains(needle), "{e}");
        }
        // Swapping two tips' names puts each under the wrong chain.
        let swapped = SKEL
            .replace("<name>th-tip</name>", "<name>TMP</name>")
            .replace("<name>if-tip</name>", "<name>th-tip</name>")
            .replace("<name>TMP</name>", "<name>if-tip</name>");
        let e = HandModel::from_xmlskel("s", &swapped).unwrap_err();
        assert_eq!(
            (e.line, e.message.as_str()),
            (
                Some(3),
                "joint 'if-tip' is under 'th-ip', expected 'if-dip'"
            )
        );
    }

    #[test]
    fn xmlskel_reader_never_panics_on_mutations() {
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let alphabet = b"<>/!-? joint0.9\n";
        for _ in 0..2000 {
            let mut bytes = SKEL.as_bytes().to_vec();
            for _ in 0..(next() % 6) {
                let at = (next() as usize) % bytes.len();
                bytes[at] = alphabet[(next() as usize) % alphabet.len()];
            }
            let text = String::from_utf8_lossy(&bytes);
            let _ = HandModel::from_xmlskel("m", &text);
        }
    }
}
