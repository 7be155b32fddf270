// The workbench's two views side by side: the 3D hand (with its readout and a tool row:
// mesh or skeleton, right or left hand, wrist buttons, camera reset) and the SSSM heatmap
// (paper Fig. 2). The hand draws the joint positions the worker computed with the same
// forward kinematics as the features (docs/method.md), the frame at the playhead and, while
// an SSSM cell is chosen, its column's frame as a ghost.
import { displayLabel, intervalAt } from '../../model/phases';
import type { Palette } from '../../model/palette';
import type { SssmImage } from '../../model/segmentation';
import type { ImageRequest } from '../../model/sssm-view-math';
import type { OpenedTrial, Skeleton, WristMode } from '../../model/trial';
import { h } from '../../view/dom';
import { HandView, webgl2Available } from '../../view/hand3d';
import { HandTools, type HandChoice } from '../../view/hand-tools';
import { HeatmapView } from '../../view/heatmap';
import { shortName } from '../../view/library-view';

/** What the views ask of the workbench. */
export interface ViewsActions {
  /** The SSSM image of a window of the segmentation shown (null: not available). */
  image(req: ImageRequest, palette: Palette): Promise<SssmImage | null>;
  /** The readout of SSSM cell (i, j). */
  cell(i: number, j: number): Promise<{ distanceMm: number; inRadius: boolean } | null>;
  /** An SSSM cell was chosen: the playhead goes to `row`, frame `col` becomes the ghost. */
  seekCell(row: number, col: number): void;
  /** A wrist button was pressed. */
  setWrist(mode: WristMode): void;
  /** Mesh or skeleton, right or left hand was chosen. */
  setHandChoice?(c: HandChoice): void;
}

/** The hand view's least width beside the SSSM (css px). */
const HAND_LEAST = 320;
/** Share of the SSSM's square given up for a narrower panel (`size`). */
const SQUARE_SLACK = 0.07;

const WRIST_BUTTONS = [
  ['full', 'Full wrist', 'apply wrist flexion and abduction'],
  ['fixed-root', 'Fixed root', 'skip the wrist rotations'],
] as const;

export class WorkbenchViews {
  /** Both views (the SSSM panel's width is set on it). */
  readonly root: HTMLElement;
  readonly heatmap: HeatmapView;
  /** The 3D hand; null until the skeleton is known or without WebGL2. */
  hand: HandView | null = null;
  /** The frame shown as a ghost hand (an SSSM column), or null. */
  ghost: number | null = null;
  private readonly viewport: HTMLElement;
  /** The canvas' box under the tool row. */
  private readonly stage: HTMLElement;
  readonly tools: HandTools;
  private readonly hud: HTMLElement;
  private readonly wristButtons = new Map<WristMode, HTMLButtonElement>();

  constructor(actions: ViewsActions, wrist: WristMode, handChoice: HandChoice = { style: 'mesh', hand: 'right' }) {
    const reset = h('button', { type: 'button', title: 'Reset the camera (R)', 'aria-keyshortcuts': 'R' }, 'Reset view');
    reset.addEventListener('click', () => this.hand?.resetCamera());
    const wristGroup = h('div', { class: 'segmented', role: 'group', 'aria-label': 'Wrist rotations' });
    for (const [mode, label, title] of WRIST_BUTTONS) {
      const b = h('button', { type: 'button', 'aria-pressed': mode === wrist ? 'true' : 'false', title }, label);
      b.addEventListener('click', () => actions.setWrist(mode));
      this.wristButtons.set(mode, b);
      wristGroup.append(b);
    }
    this.heatmap = new HeatmapView({
      image: (req, palette) => actions.image(req, palette),
      cell: (i, j) => actions.cell(i, j),
      seek: (row, col) => actions.seekCell(row, col),
    });
    this.hud = h('div', { class: 'hud', 'aria-hidden': 'true' });
    this.tools = new HandTools(handChoice, (c) => {
      this.hand?.setStyle(c.style);
      this.hand?.setHand(c.hand);
      actions.setHandChoice?.(c);
    }, wristGroup, reset);
    this.stage = h('div', { class: 'viewport-stage' }, this.hud,
      h('div', { class: 'legend', 'aria-hidden': 'true' }, h('span', { class: 'dot feature' }), 'feature points (th-tip, DIPs)'));
    this.viewport = h('section', { class: 'viewport', 'aria-label': '3D hand view' }, this.tools.root, this.stage);
    this.root = h('div', { class: 'views' }, this.viewport, this.heatmap.root);
    new ResizeObserver(() => this.size()).observe(this.root);
  }

