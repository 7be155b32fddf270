// The SSSM heatmap (paper Fig. 2): the image of the visible window rendered by the core
// (asked for at the canvas' device-pixel size after zoom and pan settle), with the upper and
// lower contours, the segments as squares on the diagonal, the playhead as a crosshair and
// the hovered cell drawn over it here. Zoom: wheel, buttons, + / − / 0 keys; pan: drag or
// arrow keys; hover reads a cell; a click seeks the playhead to row i (ghost hand at j).
import {
  cellAt, centreOn, contourRows, fitView, imageRequest, isFit, panBy, resizeView, xOfCol, yOfRow, zoomAt,
  type ImageRequest, type SssmView,
} from '../model/sssm-view-math';
import { colours, onPaletteChange, type Colours } from '../model/palette';
import type { Palette } from '../model/palette';
import type { SssmImage } from '../model/segmentation';
import { h } from './dom';

/** What the heatmap asks the app for and tells it. */
export interface HeatmapActions {
  /** The image of a window of the current segmentation (null when it is not available). */
  image(req: ImageRequest, palette: Palette): Promise<SssmImage | null>;
  /** The readout of cell (i, j) of the current segmentation. */
  cell(i: number, j: number): Promise<{ distanceMm: number; inRadius: boolean } | null>;
  /** Seek the playhead to frame `row`; show frame `col` as a ghost hand. */
  seek(row: number, col: number): void;
}

/** What the heatmap draws over the image. */
export interface HeatmapData {
  /** Segmentation cache key: images are asked for under it. */
  key: string;
  nFrames: number;
  /** Flat `[s_0, e_0, s_1, e_1, …]`, 0-based inclusive columns per row. */
  contours: Uint32Array;
  segments: { startFrame: number; endFrame: number }[];
  radiusMm: number;
  method: string;
}

type Overlay = Colours['sssmOverlay'];

const IMAGE_DEBOUNCE_MS = 120;
const HINT = 'hover: read a cell · click: seek · wheel, ±: zoom · drag: pan · 0: reset';

export class HeatmapView {
  readonly root: HTMLElement;
  readonly canvas: HTMLCanvasElement;
  private readonly wrap: HTMLElement;
  private readonly readout: HTMLOutputElement;
  private readonly overlay: HTMLElement;
  private readonly resetButton: HTMLButtonElement;
  private readonly legend: HTMLElement;
  private readonly imgCanvas = document.createElement('canvas');
  private data: HeatmapData | null = null;
  private view: SssmView = fitView(0, 1, 1);
  private image: SssmImage | null = null;
  private frame = 0;
  private ghost: number | null = null;
  private squareColour: ((seg: { startFrame: number; endFrame: number }) => string | null) | null = null;
  private hover: { i: number; j: number } | null = null;
  private raf = 0;
  private imageTimer = 0;
  private imageSeq = 0;
  private cellSeq = 0;
  private drag: { id: number; x: number; y: number; moved: boolean } | null = null;
  /** Images drawn so far (tests wait on it). */
  imagesDrawn = 0;

  constructor(private readonly actions: HeatmapActions) {
    const button = (label: string, text: string, fn: () => void, extra: Record<string, string> = {}) => {
      const b = h('button', { type: 'button', title: label, 'aria-label': label, ...extra }, text);
      b.addEventListener('click', fn);
      return b;
    };
    this.resetButton = button('Reset zoom (0)', 'Reset zoom', () => this.resetZoom(), { class: 'reset-zoom', 'aria-keyshortcuts': '0' });
    const tools = h('div', { class: 'sssm-tools' },
      h('h2', { title: 'Self-similarity matrix (paper Fig. 2)' }, 'SSSM'),
      button('Zoom out (−)', '−', () => this.zoomCentre(1 / 1.5), { class: 'icon' }),
      button('Zoom in (+)', '+', () => this.zoomCentre(1.5), { class: 'icon' }),
      this.resetButton);
    this.canvas = h('canvas', { class: 'sssm-canvas', tabindex: 0, role: 'img', 'aria-label': 'Self-similarity matrix (no trial)' });
    this.overlay = h('div', { class: 'sssm-overlay', hidden: true });
    this.wrap = h('div', { class: 'sssm-wrap' }, this.canvas, this.overlay);
    this.readout = h('output', { class: 'sssm-readout', 'aria-live': 'polite', title: HINT }, HINT);
    this.legend = h('div', { class: 'sssm-legend', 'aria-hidden': 'true' });
    this.root = h('section', { class: 'sssm', 'aria-label': 'Self-similarity matrix' }, tools, this.wrap, this.readout, this.legend);
    this.renderLegend();
    this.installInput();
    onPaletteChange(() => {
      this.renderLegend();
      this.requestImage(0);
      this.schedule();
    });
    new ResizeObserver(() => this.resize()).observe(this.wrap);
  }

