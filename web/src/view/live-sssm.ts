// The Live page's SSSM (paper Fig. 2 as it grows, docs/gloves.md §4): the online
// segmenter's picture of the matrix so far, drawn in the Workbench SSSM's colours — populated
// cells (d ≤ r) in the grey of its distance scale, empty cells in its empty colour, cells not
// final yet in its frame grey — with the segments as squares on the diagonal (final solid,
// pending dashed) and the same legend. The picture carries no distances, so populated cells
// take one grey, the middle of the Workbench's near → far scale. Sized square to its box;
// asks for as many cells per side as the canvas has device pixels (at most MAX_CELLS).
import { colours, onPaletteChange, type Colours } from '../model/palette';
import type { LiveSegment } from '../model/segmentation';
import { h } from './dom';

/** Most cells per side asked of the core (the picture costs size² per request). */
export const MAX_CELLS = 480;
/** The Workbench SSSM's matrix frame: the colour of cells not known yet. */
const PENDING = 'rgb(207,214,222)';

type Rgb = [number, number, number];

/** `rgb(r,g,b)` or `#rrggbb` → [r, g, b] (black when unreadable). */
export function rgbOf(css: string): Rgb {
  const m = /^rgb\(\s*(\d+)\s*,\s*(\d+)\s*,\s*(\d+)\s*\)$/.exec(css);
  if (m) return [Number(m[1]), Number(m[2]), Number(m[3])];
  const x = /^#([0-9a-f]{6})$/i.exec(css);
  if (x) {
    const v = Number.parseInt(x[1] ?? '0', 16);
    return [(v >> 16) & 255, (v >> 8) & 255, v & 255];
  }
  return [0, 0, 0];
}

/** The colour of each mask value (0 empty, 1 populated, 2 not final) in palette `c`. */
export function maskColours(c: Pick<Colours, 'sssmLegend'>): Record<0 | 1 | 2, Rgb> {
  const near = rgbOf(c.sssmLegend.near), far = rgbOf(c.sssmLegend.far);
  const mid = near.map((v, k) => Math.round((v + (far[k] ?? v)) / 2)) as Rgb;
  return { 0: rgbOf(c.sssmLegend.empty), 1: mid, 2: rgbOf(PENDING) };
}

export class LiveSssmView {
  readonly root: HTMLElement;
  readonly canvas: HTMLCanvasElement;
  private readonly box: HTMLElement;
  private readonly legend: HTMLElement;
  private readonly off = document.createElement('canvas');
  private mask: { size: number; data: Uint8Array } | null = null;
  /** `off` holds the picture of `mask` in the palette shown (rebuilt only when either changes). */
  private painted = false;
  private nFrames = 0;
  private segments: readonly LiveSegment[] = [];
  private side = 0;

  /** `extra`: what follows the legend (the delay note, the segment list). */
  constructor(...extra: HTMLElement[]) {
    this.canvas = h('canvas', { class: 'live-sssm', role: 'img', 'aria-label': 'SSSM of the stream so far' });
    this.box = h('div', { class: 'live-sssm-wrap' }, this.canvas);
    this.legend = h('div', { class: 'sssm-legend live-sssm-legend', 'aria-hidden': 'true' });
    this.root = h('section', { class: 'live-sssm-box', 'aria-label': 'Online segmentation' },
      h('h2', {}, 'SSSM so far and its segments'), this.legend, this.box, ...extra);
    this.renderLegend();
    onPaletteChange(() => { this.renderLegend(); this.painted = false; this.draw(); });
    new ResizeObserver(() => this.fit()).observe(this.box);
  }

  /** Cells per side worth asking for: the canvas' device pixels, at most MAX_CELLS. */
  get wantedCells(): number {
    return Math.max(16, Math.min(MAX_CELLS, this.canvas.width || 240));
  }

  /** Shows the stream's picture (null keeps the last one), its length and segments. */
  set(mask: { size: number; data: Uint8Array } | null, nFrames: number, segments: readonly LiveSegment[]): void {
    if (mask) { this.mask = mask; this.painted = false; }
    this.nFrames = nFrames;
    this.segments = segments;
    this.draw();
  }

  /** Forgets the picture (a new stream). */
  clear(): void {
    this.mask = null;
    this.painted = false;
    this.nFrames = 0;
    this.segments = [];
    this.draw();
  }

  /** The largest square the box holds. */
  private fit(): void {
    const r = this.box.getBoundingClientRect();
    const side = Math.max(120, Math.floor(Math.min(r.width, r.height)));
    if (side === this.side) return;
    this.side = side;
    const dpr = Math.min(2, window.devicePixelRatio || 1);
    this.canvas.style.width = `${side}px`;
    this.canvas.style.height = `${side}px`;
    this.canvas.width = this.canvas.height = Math.round(side * dpr);
    this.draw();
  }

  private draw(): void {
    const ctx = this.canvas.getContext('2d');
    if (!ctx) return;
    const W = this.canvas.width;
    const c = colours(), fill = maskColours(c);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = PENDING;
    ctx.fillRect(0, 0, W, W);
    const m = this.mask, n = this.nFrames;
    if (!m || m.size === 0 || n === 0) return;
    if (!this.painted) {
      this.off.width = this.off.height = m.size;
      const octx = this.off.getContext('2d');
      if (!octx) return;
      const img = octx.createImageData(m.size, m.size);
      for (let k = 0; k < m.data.length; k++) {
        const v = m.data[k];
        const [r, g, b] = fill[v === 1 ? 1 : v === 2 ? 2 : 0];
        img.data[4 * k] = r; img.data[4 * k + 1] = g; img.data[4 * k + 2] = b; img.data[4 * k + 3] = 255;
      }
      octx.putImageData(img, 0, 0);
      this.painted = true;
    }
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(this.off, 0, 0, W, W);
    // Segments as squares on the diagonal, outlined dark first as on the Workbench SSSM.
    const scale = W / Math.max(1, n);
    const dpr = W / Math.max(1, this.side);
    for (const s of this.segments) {
      const x = s.startFrame * scale, w = (s.endFrame - s.startFrame) * scale;
      ctx.setLineDash(s.final ? [] : [5 * dpr, 4 * dpr]);
      ctx.lineWidth = 4 * dpr;
      ctx.strokeStyle = 'rgba(0,0,0,0.6)';
      ctx.strokeRect(x, x, w, w);
      ctx.lineWidth = 2 * dpr;
      ctx.strokeStyle = c.sssmOverlay.square;
      ctx.strokeRect(x, x, w, w);
    }
    ctx.setLineDash([]);
  }

  private renderLegend(): void {
    const c = colours(), fill = maskColours(c);
    const css = (v: Rgb) => `rgb(${v.join(',')})`;
    const swatch = (style: string, cls = 'sw') => h('span', { class: cls, style });
    const sq = c.sssmOverlay.square;
    this.legend.replaceChildren(
      h('span', {}, swatch(`background: ${css(fill[1])}`), 'd ≤ r (populated)'),
      h('span', {}, swatch(`background: ${css(fill[0])}`), 'd > r (empty)'),
      h('span', {}, swatch(`background: ${css(fill[2])}; border: 1px solid #aab4bf`), 'not final yet'),
      h('span', {}, swatch(`border: 2px solid ${sq}; background: #333`), 'final segment'),
      h('span', {}, swatch(`border: 2px dashed ${sq}; background: #333`), 'pending segment'));
  }
}
