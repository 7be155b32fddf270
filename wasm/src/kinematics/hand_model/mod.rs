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
//! - [`WristMode::Full`] applies the wrist rotations, [`WristMode::FixedRoot`] skips them,
//!   [`WristMode::Weighted`] applies a fraction of them.
use crate::io::graspdb14::{ParseError, N_SENSORS};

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
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum WristMode {
    /// Wrist flexion and abduction rotate the whole hand about the root (default).
    #[default]
    Full,
    /// The wrist sensors are ignored: the hand stays in the root's frame.
    FixedRoot,
    /// The wrist angles multiplied by this weight (0 < w < 1: between the two above; a
    /// wrist turn moves the finger points by that fraction of its full distance).
    Weighted(f64),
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
            let weight = match mode {
                _ if j != ROOT => 1.0,
                WristMode::Full => 1.0,
                WristMode::FixedRoot => continue,
                WristMode::Weighted(w) => w,
            };
            let value = weight * angles_rad.get(s).copied().unwrap_or(0.0);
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

mod xmlskel;
#[cfg(test)]
mod tests;