  /** Shows a segmentation (or none, with `message` over the canvas). Keeps the zoom for the same trial length. */
  setData(data: HeatmapData | null, message: string | null = null): void {
    const sameSize = data && this.data && data.nFrames === this.data.nFrames;
    if (!sameSize) this.view = fitView(data?.nFrames ?? 0, this.view.width, this.view.height);
    if (data?.key !== this.data?.key) this.image = this.image && data && this.image.key === data.key ? this.image : (sameSize ? this.image : null);
    this.data = data;
    this.hover = null;
    this.setMessage(message);
    this.canvas.setAttribute('aria-label', data
      ? `Self-similarity matrix, ${data.nFrames} × ${data.nFrames} frames, ${data.segments.length} segments (${data.method})`
      : 'Self-similarity matrix (no segmentation)');
    this.updateReset();
    this.requestImage(0);
    this.schedule();
  }

  /** A message over the canvas (computing…, errors), or none. */
  setMessage(message: string | null): void {
    this.overlay.hidden = message === null;
    this.overlay.textContent = message ?? '';
  }

  /** Moves the crosshair to frame `frame`. */
  setPlayhead(frame: number): void {
    if (frame === this.frame) return;
    this.frame = frame;
    this.schedule();
  }

  /** Outlines each segment square in `colour(seg)` (e.g. its cluster), null: the palette's. */
  setSquareColour(colour: ((seg: { startFrame: number; endFrame: number }) => string | null) | null): void {
    this.squareColour = colour;
    this.schedule();
  }

  /** The column marked as the ghost frame, or none. */
  setGhost(col: number | null): void {
    this.ghost = col;
    this.schedule();
  }

  /** Shows the whole matrix. */
  resetZoom(): void {
    this.setView(fitView(this.view.n, this.view.width, this.view.height));
  }

  /** The cell marked under the pointer, 0-based (tests). */
  get hoverCell(): { i: number; j: number } | null {
    return this.hover;
  }

  /** The current view (tests). */
  get currentView(): SssmView {
    return this.view;
  }

  private zoomCentre(factor: number): void {
    this.setView(zoomAt(this.view, this.view.width / 2, this.view.height / 2, factor));
  }

  private setView(v: SssmView): void {
    this.view = v;
    this.updateReset();
    this.requestImage(IMAGE_DEBOUNCE_MS);
    this.schedule();
  }

  private updateReset(): void {
    this.resetButton.disabled = isFit(this.view);
  }

  private resize(): void {
    const r = this.wrap.getBoundingClientRect();
    const w = Math.max(1, Math.floor(r.width)), hgt = Math.max(1, Math.floor(r.height));
    if (w === this.view.width && hgt === this.view.height) return;
    const dpr = Math.min(3, window.devicePixelRatio || 1);
    this.canvas.width = Math.round(w * dpr);
    this.canvas.height = Math.round(hgt * dpr);
    this.canvas.style.width = `${w}px`;
    this.canvas.style.height = `${hgt}px`;
    this.view = resizeView({ ...this.view, n: this.data?.nFrames ?? 0 }, w, hgt);
    this.requestImage(IMAGE_DEBOUNCE_MS);
    this.schedule();
  }

  /** Asks for the image of the visible window after `delayMs` without further changes. */
  private requestImage(delayMs: number): void {
    clearTimeout(this.imageTimer);
    this.imageTimer = window.setTimeout(() => void this.fetchImage(), delayMs);
  }

