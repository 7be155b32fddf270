// Pure arithmetic of the SSSM heatmap: which cells a canvas shows at a zoom and pan, the
// cell under a pixel, and the image the core is asked to render for the visible window.
// Cells are square; row i runs down, column j to the right (row 0, column 0 top left).
// Coordinates: css pixels of the canvas; cell coordinates are frames (fractional inside a cell).

/** A view of an n×n matrix on a `width × height` css-px canvas. */
export interface SssmView {
  /** Matrix size (frames). */
  n: number;
  /** Canvas size, css px. */
  width: number;
  height: number;
  /** Css px per cell. */
  scale: number;
  /** Cell coordinate (column, row) at the canvas' left and top edges. */
  left: number;
  top: number;
}

/** Largest zoom: this many css px per cell. */
export const MAX_PX_PER_CELL = 48;

/** The whole matrix, centred and as large as the canvas allows. */
export function fitView(n: number, width: number, height: number): SssmView {
  const size = Math.max(1, Math.min(width, height));
  const scale = n > 0 ? size / n : 1;
  return clampView({ n, width, height, scale, left: 0, top: 0 });
}

/** The smallest scale: the whole matrix fits. */
export function minScale(v: Pick<SssmView, 'n' | 'width' | 'height'>): number {
  return v.n > 0 ? Math.max(1, Math.min(v.width, v.height)) / v.n : 1;
}

/** True when the view shows the whole matrix (not zoomed in). */
export function isFit(v: SssmView): boolean {
  return v.scale <= minScale(v) * (1 + 1e-9);
}

/** Keeps the scale within [fit, MAX_PX_PER_CELL] and the matrix on the canvas: centred along
 *  an axis where it is smaller than the canvas, else no empty margin at either side. */
export function clampView(v: SssmView): SssmView {
  const scale = Math.min(Math.max(v.scale, minScale(v)), Math.max(minScale(v), MAX_PX_PER_CELL));
  const axis = (start: number, px: number) => {
    const span = px / scale;
    if (span >= v.n) return (v.n - span) / 2;
    return Math.min(Math.max(start, 0), v.n - span);
  };
  return { ...v, scale, left: axis(v.left, v.width), top: axis(v.top, v.height) };
}

/** The same view on a resized canvas, keeping its centre and the cells per px (refit if it was fit). */
export function resizeView(v: SssmView, width: number, height: number): SssmView {
  if (isFit(v) || v.n === 0) return fitView(v.n, width, height);
  const cx = v.left + v.width / 2 / v.scale, cy = v.top + v.height / 2 / v.scale;
  return clampView({ ...v, width, height, left: cx - width / 2 / v.scale, top: cy - height / 2 / v.scale });
}

/** Zooms by `factor` (> 1 in) keeping the cell under css pixel (x, y) in place. */
export function zoomAt(v: SssmView, x: number, y: number, factor: number): SssmView {
  const cx = v.left + x / v.scale, cy = v.top + y / v.scale;
  const scale = Math.min(Math.max(v.scale * factor, minScale(v)), Math.max(minScale(v), MAX_PX_PER_CELL));
  return clampView({ ...v, scale, left: cx - x / scale, top: cy - y / scale });
}

/** Moves the content by (dx, dy) css px (a drag to the right shows columns further left). */
export function panBy(v: SssmView, dx: number, dy: number): SssmView {
  return clampView({ ...v, left: v.left - dx / v.scale, top: v.top - dy / v.scale });
}

/** Centres the view on cell (row, col) at the current zoom. */
export function centreOn(v: SssmView, row: number, col: number): SssmView {
  return clampView({ ...v, left: col + 0.5 - v.width / 2 / v.scale, top: row + 0.5 - v.height / 2 / v.scale });
}

/** The cell (row i, column j) under css pixel (x, y), or null off the matrix. */
export function cellAt(v: SssmView, x: number, y: number): { i: number; j: number } | null {
  const j = Math.floor(v.left + x / v.scale), i = Math.floor(v.top + y / v.scale);
  if (i < 0 || j < 0 || i >= v.n || j >= v.n) return null;
  return { i, j };
}

/** Css x of the left edge of column `c` (c may be fractional; c = n is the right edge). */
export function xOfCol(v: SssmView, c: number): number {
  return (c - v.left) * v.scale;
}

/** Css y of the top edge of row `r`. */
export function yOfRow(v: SssmView, r: number): number {
  return (r - v.top) * v.scale;
}

/** What to ask the core for: the whole cells in sight and the image size, plus where it goes. */
export interface ImageRequest {
  row0: number;
  row1: number;
  col0: number;
  col1: number;
  /** Image size in pixels: one per cell when cells are at least one device pixel, else one per device pixel. */
  width: number;
  height: number;
  /** Where the image is drawn, css px (it covers exactly the cells requested). */
  x: number;
  y: number;
  w: number;
  h: number;
}

/** The image request for the visible window at device pixel ratio `dpr`; null when nothing is in sight. */
export function imageRequest(v: SssmView, dpr: number): ImageRequest | null {
  const col0 = Math.max(0, Math.floor(v.left)), col1 = Math.min(v.n, Math.ceil(v.left + v.width / v.scale));
  const row0 = Math.max(0, Math.floor(v.top)), row1 = Math.min(v.n, Math.ceil(v.top + v.height / v.scale));
  if (col1 <= col0 || row1 <= row0) return null;
  const x = xOfCol(v, col0), y = yOfRow(v, row0);
  const w = (col1 - col0) * v.scale, h = (row1 - row0) * v.scale;
  // Only the part on the canvas needs device pixels; cells cut by the edge are whole.
  const devW = Math.max(1, Math.ceil(Math.min(w, v.width) * dpr)), devH = Math.max(1, Math.ceil(Math.min(h, v.height) * dpr));
  return { row0, row1, col0, col1, width: Math.min(col1 - col0, devW), height: Math.min(row1 - row0, devH), x, y, w, h };
}

/**
 * The rows to draw a contour through at this zoom: every row in sight when rows are at
 * least half a css px apart, else every k-th (about two per css px), always with the
 * first and last row in sight.
 */
export function contourRows(v: SssmView): number[] {
  const r0 = Math.max(0, Math.floor(v.top)), r1 = Math.min(v.n, Math.ceil(v.top + v.height / v.scale));
  if (r1 <= r0) return [];
  const step = Math.max(1, Math.floor(1 / (2 * v.scale)));
  const rows: number[] = [];
  for (let r = r0; r < r1; r += step) rows.push(r);
  if (rows[rows.length - 1] !== r1 - 1) rows.push(r1 - 1);
  return rows;
}
