// The hand in 3D: joints as spheres and bones as cylinders (two InstancedMesh draws),
// the five feature points highlighted, drawn from the joint positions the core computed.
// Renders on demand (call `requestRender`, then `renderIfNeeded` from the frame loop).
import {
  AmbientLight, Color, CylinderGeometry, DirectionalLight, GridHelper, HemisphereLight, InstancedMesh,
  Matrix4, MeshStandardMaterial, PerspectiveCamera, Quaternion, Scene, SphereGeometry, Vector3, WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { Skeleton } from '../model/trial';

/** Scene units per millimetre: 1 unit = 100 mm. */
export const UNITS_PER_MM = 0.01;

const BACKGROUND = '#e9edf2';
const JOINT_COLOUR = '#3b4754';
const FEATURE_COLOUR = '#D55E00';
const BONE_COLOUR = '#9aa6b4';
const GHOST_COLOUR = '#0072B2';
const JOINT_RADIUS_MM = 7;
const FEATURE_RADIUS_MM = 10;
const BONE_RADIUS_MM = 5;

/** Direction from the hand towards the camera: above, in front, from the thumb side. */
const VIEW_DIRECTION = new Vector3(0.45, 0.6, 0.66).normalize();

/** True when this browser can create a WebGL2 context (three.js needs WebGL2). */
export function webgl2Available(): boolean {
  try {
    return document.createElement('canvas').getContext('webgl2') !== null;
  } catch {
    return false;
  }
}

/** Writes joint `j` of `frame` from frame-major mm positions into `out`, in scene units. */
export function scenePosition(positionsMm: Float32Array, nJoints: number, frame: number, j: number, out: Vector3): Vector3 {
  const k = (frame * nJoints + j) * 3;
  // Hand frame (x thumb side, y towards the wrist, z dorsal) → scene (y up): a proper
  // rotation, so a right hand stays a right hand: (x, y, z) → (x, z, −y).
  return out.set(positionsMm[k] ?? 0, positionsMm[k + 2] ?? 0, -(positionsMm[k + 1] ?? 0)).multiplyScalar(UNITS_PER_MM);
}

/** What {@link HandView.sample} counts in the drawing buffer. */
export interface HandSample {
  /** Pixels that differ from the background colour (hand and grid). */
  nonBackground: number;
  /** Pixels of the feature points' orange: the hand was drawn. */
  featurePixels: number;
  total: number;
  contextLost: boolean;
}

export class HandView {
  readonly canvas: HTMLCanvasElement;
  private readonly renderer: WebGLRenderer;
  private readonly scene = new Scene();
  private readonly camera = new PerspectiveCamera(38, 1, 0.01, 100);
  private readonly controls: OrbitControls;
  private readonly joints: InstancedMesh;
  private readonly bones: InstancedMesh;
  /** A second, translucent hand: another frame (chosen on the SSSM) for comparison. */
  private readonly ghostJoints: InstancedMesh;
  private readonly ghostBones: InstancedMesh;
  private readonly bonePairs: [number, number][];
  private readonly radiusMm: number[];
  private needsRender = true;
  private readonly resize: ResizeObserver;
  /** What the camera looks at and from where after a reset (the rest hand spans z 0…2). */
  private readonly home = { target: new Vector3(0, 0, 1), distance: 4 };

  /** Builds the view in `container`; throws when WebGL cannot be created. */
  constructor(private readonly container: HTMLElement, skeleton: Skeleton) {
    this.canvas = document.createElement('canvas');
    this.canvas.setAttribute('role', 'img');
    this.canvas.setAttribute('aria-label', '3D hand');
    this.canvas.className = 'hand-canvas';
    container.prepend(this.canvas);
    this.renderer = new WebGLRenderer({ canvas: this.canvas, antialias: true });
    this.renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
    this.scene.background = new Color(BACKGROUND);

    this.scene.add(new HemisphereLight('#ffffff', '#8a8f99', 1.6), new AmbientLight('#ffffff', 0.3));
    const sun = new DirectionalLight('#ffffff', 1.6);
    sun.position.set(2, 5, 3);
    this.scene.add(sun);
    const grid = new GridHelper(6, 12, '#a9b3bf', '#cdd4dc');
    grid.position.set(0, -1.2, 1);
    this.scene.add(grid);

    const n = skeleton.parents.length;
    const feature = new Set(Array.from(skeleton.featureJoints));
    this.radiusMm = Array.from({ length: n }, (_, j) => (feature.has(j) ? FEATURE_RADIUS_MM : JOINT_RADIUS_MM));
    this.bonePairs = [];
    skeleton.parents.forEach((p, j) => { if (p >= 0) this.bonePairs.push([p, j]); });

    this.joints = new InstancedMesh(new SphereGeometry(1, 20, 14), new MeshStandardMaterial({ roughness: 0.55 }), n);
    this.bones = new InstancedMesh(new CylinderGeometry(1, 1, 1, 14), new MeshStandardMaterial({ roughness: 0.7 }), this.bonePairs.length);
    for (let j = 0; j < n; j++) this.joints.setColorAt(j, new Color(feature.has(j) ? FEATURE_COLOUR : JOINT_COLOUR));
    for (let b = 0; b < this.bonePairs.length; b++) this.bones.setColorAt(b, new Color(BONE_COLOUR));
    this.joints.frustumCulled = false;
    this.bones.frustumCulled = false;
    this.joints.visible = this.bones.visible = false;
    this.scene.add(this.joints, this.bones);
    const ghost = new MeshStandardMaterial({ color: GHOST_COLOUR, roughness: 0.8, transparent: true, opacity: 0.35, depthWrite: false });
    this.ghostJoints = new InstancedMesh(this.joints.geometry, ghost, n);
    this.ghostBones = new InstancedMesh(this.bones.geometry, ghost, this.bonePairs.length);
    this.ghostJoints.frustumCulled = this.ghostBones.frustumCulled = false;
    this.ghostJoints.visible = this.ghostBones.visible = false;
    this.scene.add(this.ghostJoints, this.ghostBones);

    this.controls = new OrbitControls(this.camera, this.canvas);
    this.controls.addEventListener('change', () => this.requestRender());
    this.resetCamera();
    this.resize = new ResizeObserver(() => this.fit());
    this.resize.observe(container);
    this.fit();
  }

  private fit(): void {
    const w = Math.max(1, this.container.clientWidth), h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }

  /** Puts the camera back to the home view of the current trial. */
  resetCamera(): void {
    this.controls.target.copy(this.home.target);
    this.camera.position.copy(VIEW_DIRECTION).multiplyScalar(this.home.distance).add(this.home.target);
    this.controls.update();
    this.requestRender();
  }

  /**
   * Sets the home view so the hand is in sight over the whole trial (frame-major mm
   * positions, `nJoints` per frame: the bounding sphere of up to ~200 sampled frames),
   * and moves the camera there.
   */
  frameTrial(positionsMm: Float32Array, nJoints: number): void {
    const nFrames = Math.floor(positionsMm.length / (3 * nJoints));
    if (nFrames === 0) return;
    const step = Math.max(1, Math.floor(nFrames / 200));
    const c = new Vector3(), p = new Vector3();
    let n = 0;
    for (let f = 0; f < nFrames; f += step) for (let j = 0; j < nJoints; j++, n++) c.add(scenePosition(positionsMm, nJoints, f, j, p));
    c.divideScalar(n);
    let r = 0;
    for (let f = 0; f < nFrames; f += step) for (let j = 0; j < nJoints; j++) r = Math.max(r, scenePosition(positionsMm, nJoints, f, j, p).distanceTo(c));
    // The narrower of the vertical and the horizontal field of view must hold the sphere.
    const halfV = (this.camera.fov * Math.PI) / 360;
    const halfFov = Math.min(halfV, Math.atan(Math.tan(halfV) * this.camera.aspect));
    this.home.target.copy(c);
    this.home.distance = Math.max(1, (r + FEATURE_RADIUS_MM * UNITS_PER_MM) / Math.sin(halfFov)) * 1.05;
    this.resetCamera();
  }

  /**
   * Shows `frame` of frame-major positions (`[frame][joint][xyz]`, mm, wrist frame,
   * `nJoints` joints per frame); `null` hides the hand.
   */
  setFrame(positionsMm: Float32Array | null, nJoints: number, frame: number): void {
    const visible = this.place(this.joints, this.bones, positionsMm, nJoints, frame);
    this.canvas.setAttribute('aria-label', visible ? `3D hand, frame ${frame + 1}${this.ghostFrame !== null ? `, ghost frame ${this.ghostFrame + 1}` : ''}` : '3D hand (no trial open)');
    this.requestRender();
  }

  private ghostFrame: number | null = null;

  /** Shows `frame` as a translucent second hand (null hides it). */
  setGhost(positionsMm: Float32Array | null, nJoints: number, frame: number | null): void {
    this.ghostFrame = frame;
    this.place(this.ghostJoints, this.ghostBones, frame === null ? null : positionsMm, nJoints, frame ?? 0);
    this.requestRender();
  }

  /** Poses one hand's meshes at `frame`; false (and hidden) when there is nothing to show. */
  private place(joints: InstancedMesh, bones: InstancedMesh, positionsMm: Float32Array | null, nJoints: number, frame: number): boolean {
    const visible = positionsMm !== null && nJoints === this.radiusMm.length && (frame + 1) * nJoints * 3 <= positionsMm.length;
    joints.visible = bones.visible = visible;
    if (visible && positionsMm) {
      const m = new Matrix4(), q = new Quaternion(), a = new Vector3(), b = new Vector3(), s = new Vector3();
      const up = new Vector3(0, 1, 0);
      for (let j = 0; j < nJoints; j++) {
        const r = (this.radiusMm[j] ?? JOINT_RADIUS_MM) * UNITS_PER_MM;
        joints.setMatrixAt(j, m.compose(scenePosition(positionsMm, nJoints, frame, j, a), q.identity(), s.set(r, r, r)));
      }
      this.bonePairs.forEach(([p, j], i) => {
        scenePosition(positionsMm, nJoints, frame, p, a);
        scenePosition(positionsMm, nJoints, frame, j, b);
        const dir = b.clone().sub(a);
        const len = dir.length();
        q.setFromUnitVectors(up, len > 1e-9 ? dir.divideScalar(len) : up);
        const r = BONE_RADIUS_MM * UNITS_PER_MM;
        bones.setMatrixAt(i, m.compose(a.add(b).multiplyScalar(0.5), q, s.set(r, len, r)));
      });
      joints.instanceMatrix.needsUpdate = true;
      bones.instanceMatrix.needsUpdate = true;
    }
    return visible;
  }

  /** Marks the view for drawing on the next frame loop tick. */
  requestRender(): void {
    this.needsRender = true;
  }

  /** Draws if something changed; returns whether it drew. */
  renderIfNeeded(): boolean {
    if (!this.needsRender) return false;
    this.needsRender = false;
    this.renderer.render(this.scene, this.camera);
    return true;
  }

  /**
   * Draws now and counts the pixels that differ from the background (reads the drawing
   * buffer right after rendering, so no `preserveDrawingBuffer` is needed). For tests.
   */
  sample(): HandSample {
    this.renderer.render(this.scene, this.camera);
    const gl = this.renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    const hex = Number.parseInt(BACKGROUND.slice(1), 16);
    const [br, bgG, bb] = [(hex >> 16) & 255, (hex >> 8) & 255, hex & 255];
    let n = 0, feature = 0;
    for (let i = 0; i < px.length; i += 4) {
      const r = px[i] ?? 0, g = px[i + 1] ?? 0, b = px[i + 2] ?? 0;
      if (Math.abs(r - br) + Math.abs(g - bgG) + Math.abs(b - bb) > 24) n++;
      if (r > g + 60 && r > b + 80) feature++; // the orange of the feature points, nothing else is
    }
    return { nonBackground: n, featurePixels: feature, total: w * h, contextLost: gl.isContextLost() };
  }

  /** Releases GPU resources. */
  dispose(): void {
    this.resize.disconnect();
    this.controls.dispose();
    this.joints.geometry.dispose();
    this.bones.geometry.dispose();
    (this.ghostJoints.material as MeshStandardMaterial).dispose();
    this.renderer.dispose();
    this.canvas.remove();
  }
}