  private async fetchImage(): Promise<void> {
    const data = this.data;
    const dpr = Math.min(3, window.devicePixelRatio || 1);
    const req = data ? imageRequest(this.view, dpr) : null;
    if (!data || !req) return;
    const seq = ++this.imageSeq;
    const palette = colours().sssm;
    const img = await this.actions.image(req, palette).catch(() => null);
    if (!img || seq !== this.imageSeq || this.data?.key !== img.key || palette !== colours().sssm) return;
    this.imgCanvas.width = img.width;
    this.imgCanvas.height = img.height;
    this.imgCanvas.getContext('2d')?.putImageData(new ImageData(img.rgba as Uint8ClampedArray<ArrayBuffer>, img.width, img.height), 0, 0);
    this.image = img;
    this.imagesDrawn++;
    this.schedule();
  }

  private schedule(): void {
    if (!this.raf) this.raf = requestAnimationFrame(() => { this.raf = 0; this.draw(); });
  }

  private draw(): void {
    const ctx = this.canvas.getContext('2d');
    if (!ctx) return;
    const v = this.view;
    const dpr = this.canvas.width / Math.max(1, v.width);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const d = this.data;
    if (!d || d.nFrames === 0) return;
    // The matrix frame, then the image stretched over the cells it holds (a stale image
    // is drawn at its own window until the new one arrives).
    const x0 = xOfCol(v, 0), y0 = yOfRow(v, 0), side = d.nFrames * v.scale;
    ctx.fillStyle = '#cfd6de';
    ctx.fillRect(x0, y0, side, side);
    const img = this.image;
    if (img && img.key === d.key) {
      ctx.imageSmoothingEnabled = false;
      ctx.drawImage(this.imgCanvas, xOfCol(v, img.col0), yOfRow(v, img.row0), (img.col1 - img.col0) * v.scale, (img.row1 - img.row0) * v.scale);
    }
    const o = colours().sssmOverlay;
    ctx.save();
    ctx.beginPath();
    ctx.rect(Math.max(0, x0), Math.max(0, y0), Math.min(v.width, side), Math.min(v.height, side));
    ctx.clip();
    this.drawContours(ctx, v, d, o);
    this.drawSquares(ctx, v, d, o);
    this.drawCrosshair(ctx, v, d, o);
    ctx.restore();
  }

  private drawContours(ctx: CanvasRenderingContext2D, v: SssmView, d: HeatmapData, o: Overlay): void {
    const rows = contourRows(v);
    if (rows.length === 0 || d.contours.length < 2 * d.nFrames) return;
    // Lower contour s_i at the left edge of its first cell, upper e_i at the right edge of
    // its last (paper Fig. 2 b), as steps: one segment per row.
    const trace = (slot: 0 | 1, colour: string, dash: number[]) => {
      ctx.beginPath();
      for (let k = 0; k < rows.length; k++) {
        const r = rows[k] ?? 0;
        const c = (d.contours[2 * r + slot] ?? 0) + slot;
        const x = xOfCol(v, c);
        const yTop = yOfRow(v, r), yBottom = yOfRow(v, (rows[k + 1] ?? r + 1));
        if (k === 0) ctx.moveTo(x, yTop);
        else ctx.lineTo(x, yTop);
        ctx.lineTo(x, yBottom);
      }
      ctx.setLineDash([]);
      ctx.lineWidth = 3.5;
      ctx.strokeStyle = 'rgba(0,0,0,0.55)';
      ctx.stroke();
      ctx.setLineDash(dash);
      ctx.lineWidth = 1.75;
      ctx.strokeStyle = colour;
      ctx.stroke();
      ctx.setLineDash([]);
    };
    trace(1, o.upper, []);
    trace(0, o.lower, [...o.lowerDash]);
  }

