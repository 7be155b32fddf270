// The skinned hand of the 3D view: the WebXR generic hand (`generic-hand/`, MIT, bundled:
// nothing is fetched from elsewhere), posed each frame from the joint positions the core
// computed (`model/hand-pose.ts`). The model is scaled to the skeleton (its middle finger to
// the skeleton's) and put into the scene's axes; left and right are the two bundled models,
// the left posed from the mirrored joints.
//
// Axes. The core's hand frame: x towards the thumb, y towards the wrist, z dorsal; the
// scene's: (x, z, −y) of it (`scenePosition`). The right model: fingers along −Y, thumb at
// −Z, back of the hand +X; so scene = (−Z, X, −Y) of the model. The left model is the right
// one mirrored in X, drawn in the mirrored scene: scene = (Z, −X, −Y). Both are rotations.
import { Group, Matrix4, MeshStandardMaterial, Vector3, type Bone, type Material, type Object3D, type SkinnedMesh } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { clone as cloneSkinned } from 'three/examples/jsm/utils/SkeletonUtils.js';
import { middleFingerLength, N_HAND_JOINTS, poseBones, XR_JOINTS, type BonePose, type Vec3 } from '../model/hand-pose';
import leftUrl from './generic-hand/left.glb?url';
import rightUrl from './generic-hand/right.glb?url';

/** Which hand is drawn. */
export type Handedness = 'right' | 'left';

/** Scene units per metre (the view's 1 unit = 100 mm). */
const UNITS_PER_M = 10;

/** Model axes → scene axes, per hand (module doc). */
const MODEL_TO_SCENE: Readonly<Record<Handedness, Matrix4>> = {
  right: new Matrix4().set(0, 0, -1, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 1),
  left: new Matrix4().set(0, 0, 1, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 1),
};

const loaded = new Map<Handedness, Promise<Object3D>>();

/** The bundled model of `hand` (loaded once, from the app's own files). */
function model(hand: Handedness): Promise<Object3D> {
  let p = loaded.get(hand);
  if (!p) {
    p = new GLTFLoader().loadAsync(hand === 'right' ? rightUrl : leftUrl).then((g) => g.scene);
    loaded.set(hand, p);
  }
  return p;
}

/** The skin's colour. */
export const SKIN_COLOUR = '#e2ad8f';

/** A skin material (opaque) or a translucent one (the ghost hand). */
export function skinMaterial(colour = SKIN_COLOUR, opacity = 1): MeshStandardMaterial {
  return new MeshStandardMaterial({
    color: colour, roughness: 0.62, metalness: 0,
    ...(opacity < 1 ? { transparent: true, opacity, depthWrite: false } : {}),
  });
}

/** One posable copy of a bundled hand model. */
export class MeshHand {
  /** Add this to the scene; its matrix maps the model's axes (scaled) into the scene's. */
  readonly root = new Group();
  private readonly bones: Bone[];
  private readonly bind: BonePose;
  private readonly modelLength: number;
  private readonly inverse = new Matrix4();
  private readonly toScene = new Matrix4();

  private constructor(readonly hand: Handedness, copy: Object3D, material: Material) {
    this.root.matrixAutoUpdate = false;
    this.root.add(copy);
    const bones: Bone[] = [];
    for (const name of XR_JOINTS) {
      const b = copy.getObjectByName(name) as Bone | undefined;
      if (!b) throw new Error(`the hand model has no bone ${name}`);
      bones.push(b);
    }
    this.bones = bones;
    this.bind = {
      positions: bones.map((b) => [b.position.x, b.position.y, b.position.z]),
      quaternions: bones.map((b) => [b.quaternion.x, b.quaternion.y, b.quaternion.z, b.quaternion.w]),
    };
    this.modelLength = middleFingerLength(this.bind.positions);
    copy.traverse((o) => {
      const m = o as SkinnedMesh;
      if (m.isSkinnedMesh) {
        m.material = material;
        m.frustumCulled = false; // the bones move it far from its bind-pose bounds
      }
    });
    this.inverse.copy(MODEL_TO_SCENE[hand]).invert();
  }

  /** A copy of the bundled model of `hand`, skinned with `material`. */
  static async create(hand: Handedness, material: Material): Promise<MeshHand> {
    return new MeshHand(hand, cloneSkinned(await model(hand)), material);
  }

  /**
   * Poses the hand at the 25 joints `scene` (scene units, skeleton order; the left hand's
   * already mirrored).
   */
  pose(scene: readonly Vector3[]): void {
    if (scene.length < N_HAND_JOINTS) return;
    // Joints in model axes and metres, then the scale that gives the model the skeleton's size.
    const v = new Vector3();
    const metres: Vec3[] = scene.map((p) => {
      v.copy(p).applyMatrix4(this.inverse).divideScalar(UNITS_PER_M);
      return [v.x, v.y, v.z];
    });
    const s = this.modelLength > 0 ? Math.max(0.2, Math.min(5, middleFingerLength(metres) / this.modelLength)) : 1;
    const local = metres.map((p) => [p[0] / s, p[1] / s, p[2] / s] as Vec3);
    const pose = poseBones(this.bind, local);
    this.bones.forEach((b, j) => {
      const p = pose.positions[j], q = pose.quaternions[j];
      if (p) b.position.set(p[0], p[1], p[2]);
      if (q) b.quaternion.set(q[0], q[1], q[2], q[3]);
    });
    this.toScene.copy(MODEL_TO_SCENE[this.hand]).multiply(new Matrix4().makeScale(UNITS_PER_M * s, UNITS_PER_M * s, UNITS_PER_M * s));
    this.root.matrix.copy(this.toScene);
    this.root.matrixWorldNeedsUpdate = true;
    this.root.updateMatrixWorld(true);
  }
}