  /** Creates the 3D hand for `skeleton`, or says why there is none. */
  createHand(skeleton: Skeleton): void {
    if (!webgl2Available()) {
      this.stage.append(h('p', { class: 'no-webgl', role: 'note' },
        '3D view unavailable: this browser could not create a WebGL2 context. The library and the timeline still work.'));
      return;
    }
    try {
      this.hand = new HandView(this.stage, skeleton, this.tools.choice);
    } catch (e) {
      this.stage.append(h('p', { class: 'no-webgl', role: 'note' }, `3D view unavailable: ${e instanceof Error ? e.message : String(e)}`));
    }
  }

  /** Marks the wrist button of `mode` as pressed. */
  showWrist(mode: WristMode): void {
    for (const [m, b] of this.wristButtons) b.setAttribute('aria-pressed', m === mode ? 'true' : 'false');
  }

  /** Draws frame `frame` of `o` in the hand and names it (trial, frame, reference phase) in the readout. */
  drawFrame(o: OpenedTrial | null, frame: number): void {
    this.hand?.setFrame(o ? o.positionsMm : null, o?.nJoints ?? 0, frame);
    const iv = o ? intervalAt(o.intervals, frame) : null;
    this.hud.textContent = o ? `${shortName(o.name)} · frame ${frame + 1}${iv ? ` · ${displayLabel(iv.label)}` : ''}` : '';
  }

  /** Shows frame `col` of `o` as the ghost hand and the SSSM's ghost column (null: none). */
  setGhost(o: OpenedTrial | null, col: number | null): void {
    this.ghost = col;
    this.heatmap.setGhost(col);
    this.hand?.setGhost(o && col !== null ? o.positionsMm : null, o?.nJoints ?? 0, col);
  }

  /**
   * Sizes the SSSM panel: as wide as its matrix area is high, so the matrix is a square that
   * leaves the hand the rest. Its other rows (tools, readout, legend) wrap on a narrow panel
   * and take height from the matrix, so widths from the widest (58 % of the views, leaving the
   * hand at least HAND_LEAST) down are tried and the narrowest whose square is within
   * SQUARE_SLACK of the largest kept (a few per cent of matrix for a much wider hand).
   */
  private size(): void {
    const w = this.root.clientWidth, hgt = this.root.clientHeight;
    const panel = this.heatmap.root, wrap = panel.querySelector<HTMLElement>('.sssm-wrap');
    const least = 230, widest = Math.max(least, Math.min(Math.round(w * 0.58), w - HAND_LEAST));
    const tried: { width: number; side: number }[] = [];
    for (let width = widest; ; width = Math.max(least, width - 16)) {
      this.root.style.setProperty('--sssm-w', `${width}px`);
      const chrome = wrap && panel.offsetHeight > 0 ? Math.max(60, panel.offsetHeight - wrap.offsetHeight) : 96;
      tried.push({ width, side: Math.min(width, hgt - chrome) });
      if (width === least) break;
    }
    const largest = Math.max(...tried.map((t) => t.side));
    const pick = tried.filter((t) => t.side >= largest * (1 - SQUARE_SLACK)).pop() ?? { width: widest };
    this.root.style.setProperty('--sssm-w', `${pick.width}px`);
  }

}

/**
 * Keeps the views' height while a box under them is open (the intervals table): the
 * workbench page scrolls instead of squeezing the hand and the SSSM. The height is the one
 * the page gives the views with every such box closed, recomputed when the page is resized.
 */
export function keepViewsHeight(page: HTMLElement, views: HTMLElement, below: HTMLElement): void {
  const apply = (): void => {
    const open = [...below.querySelectorAll<HTMLDetailsElement>('details[open]')];
    if (open.length === 0) {
      views.style.flex = '';
      views.style.height = '';
      return;
    }
    const tall = (el: Element | null): number => el?.getBoundingClientRect().height ?? 0;
    const extra = open.reduce((sum, d) => sum + tall(d) - tall(d.querySelector('summary')), 0);
    const height = Math.max(360, page.clientHeight - (tall(below) - extra));
    views.style.flex = 'none';
    views.style.height = `${height}px`;
  };
  // `toggle` does not bubble: listen while it is captured on the way down.
  below.addEventListener('toggle', apply, true);
  new ResizeObserver(apply).observe(page);
}