  private drawSquares(ctx: CanvasRenderingContext2D, v: SssmView, d: HeatmapData, o: Overlay): void {
    ctx.font = '600 11px system-ui, sans-serif';
    ctx.textBaseline = 'top';
    d.segments.forEach((s, k) => {
      const x = xOfCol(v, s.startFrame), y = yOfRow(v, s.startFrame), w = (s.endFrame - s.startFrame) * v.scale;
      if (x > v.width || y > v.height || x + w < 0 || y + w < 0) return;
      ctx.lineWidth = 4;
      ctx.strokeStyle = 'rgba(0,0,0,0.6)';
      ctx.strokeRect(x, y, w, w);
      const own = this.squareColour?.(s) ?? null;
      ctx.lineWidth = own ? 3 : 2;
      ctx.strokeStyle = own ?? o.square;
      ctx.strokeRect(x, y, w, w);
      if (w > 22) {
        const label = String(k + 1);
        const tx = Math.max(x + 4, 4), ty = Math.max(y + 4, 4);
        ctx.fillStyle = 'rgba(0,0,0,0.65)';
        ctx.fillRect(tx - 2, ty - 1, ctx.measureText(label).width + 4, 13);
        ctx.fillStyle = o.square;
        ctx.fillText(label, tx, ty);
      }
    });
  }

  private drawCrosshair(ctx: CanvasRenderingContext2D, v: SssmView, d: HeatmapData, o: Overlay): void {
    const f = Math.min(this.frame, d.nFrames - 1);
    const x = xOfCol(v, f + 0.5), y = yOfRow(v, f + 0.5);
    const line = (ax: number, ay: number, bx: number, by: number) => {
      ctx.beginPath();
      ctx.moveTo(ax, ay);
      ctx.lineTo(bx, by);
      ctx.setLineDash([]);
      ctx.lineWidth = 3;
      ctx.strokeStyle = 'rgba(0,0,0,0.5)';
      ctx.stroke();
      ctx.setLineDash([6, 4]);
      ctx.lineWidth = 1.25;
      ctx.strokeStyle = o.cross;
      ctx.stroke();
      ctx.setLineDash([]);
    };
    line(0, y, v.width, y); // row i
    line(x, 0, x, v.height); // column i
    if (this.ghost !== null && this.ghost < d.nFrames) {
      const gx = xOfCol(v, this.ghost + 0.5);
      ctx.beginPath();
      ctx.arc(gx, y, Math.max(5, v.scale / 2 + 2), 0, 2 * Math.PI);
      ctx.lineWidth = 3;
      ctx.strokeStyle = 'rgba(0,0,0,0.6)';
      ctx.stroke();
      ctx.lineWidth = 1.5;
      ctx.strokeStyle = o.cross;
      ctx.stroke();
    }
    if (this.hover) {
      // The hovered cell: outlined when cells are large, else a ring of at least 9 px about it.
      const size = Math.max(v.scale, 9);
      const cx = xOfCol(v, this.hover.j + 0.5), cy = yOfRow(v, this.hover.i + 0.5);
      ctx.lineWidth = 3;
      ctx.strokeStyle = 'rgba(0,0,0,0.7)';
      ctx.strokeRect(cx - size / 2, cy - size / 2, size, size);
      ctx.lineWidth = 1.5;
      ctx.strokeStyle = o.cross;
      ctx.strokeRect(cx - size / 2, cy - size / 2, size, size);
    }
  }

  private renderLegend(): void {
    const { sssmLegend: m, sssmOverlay: o } = colours();
    const swatch = (style: string, cls = 'sw') => h('span', { class: cls, style });
    this.legend.replaceChildren(
      h('span', {}, swatch(`background: linear-gradient(90deg, ${m.near}, ${m.far})`, 'sw wide'), 'd = 0 … r'),
      h('span', {}, swatch(`background: ${m.empty}`), 'd > r (empty)'),
      h('span', {}, swatch(`border-top: 2px solid ${o.upper}`, 'ln'), 'upper contour'),
      h('span', {}, swatch(`border-top: 2px ${o.lowerDash.length ? 'dashed' : 'solid'} ${o.lower}`, 'ln'), 'lower contour'),
      h('span', {}, swatch(`border: 2px solid ${o.square}; background: #333`, 'sw'), 'segments'));
  }

