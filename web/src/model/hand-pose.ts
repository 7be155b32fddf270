// Posing a skinned hand model from joint positions alone (docs/workbench.md, the 3D hand):
// the core computes where the 25 joints of the GraspDB14 skeleton are (forward kinematics of
// the hand model, paper Fig. 4); a model such as the WebXR generic hand has a bone at each of
// those joints (same order: wrist = root, then thumb, index, middle, ring, little, four or
// five joints each: WebXR "metacarpal" sits at the CMC, "phalanx-proximal" at the MCP,
// "intermediate" at the PIP, "distal" at the DIP). Each bone is put at its joint and turned
// by the rotation that takes its direction in the model's bind pose (towards its child joint)
// onto the direction the joints give now, with the roll about that direction fixed by a
// reference axis of the hand: the palm's across-the-knuckles axis for the fingers (the axis
// they flex about, never along them), the back-of-the-hand normal for the thumb. Tips have no
// child: they turn with their distal bone and keep the model's distal length (a model's tip
// joint sits inside the finger pad). Plain arrays, no renderer: the 3D view applies the result.

export type Vec3 = [number, number, number];
/** A unit quaternion `[x, y, z, w]`. */
export type Quat = [number, number, number, number];

/** The WebXR Hand Input joint names (W3C WebXR Hand Input), in the order of the core's skeleton. */
export const XR_JOINTS: readonly string[] = [
  'wrist',
  'thumb-metacarpal', 'thumb-phalanx-proximal', 'thumb-phalanx-distal', 'thumb-tip',
  ...['index', 'middle', 'ring', 'pinky'].flatMap((f) =>
    ['metacarpal', 'phalanx-proximal', 'phalanx-intermediate', 'phalanx-distal', 'tip'].map((j) => `${f}-finger-${j}`)),
];

/** Number of joints (the core's N_JOINTS). */
export const N_HAND_JOINTS = 25;
const WRIST = 0;
const TIPS = new Set([4, 9, 14, 19, 24]);
const THUMB = new Set([1, 2, 3]);
/** Index MCP, little MCP, middle MCP (skeleton order). */
const INDEX_MCP = 6, LITTLE_MCP = 21, MIDDLE_MCP = 11;

/** A model's bones in its bind pose, or a pose for it: one position and rotation per joint, one common frame. */
export interface BonePose {
  positions: Vec3[];
  quaternions: Quat[];
}

const sub = (a: Vec3, b: Vec3): Vec3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a: Vec3, b: Vec3): Vec3 => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const dot = (a: Vec3, b: Vec3): number => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a: Vec3, b: Vec3): Vec3 => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const scale = (a: Vec3, k: number): Vec3 => [a[0] * k, a[1] * k, a[2] * k];
const norm = (a: Vec3): number => Math.hypot(a[0], a[1], a[2]);
function unit(a: Vec3, fallback: Vec3): Vec3 {
  const n = norm(a);
  return n > 1e-12 ? scale(a, 1 / n) : fallback;
}

/** A 3 × 3 rotation as its three columns. */
type Basis = [Vec3, Vec3, Vec3];

/**
 * The orthonormal frame of direction `d` (first axis) and reference `ref` (second axis: its
 * part across `d`); `alt` stands in for `ref` when `ref` runs nearly along `d`.
 */
