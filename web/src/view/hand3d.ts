// The hand in 3D, drawn from the joint positions the core computed: a skinned hand (the
// bundled WebXR generic hand, `hand3d-mesh.ts`) or the skeleton — joints as spheres and bones
// as cylinders (two InstancedMesh draws) — with the five feature points highlighted (in front
// of the skin when the mesh is shown); a right or a left hand (the left mirrored); a camera
// that frames the hand over the trial (or the stream) and keeps framing it as the view is
// resized until the user moves it. Renders on demand (call `requestRender`, then
// `renderIfNeeded` from the frame loop).
import {
  AmbientLight, Color, CylinderGeometry, DirectionalLight, GridHelper, HemisphereLight, InstancedMesh,
  Matrix4, MeshStandardMaterial, PerspectiveCamera, Quaternion, Scene, SphereGeometry, Vector3, WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { Skeleton } from '../model/trial';
import { MeshHand, skinMaterial, type Handedness } from './hand3d-mesh';

export type { Handedness } from './hand3d-mesh';
/** How the hand is drawn: the skinned mesh or the skeleton. */
export type HandStyle = 'mesh' | 'skeleton';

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
/** Feature points drawn over the skin (seen through it). */
const FEATURE_OVER_SKIN_MM = 5;
/** Share of the view's narrower side the framed hand may take. */
const FILL = 0.92;
/** Frames of a stream the home view holds (`frameFrame`). */
const MAX_STREAM_FRAMES = 240;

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

let software: boolean | null = null;

/**
 * True when WebGL runs on a software rasteriser (SwiftShader, llvmpipe): every pixel costs
 * CPU time there, so the view draws without multisampling (4 samples a pixel) and at one
 * pixel per CSS pixel, which keeps a large view from slowing the page and its workers.
 */
export function softwareRenderer(): boolean {
  if (software !== null) return software;
  software = false;
  try {
    const gl = document.createElement('canvas').getContext('webgl2');
    const ext = gl?.getExtension('WEBGL_debug_renderer_info');
    const name = gl ? String(gl.getParameter(ext ? ext.UNMASKED_RENDERER_WEBGL : gl.RENDERER)) : '';
    software = /swiftshader|llvmpipe|softpipe|software/i.test(name);
    gl?.getExtension('WEBGL_lose_context')?.loseContext();
  } catch {
    software = false;
  }
  return software;
}

/**
 * Writes joint `j` of `frame` from frame-major mm positions into `out`, in scene units;
 * `mirror` draws it as a left hand (the scene mirrored in x).
 */
export function scenePosition(positionsMm: Float32Array, nJoints: number, frame: number, j: number, out: Vector3, mirror = false): Vector3 {
  const k = (frame * nJoints + j) * 3;
  // Hand frame (x thumb side, y towards the wrist, z dorsal) → scene (y up): a proper
  // rotation, so a right hand stays a right hand: (x, y, z) → (x, z, −y).
  const x = positionsMm[k] ?? 0;
  return out.set(mirror ? -x : x, positionsMm[k + 2] ?? 0, -(positionsMm[k + 1] ?? 0)).multiplyScalar(UNITS_PER_MM);
}

/** True for a pixel of the skin's colour, lit or in shade (warm: red over green over blue). */
export function isSkinPixel(r: number, g: number, b: number): boolean {
  return r > 90 && r - b > 30 && r - g > 10 && r - g < 70 && g > b;
}

/** What {@link HandView.sample} counts in the drawing buffer. */
export interface HandSample {
  /** Pixels that differ from the background colour (hand and grid). */
  nonBackground: number;
  /** Pixels of the feature points' orange: the hand was drawn. */
  featurePixels: number;
  /** Pixels of the skin's colour: the mesh was drawn. */
  skinPixels: number;
  /** Box of the skin and feature pixels, fractions of the view `[left, top, right, bottom]` (null: none). */
  handBox: [number, number, number, number] | null;
  /** Share of skin pixels in each cell of an 8 × 8 grid over the view, row by row from the top. */
  skinGrid: number[];
  /** How the hand was drawn: the mesh, or the skeleton (also while the mesh is loading). */
  drawn: HandStyle;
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
  /** The feature points over the skin (mesh style): drawn last, without depth test. */
  private readonly features: InstancedMesh;
  /** A second, translucent hand: another frame (chosen on the SSSM) for comparison. */
  private readonly ghostJoints: InstancedMesh;
  private readonly ghostBones: InstancedMesh;
  private readonly bonePairs: [number, number][];
  private readonly featureJoints: number[];
  private readonly radiusMm: number[];
  private needsRender = true;
  private readonly resize: ResizeObserver;
  /** What the camera looks at and from where after a reset (the rest hand spans z 0…2). */
  private readonly home = { target: new Vector3(0, 0, 1), distance: 4 };
  /** Points the home view frames (scene units), kept to frame them again after a resize. */
  private homePoints: Vector3[] = [];
  /** The camera is at the home view (not moved by the user since). */
  private atHome = true;
  private styleShown: HandStyle = 'mesh';
  private side: Handedness = 'right';
  /** The skinned hand and its ghost, once loaded for `side`. */
  private mesh: { main: MeshHand; ghost: MeshHand } | null = null;
  private meshLoad = 0;
  /** Why the mesh could not be shown (the skeleton is drawn instead), or null. */
  meshError: string | null = null;
  /** What was shown last (drawn again after a change of style or hand). */
  private shown: { positionsMm: Float32Array; nJoints: number; frame: number } | null = null;
  private ghostShown: { positionsMm: Float32Array; nJoints: number; frame: number } | null = null;
  private ghostFrame: number | null = null;

  /** Builds the view in `container`; throws when WebGL cannot be created. */
  constructor(private readonly container: HTMLElement, skeleton: Skeleton, options: { style?: HandStyle; hand?: Handedness } = {}) {
    this.canvas = document.createElement('canvas');
    this.canvas.setAttribute('role', 'img');
    this.canvas.setAttribute('aria-label', '3D hand');
    this.canvas.className = 'hand-canvas';
    container.prepend(this.canvas);
    const soft = softwareRenderer();
    this.renderer = new WebGLRenderer({ canvas: this.canvas, antialias: !soft });
    this.renderer.setPixelRatio(soft ? 1 : Math.min(2, window.devicePixelRatio || 1));
    this.scene.background = new Color(BACKGROUND);

    this.scene.add(new HemisphereLight('#ffffff', '#8a8f99', 1.6), new AmbientLight('#ffffff', 0.3));
    const sun = new DirectionalLight('#ffffff', 1.6);
    sun.position.set(2, 5, 3);
    const fill = new DirectionalLight('#ffffff', 0.5);
    fill.position.set(-3, -1, -2);
    this.scene.add(sun, fill);
    const grid = new GridHelper(6, 12, '#a9b3bf', '#cdd4dc');
    grid.position.set(0, -1.2, 1);
    this.scene.add(grid);

    const n = skeleton.parents.length;
    this.featureJoints = Array.from(skeleton.featureJoints);
    const feature = new Set(this.featureJoints);
    this.radiusMm = Array.from({ length: n }, (_, j) => (feature.has(j) ? FEATURE_RADIUS_MM : JOINT_RADIUS_MM));
    this.bonePairs = [];
    skeleton.parents.forEach((p, j) => { if (p >= 0) this.bonePairs.push([p, j]); });

    const sphere = new SphereGeometry(1, 20, 14);
    this.joints = new InstancedMesh(sphere, new MeshStandardMaterial({ roughness: 0.55 }), n);
    this.bones = new InstancedMesh(new CylinderGeometry(1, 1, 1, 14), new MeshStandardMaterial({ roughness: 0.7 }), this.bonePairs.length);
    for (let j = 0; j < n; j++) this.joints.setColorAt(j, new Color(feature.has(j) ? FEATURE_COLOUR : JOINT_COLOUR));
    for (let b = 0; b < this.bonePairs.length; b++) this.bones.setColorAt(b, new Color(BONE_COLOUR));
    this.features = new InstancedMesh(sphere, new MeshStandardMaterial({ color: FEATURE_COLOUR, roughness: 0.5, depthTest: false, transparent: true, opacity: 0.95 }), this.featureJoints.length);
    this.features.renderOrder = 10;
    for (const m of [this.joints, this.bones, this.features]) {
      m.frustumCulled = false;
      m.visible = false;
    }
    this.scene.add(this.joints, this.bones, this.features);
    const ghost = new MeshStandardMaterial({ color: GHOST_COLOUR, roughness: 0.8, transparent: true, opacity: 0.35, depthWrite: false });
    this.ghostJoints = new InstancedMesh(this.joints.geometry, ghost, n);
    this.ghostBones = new InstancedMesh(this.bones.geometry, ghost, this.bonePairs.length);
    this.ghostJoints.frustumCulled = this.ghostBones.frustumCulled = false;
    this.ghostJoints.visible = this.ghostBones.visible = false;
    this.scene.add(this.ghostJoints, this.ghostBones);

    this.controls = new OrbitControls(this.camera, this.canvas);
    this.controls.addEventListener('change', () => this.requestRender());
    this.controls.addEventListener('start', () => { this.atHome = false; });
    this.styleShown = options.style ?? 'mesh';
    this.side = options.hand ?? 'right';
    this.resetCamera();
    this.resize = new ResizeObserver(() => this.fit());
    this.resize.observe(container);
    this.fit();
    void this.loadMesh();
  }

  /** How the hand is drawn. */
  get style(): HandStyle {
    return this.styleShown;
  }

  /** Which hand is drawn. */
  get hand(): Handedness {
    return this.side;
  }

  /** Draws the hand as the skinned mesh or as the skeleton. */
  setStyle(style: HandStyle): void {
    if (style === this.styleShown) return;
    this.styleShown = style;
    void this.loadMesh();
    this.redraw();
  }

  /** Draws a right hand or a left one (the joints mirrored); the home view is mirrored too. */
  setHand(hand: Handedness): void {
    if (hand === this.side) return;
    this.side = hand;
    for (const p of this.homePoints) p.x = -p.x;
    this.home.target.x = -this.home.target.x;
    if (this.atHome) this.resetCamera();
    else {
      // Mirror the user's camera too, so the hand is seen from the same side.
      this.camera.position.x = -this.camera.position.x;
      this.controls.target.x = -this.controls.target.x;
      this.controls.update();
    }
    void this.loadMesh();
    this.redraw();
  }

  /** Loads the skinned hand for the current side when the mesh style needs it. */
  private async loadMesh(): Promise<void> {
    if (this.styleShown !== 'mesh' || this.mesh?.main.hand === this.side) return;
    const seq = ++this.meshLoad, side = this.side;
    try {
      const [main, ghost] = await Promise.all([MeshHand.create(side, skinMaterial()), MeshHand.create(side, skinMaterial(GHOST_COLOUR, 0.35))]);
      if (seq !== this.meshLoad) return;
      if (this.mesh) this.scene.remove(this.mesh.main.root, this.mesh.ghost.root);
      main.root.visible = ghost.root.visible = false;
      this.scene.add(main.root, ghost.root);
      this.mesh = { main, ghost };
      this.meshError = null;
    } catch (e) {
      if (seq === this.meshLoad) this.meshError = e instanceof Error ? e.message : String(e);
    }
    this.redraw();
  }

  private fit(): void {
    const w = Math.max(1, this.container.clientWidth), h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    if (this.atHome && this.homePoints.length) this.frame(this.homePoints);
    this.requestRender();
  }

  /** Direction from the hand towards the camera of the home view (mirrored for a left hand). */
  private viewDirection(): Vector3 {
    const v = VIEW_DIRECTION.clone();
    if (this.side === 'left') v.x = -v.x;
    return v;
  }

  /** Puts the camera back to the home view of the current trial. */
  resetCamera(): void {
    this.controls.target.copy(this.home.target);
    this.camera.position.copy(this.viewDirection()).multiplyScalar(this.home.distance).add(this.home.target);
    this.controls.update();
    this.atHome = true;
    this.requestRender();
  }

  /**
   * Sets the home view so the hand fills the view over the whole trial (frame-major mm
   * positions, `nJoints` per frame: up to ~200 sampled frames), and moves the camera there.
   */
  frameTrial(positionsMm: Float32Array, nJoints: number): void {
    const nFrames = Math.floor(positionsMm.length / (3 * nJoints));
    if (nFrames === 0) return;
    const step = Math.max(1, Math.floor(nFrames / 200));
    const mirror = this.side === 'left';
    const points: Vector3[] = [];
    for (let f = 0; f < nFrames; f += step) for (let j = 0; j < nJoints; j++) points.push(scenePosition(positionsMm, nJoints, f, j, new Vector3(), mirror));
    this.homePoints = points;
    this.frame(points);
  }

  /**
   * Widens the home view to hold the hand at frame `frame` too (a stream: the hand is framed
   * as it moves, from its first frames on): its joints join the framed points (the last
   * MAX_STREAM_FRAMES frames added), and the camera is framed again when one of them is out
   * of the framed extent — only while the user has not moved the camera.
   */
  frameFrame(positionsMm: Float32Array, nJoints: number, frame = 0): void {
    if ((frame + 1) * nJoints * 3 > positionsMm.length) return;
    const mirror = this.side === 'left';
    const pts = Array.from({ length: nJoints }, (_, j) => scenePosition(positionsMm, nJoints, frame, j, new Vector3(), mirror));
    this.homePoints.push(...pts);
    if (this.homePoints.length > MAX_STREAM_FRAMES * nJoints) this.homePoints.splice(0, this.homePoints.length - MAX_STREAM_FRAMES * nJoints);
    if (!this.atHome) return;
    this.camera.updateMatrixWorld();
    const v = new Vector3();
    const outside = pts.some((p) => {
      v.copy(p).project(this.camera);
      return Math.abs(v.x) > FILL + 0.02 || Math.abs(v.y) > FILL + 0.02 || v.z > 1;
    });
    if (outside || this.homePoints.length === pts.length) this.frame(this.homePoints);
  }

  /** Forgets the framed points (a new stream). */
  clearFraming(): void {
    this.homePoints = [];
  }

  /**
   * The home view of `points`: seen from the view direction, their extent across the view
   * centred and fitted to FILL of the narrower field of view (the hand is flat and long, so
   * its projected box, not a bounding sphere, decides the distance).
   */
  private frame(points: readonly Vector3[]): void {
    const back = this.viewDirection();
    const right = new Vector3().crossVectors(new Vector3(0, 1, 0), back).normalize();
    const up = new Vector3().crossVectors(back, right);
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity, z = 0;
    for (const p of points) {
      const x = p.dot(right), y = p.dot(up);
      x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
      z += p.dot(back);
    }
    if (!Number.isFinite(x0)) return;
    const target = right.clone().multiplyScalar((x0 + x1) / 2).addScaledVector(up, (y0 + y1) / 2).addScaledVector(back, z / points.length);
    const tanV = Math.tan((this.camera.fov * Math.PI) / 360) * FILL, tanH = tanV * this.camera.aspect;
    const pad = FEATURE_RADIUS_MM * UNITS_PER_MM; // the skin and the spheres around the joints
    let d = 0.5;
    const q = new Vector3();
    for (const p of points) {
      q.copy(p).sub(target);
      const depth = q.dot(back);
      d = Math.max(d, depth + (Math.abs(q.dot(right)) + pad) / tanH, depth + (Math.abs(q.dot(up)) + pad) / tanV);
    }
    this.home.target.copy(target);
    this.home.distance = d;
    this.resetCamera();
  }

  /**
   * Shows `frame` of frame-major positions (`[frame][joint][xyz]`, mm, wrist frame,
   * `nJoints` joints per frame); `null` hides the hand.
   */
  setFrame(positionsMm: Float32Array | null, nJoints: number, frame: number): void {
    this.shown = positionsMm ? { positionsMm, nJoints, frame } : null;
    const visible = this.place(false, positionsMm, nJoints, frame);
    this.canvas.setAttribute('aria-label', visible
      ? `3D hand (${this.side}, ${this.drawnStyle()}), frame ${frame + 1}${this.ghostFrame !== null ? `, ghost frame ${this.ghostFrame + 1}` : ''}`
      : '3D hand (no trial open)');
    this.requestRender();
  }

  /** Shows `frame` as a translucent second hand (null hides it). */
  setGhost(positionsMm: Float32Array | null, nJoints: number, frame: number | null): void {
    this.ghostFrame = frame;
    this.ghostShown = positionsMm && frame !== null ? { positionsMm, nJoints, frame } : null;
    this.place(true, frame === null ? null : positionsMm, nJoints, frame ?? 0);
    this.requestRender();
  }

  /** The style actually drawn: the skeleton while the mesh is loading or could not be loaded. */
  private drawnStyle(): HandStyle {
    return this.styleShown === 'mesh' && this.mesh?.main.hand === this.side ? 'mesh' : 'skeleton';
  }

  /** Draws what was shown again (after a change of style or hand). */
  private redraw(): void {
    const s = this.shown, g = this.ghostShown;
    this.setFrame(s?.positionsMm ?? null, s?.nJoints ?? 0, s?.frame ?? 0);
    this.setGhost(g?.positionsMm ?? null, g?.nJoints ?? 0, g ? g.frame : null);
  }

  /** Poses the hand (or the ghost) at `frame`; false (and hidden) when there is nothing to show. */
  private place(ghost: boolean, positionsMm: Float32Array | null, nJoints: number, frame: number): boolean {
    const visible = positionsMm !== null && nJoints === this.radiusMm.length && (frame + 1) * nJoints * 3 <= positionsMm.length;
    const mesh = this.drawnStyle() === 'mesh' ? (ghost ? this.mesh?.ghost : this.mesh?.main) ?? null : null;
    const joints = ghost ? this.ghostJoints : this.joints, bones = ghost ? this.ghostBones : this.bones;
    joints.visible = bones.visible = visible && !mesh;
    if (mesh) mesh.root.visible = visible;
    else if (this.mesh) (ghost ? this.mesh.ghost : this.mesh.main).root.visible = false;
    if (!ghost) this.features.visible = visible && mesh !== null;
    if (!visible || !positionsMm) return false;
    const mirror = this.side === 'left';
    const points = Array.from({ length: nJoints }, (_, j) => scenePosition(positionsMm, nJoints, frame, j, new Vector3(), mirror));
    const m = new Matrix4(), q = new Quaternion(), s = new Vector3(), up = new Vector3(0, 1, 0);
    if (mesh) {
      mesh.pose(points);
      if (!ghost) {
        const r = FEATURE_OVER_SKIN_MM * UNITS_PER_MM;
        this.featureJoints.forEach((j, i) => this.features.setMatrixAt(i, m.compose(points[j] ?? new Vector3(), q.identity(), s.set(r, r, r))));
        this.features.instanceMatrix.needsUpdate = true;
      }
      return true;
    }
    points.forEach((p, j) => {
      const r = (this.radiusMm[j] ?? JOINT_RADIUS_MM) * UNITS_PER_MM;
      joints.setMatrixAt(j, m.compose(p, q.identity(), s.set(r, r, r)));
    });
    this.bonePairs.forEach(([p, j], i) => {
      const a = points[p] ?? new Vector3(), b = points[j] ?? new Vector3();
      const dir = b.clone().sub(a);
      const len = dir.length();
      q.setFromUnitVectors(up, len > 1e-9 ? dir.divideScalar(len) : up);
      const r = BONE_RADIUS_MM * UNITS_PER_MM;
      bones.setMatrixAt(i, m.compose(a.clone().add(b).multiplyScalar(0.5), q, s.set(r, len, r)));
    });
    joints.instanceMatrix.needsUpdate = true;
    bones.instanceMatrix.needsUpdate = true;
    return true;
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
    let n = 0, feature = 0, skin = 0;
    let x0 = w, x1 = -1, y0 = h, y1 = -1;
    const G = 8, grid = new Array<number>(G * G).fill(0);
    for (let i = 0; i < px.length; i += 4) {
      const r = px[i] ?? 0, g = px[i + 1] ?? 0, b = px[i + 2] ?? 0;
      if (Math.abs(r - br) + Math.abs(g - bgG) + Math.abs(b - bb) > 24) n++;
      const isFeature = r > g + 60 && r > b + 80; // the orange of the feature points, nothing else is
      const isSkin = !isFeature && isSkinPixel(r, g, b);
      if (isFeature) feature++;
      if (isSkin) skin++;
      if (isFeature || isSkin) {
        const k = i / 4, x = k % w, y = h - 1 - Math.floor(k / w); // readPixels rows run bottom-up
        x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
        const c = Math.min(G - 1, Math.floor((y * G) / h)) * G + Math.min(G - 1, Math.floor((x * G) / w));
        if (isSkin) grid[c] = (grid[c] ?? 0) + 1;
      }
    }
    const cell = (w * h) / (G * G);
    return {
      nonBackground: n, featurePixels: feature, skinPixels: skin, total: w * h, contextLost: gl.isContextLost(), drawn: this.drawnStyle(),
      handBox: x1 >= 0 ? [x0 / w, y0 / h, (x1 + 1) / w, (y1 + 1) / h] : null, skinGrid: grid.map((c) => c / cell),
    };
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
