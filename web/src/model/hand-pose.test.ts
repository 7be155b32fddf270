import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { middleFingerLength, N_HAND_JOINTS, poseBones, quatMultiply, quatRotate, XR_JOINTS, type BonePose, type Quat, type Vec3 } from './hand-pose';

/** The bind pose of the bundled WebXR generic hand (the GLB's JSON chunk: node translations and rotations). */
function bindOf(file: string): BonePose {
  const b = readFileSync(join(dirname(fileURLToPath(import.meta.url)), '..', 'view', 'generic-hand', file));
  const len = b.readUInt32LE(12);
  const gltf = JSON.parse(b.subarray(20, 20 + len).toString('utf8')) as { nodes: { name: string; translation?: Vec3; rotation?: Quat }[] };
  const node = (name: string) => gltf.nodes.find((n) => n.name === name);
  return {
    positions: XR_JOINTS.map((n) => node(n)?.translation ?? [0, 0, 0]),
    quaternions: XR_JOINTS.map((n) => node(n)?.rotation ?? [0, 0, 0, 1]),
  };
}

/** Quaternion of a rotation by `angle` about unit `axis`. */
const axisAngle = (axis: Vec3, angle: number): Quat => {
  const n = Math.hypot(...axis), s = Math.sin(angle / 2) / n;
  return [axis[0] * s, axis[1] * s, axis[2] * s, Math.cos(angle / 2)];
};
/** Same rotation (q and −q are one rotation). */
function expectSameRotation(a: Quat, b: Quat, where: string): void {
  const d = Math.abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
  expect(d, where).toBeGreaterThan(1 - 1e-6);
}
function expectClose(a: Vec3, b: Vec3, where: string): void {
  for (let k = 0; k < 3; k++) expect(Math.abs((a[k] ?? 0) - (b[k] ?? 0)), where).toBeLessThan(1e-9);
}

describe('posing the generic hand from joint positions', () => {
  const right = bindOf('right.glb');

  it('names the 25 WebXR joints in the core skeleton’s order, all bones of the bundled models', () => {
    expect(XR_JOINTS).toHaveLength(N_HAND_JOINTS);
    expect(XR_JOINTS.slice(0, 6)).toEqual(['wrist', 'thumb-metacarpal', 'thumb-phalanx-proximal', 'thumb-phalanx-distal', 'thumb-tip', 'index-finger-metacarpal']);
    expect(XR_JOINTS[24]).toBe('pinky-finger-tip');
    for (const file of ['right.glb', 'left.glb']) {
      const bind = bindOf(file);
      expect(bind.positions.every((p) => p.some((v) => v !== 0)), `${file}: every joint found`).toBe(true);
    }
  });

  it('gives back the bind pose for the bind pose’s own joints', () => {
    const pose = poseBones(right, right.positions);
    for (let j = 0; j < N_HAND_JOINTS; j++) {
      expectClose(pose.positions[j] as Vec3, right.positions[j] as Vec3, XR_JOINTS[j] ?? '');
      expectSameRotation(pose.quaternions[j] as Quat, right.quaternions[j] as Quat, XR_JOINTS[j] ?? '');
    }
  });

  it('turns every bone by a rigid motion of the whole hand, tips included', () => {
    const q = axisAngle([0.3, -0.8, 0.5], 1.9), t: Vec3 = [0.2, -0.05, 0.4];
    const moved = right.positions.map((p) => quatRotate(q, p).map((v, k) => v + (t[k] ?? 0)) as Vec3);
    const pose = poseBones(right, moved);
    for (let j = 0; j < N_HAND_JOINTS; j++) {
      expectClose(pose.positions[j] as Vec3, moved[j] as Vec3, XR_JOINTS[j] ?? '');
      expectSameRotation(pose.quaternions[j] as Quat, quatMultiply(q, right.quaternions[j] as Quat), XR_JOINTS[j] ?? '');
    }
  });

  it('bends only the bones beyond a flexed joint, about the knuckles’ axis', () => {
    // Flex the index PIP (skeleton joint 7) by 80° about the across-the-knuckles axis.
    const p = right.positions;
    const across = [0, 1, 2].map((k) => (p[21]?.[k] ?? 0) - (p[6]?.[k] ?? 0)) as Vec3;
    const q = axisAngle(across, (80 * Math.PI) / 180);
    const pip = p[7] as Vec3;
    const bent = p.map((x, j) => (j === 8 || j === 9 ? quatRotate(q, x.map((v, k) => v - (pip[k] ?? 0)) as Vec3).map((v, k) => v + (pip[k] ?? 0)) as Vec3 : x));
    const pose = poseBones(right, bent);
    for (let j = 0; j < N_HAND_JOINTS; j++) {
      const expected = j >= 7 && j <= 9 ? quatMultiply(q, right.quaternions[j] as Quat) : (right.quaternions[j] as Quat);
      expectSameRotation(pose.quaternions[j] as Quat, expected, XR_JOINTS[j] ?? '');
    }
    expectClose(pose.positions[9] as Vec3, bent[9] as Vec3, 'the tip follows its distal bone');
  });

  it('measures a hand’s size along the middle finger', () => {
    // The GLB's wrist → middle MCP → PIP → DIP, in metres (docs: 3 cm offset + 6.27 + 4.69 + 2.75 cm less the CMC offset).
    const len = middleFingerLength(right.positions);
    expect(len).toBeGreaterThan(0.14);
    expect(len).toBeLessThan(0.17);
  });
});