  private async showCell(i: number, j: number): Promise<void> {
    const seq = ++this.cellSeq;
    const d = this.data;
    const c = await this.actions.cell(i, j).catch(() => null);
    if (seq !== this.cellSeq || !d || d !== this.data) return;
    const head = `row i ${i + 1} · column j ${j + 1}`;
    this.readout.textContent = c
      ? `${head} · d = ${c.distanceMm.toFixed(1)} mm · ${c.inRadius ? 'within' : 'outside'} r = ${d.radiusMm.toFixed(1)} mm`
      : head;
    this.readout.dataset.inRadius = c ? String(c.inRadius) : '';
  }

  private local(e: { clientX: number; clientY: number }): { x: number; y: number } {
    const r = this.canvas.getBoundingClientRect();
    return { x: e.clientX - r.left, y: e.clientY - r.top };
  }

  private installInput(): void {
    const c = this.canvas;
    c.addEventListener('wheel', (e) => {
      if (!this.data) return;
      e.preventDefault();
      const { x, y } = this.local(e);
      const dy = e.deltaMode === 1 ? e.deltaY * 16 : e.deltaY;
      this.setView(zoomAt(this.view, x, y, Math.exp(-dy * 0.0015)));
    }, { passive: false });
    c.addEventListener('pointerdown', (e) => {
      if (!this.data || e.button !== 0) return;
      c.setPointerCapture(e.pointerId);
      c.focus();
      this.drag = { id: e.pointerId, x: e.clientX, y: e.clientY, moved: false };
    });
    c.addEventListener('pointermove', (e) => {
      const { x, y } = this.local(e);
      const dr = this.drag;
      if (dr && dr.id === e.pointerId) {
        const dx = e.clientX - dr.x, dy = e.clientY - dr.y;
        if (dr.moved || Math.abs(dx) + Math.abs(dy) > 4) {
          dr.moved = true;
          dr.x = e.clientX;
          dr.y = e.clientY;
          c.classList.add('panning');
          this.setView(panBy(this.view, dx, dy));
          return;
        }
      }
      const cell = cellAt(this.view, x, y);
      if (cell?.i === this.hover?.i && cell?.j === this.hover?.j) return;
      this.hover = cell;
      this.schedule();
      if (cell) void this.showCell(cell.i, cell.j);
      else this.readout.textContent = HINT;
    });
    const end = (e: PointerEvent) => {
      const dr = this.drag;
      if (!dr || dr.id !== e.pointerId) return;
      this.drag = null;
      c.classList.remove('panning');
      if (c.hasPointerCapture(e.pointerId)) c.releasePointerCapture(e.pointerId);
      if (!dr.moved && e.type === 'pointerup') {
        const { x, y } = this.local(e);
        const cell = cellAt(this.view, x, y);
        if (cell) {
          this.ghost = cell.j;
          this.actions.seek(cell.i, cell.j);
        }
      }
    };
    c.addEventListener('pointerup', end);
    c.addEventListener('pointercancel', end);
    c.addEventListener('pointerleave', () => {
      if (this.drag) return;
      this.hover = null;
      this.readout.textContent = HINT;
      this.schedule();
    });
    c.addEventListener('dblclick', () => this.resetZoom());
    c.addEventListener('keydown', (e) => {
      if (!this.data || e.ctrlKey || e.metaKey || e.altKey) return;
      const step = (e.shiftKey ? 0.5 : 0.1) * Math.min(this.view.width, this.view.height);
      const keys: Record<string, () => void> = {
        '+': () => this.zoomCentre(1.5), '=': () => this.zoomCentre(1.5), '-': () => this.zoomCentre(1 / 1.5),
        '0': () => this.resetZoom(), ArrowLeft: () => this.setView(panBy(this.view, step, 0)),
        ArrowRight: () => this.setView(panBy(this.view, -step, 0)), ArrowUp: () => this.setView(panBy(this.view, 0, step)),
        ArrowDown: () => this.setView(panBy(this.view, 0, -step)),
        c: () => this.setView(centreOn(this.view, this.frame, this.frame)),
      };
      const fn = keys[e.key];
      if (!fn) return;
      e.preventDefault(); // the app's global keys see defaultPrevented and leave it
      fn();
    });
  }
}