function frame(d: Vec3, ref: Vec3, alt: Vec3): Basis {
  const e1 = unit(d, [0, 0, 1]);
  let r = unit(ref, alt);
  if (Math.abs(dot(r, e1)) > 0.95) r = unit(alt, [1, 0, 0]);
  if (Math.abs(dot(r, e1)) > 0.95) r = Math.abs(e1[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
  const e2 = unit(sub(r, scale(e1, dot(r, e1))), [0, 1, 0]);
  return [e1, e2, cross(e1, e2)];
}

/** v rotated by the rotation taking basis `from` onto basis `to` (R = to · fromᵀ). */
function applyDelta(from: Basis, to: Basis, v: Vec3): Vec3 {
  const c: Vec3 = [dot(from[0], v), dot(from[1], v), dot(from[2], v)];
  return add(add(scale(to[0], c[0]), scale(to[1], c[1])), scale(to[2], c[2]));
}

/** The quaternion of the rotation taking basis `from` onto basis `to`. */
function deltaQuat(from: Basis, to: Basis): Quat {
  // Columns of R = to · fromᵀ: R e_k for the unit axes e_k.
  const c0 = applyDelta(from, to, [1, 0, 0]), c1 = applyDelta(from, to, [0, 1, 0]), c2 = applyDelta(from, to, [0, 0, 1]);
  const m00 = c0[0], m10 = c0[1], m20 = c0[2], m01 = c1[0], m11 = c1[1], m21 = c1[2], m02 = c2[0], m12 = c2[1], m22 = c2[2];
  const tr = m00 + m11 + m22;
  let q: Quat;
  if (tr > 0) {
    const s = 0.5 / Math.sqrt(tr + 1);
    q = [(m21 - m12) * s, (m02 - m20) * s, (m10 - m01) * s, 0.25 / s];
  } else if (m00 > m11 && m00 > m22) {
    const s = 2 * Math.sqrt(1 + m00 - m11 - m22);
    q = [0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s];
  } else if (m11 > m22) {
    const s = 2 * Math.sqrt(1 + m11 - m00 - m22);
    q = [(m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s];
  } else {
    const s = 2 * Math.sqrt(1 + m22 - m00 - m11);
    q = [(m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s];
  }
  const n = Math.hypot(...q);
  return [q[0] / n, q[1] / n, q[2] / n, q[3] / n];
}

/** a · b (apply b, then a). */
export function quatMultiply(a: Quat, b: Quat): Quat {
  const [ax, ay, az, aw] = a, [bx, by, bz, bw] = b;
  return [aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz];
}

/** v rotated by unit quaternion q. */
export function quatRotate(q: Quat, v: Vec3): Vec3 {
  const u: Vec3 = [q[0], q[1], q[2]];
  const t = scale(cross(u, v), 2);
  return add(add(v, scale(t, q[3])), cross(u, t));
}

/** The hand's reference axes: across the knuckles (index MCP → little MCP) and the back-of-hand normal. */
function handAxes(p: readonly Vec3[]): { across: Vec3; back: Vec3; along: Vec3 } {
  const at = (j: number): Vec3 => p[j] ?? [0, 0, 0];
  const across = unit(sub(at(LITTLE_MCP), at(INDEX_MCP)), [1, 0, 0]);
  const along = unit(sub(at(MIDDLE_MCP), at(WRIST)), [0, 0, 1]);
  return { across, along, back: unit(cross(across, along), [0, 1, 0]) };
}

/** The child joint a bone points to (the next joint of its finger; the middle MCP for the wrist), or -1 for a tip. */
function childOf(j: number): number {
  if (j === WRIST) return MIDDLE_MCP;
  return TIPS.has(j) ? -1 : j + 1;
}

/**
 * The pose of a model's bones (bind pose `bind`, one common frame, 25 bones in skeleton
 * order) that puts each bone at `joints[j]` (same frame and units) and turns it as the
 * joints turn (module doc). The result's rotations include the bind rotations.
 */
export function poseBones(bind: BonePose, joints: readonly Vec3[]): BonePose {
  const bp = bind.positions, bq = bind.quaternions;
  const at = (list: readonly Vec3[], j: number): Vec3 => list[j] ?? [0, 0, 0];
  const bAxes = handAxes(bp), cAxes = handAxes(joints);
  const positions: Vec3[] = new Array(N_HAND_JOINTS);
  const quaternions: Quat[] = new Array(N_HAND_JOINTS);
  const frames: { from: Basis; to: Basis }[] = new Array(N_HAND_JOINTS);
  for (let j = 0; j < N_HAND_JOINTS; j++) {
    const child = childOf(j);
    let from: Basis, to: Basis;
    if (child < 0) {
      // A tip turns with its distal bone and keeps the model's distal length.
      const parent = frames[j - 1] ?? { from: frame([0, 0, 1], [1, 0, 0], [0, 1, 0]), to: frame([0, 0, 1], [1, 0, 0], [0, 1, 0]) };
      ({ from, to } = parent);
      positions[j] = add(at(positions, j - 1), applyDelta(from, to, sub(at(bp, j), at(bp, j - 1))));
    } else {
      const thumb = THUMB.has(j);
      const refB = thumb ? bAxes.back : bAxes.across, refC = thumb ? cAxes.back : cAxes.across;
      const altB = thumb ? bAxes.across : bAxes.back, altC = thumb ? cAxes.across : cAxes.back;
      from = frame(sub(at(bp, child), at(bp, j)), refB, altB);
      to = frame(sub(at(joints, child), at(joints, j)), refC, altC);
      positions[j] = at(joints, j);
    }
    frames[j] = { from, to };
    quaternions[j] = quatMultiply(deltaQuat(from, to), bq[j] ?? [0, 0, 0, 1]);
  }
  return { positions, quaternions };
}

/** Sum of the bone lengths wrist → middle MCP → PIP → DIP: a hand's size, to scale a model to a skeleton. */
export function middleFingerLength(p: readonly Vec3[]): number {
  let n = 0;
  const chain = [WRIST, MIDDLE_MCP, MIDDLE_MCP + 1, MIDDLE_MCP + 2];
  for (let k = 1; k < chain.length; k++) n += norm(sub(p[chain[k] ?? 0] ?? [0, 0, 0], p[chain[k - 1] ?? 0] ?? [0, 0, 0]));
  return n;
}
