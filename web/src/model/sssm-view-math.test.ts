import { describe, expect, it } from 'vitest';
import {
  cellAt, centreOn, clampView, contourRows, fitView, imageRequest, isFit, MAX_PX_PER_CELL, panBy, resizeView, xOfCol, yOfRow, zoomAt,
} from './sssm-view-math';

describe('SSSM view maths', () => {
  it('fits the whole matrix, centred in a wide canvas', () => {
    const v = fitView(100, 600, 400);
    expect(v.scale).toBe(4);
    expect(xOfCol(v, 0)).toBe(100); // (600 − 400) / 2
    expect(xOfCol(v, 100)).toBe(500);
    expect(yOfRow(v, 0)).toBe(0);
    expect(yOfRow(v, 100)).toBe(400);
    expect(isFit(v)).toBe(true);
  });

  it('maps pixels to cells and back', () => {
    const v = fitView(282, 423, 423);
    for (const [i, j] of [[0, 0], [5, 200], [281, 281], [140, 3]] as const) {
      const x = xOfCol(v, j + 0.5), y = yOfRow(v, i + 0.5);
      expect(cellAt(v, x, y)).toEqual({ i, j });
    }
    expect(cellAt(v, -1, 10)).toBeNull();
    expect(cellAt(v, 10, 423.5)).toBeNull();
    // Off the matrix in a letterboxed canvas.
    expect(cellAt(fitView(100, 600, 400), 50, 50)).toBeNull();
  });

  it('zooms about the cursor: the cell under it stays under it', () => {
    const v = fitView(1000, 500, 500);
    const x = 123, y = 321;
    const before = cellAt(v, x, y);
    const z = zoomAt(v, x, y, 4);
    expect(z.scale).toBeCloseTo(2, 12);
    expect(cellAt(z, x, y)).toEqual(before);
    const back = zoomAt(z, x, y, 1 / 4);
    expect(isFit(back)).toBe(true);
    expect(back.left).toBeCloseTo(0, 9);
    // Never beyond the maximum zoom nor below the fit.
    expect(zoomAt(v, 0, 0, 1e9).scale).toBe(MAX_PX_PER_CELL);
    expect(zoomAt(v, 0, 0, 1e-9).scale).toBe(v.scale);
  });

  it('keeps a zoomed view on the matrix while panning', () => {
    const z = zoomAt(fitView(1000, 500, 500), 250, 250, 5); // 2.5 px per cell, 200 cells in sight
    const left = panBy(z, 10_000, 0);
    expect(left.left).toBe(0);
    const right = panBy(z, -10_000, -10_000);
    expect(right.left).toBeCloseTo(800, 9);
    expect(right.top).toBeCloseTo(800, 9);
    const moved = panBy(z, -25, 0); // drag left by 25 px: 10 cells further right
    expect(moved.left - z.left).toBeCloseTo(10, 9);
    // A fit view cannot pan.
    const f = fitView(1000, 500, 500);
    expect(panBy(f, 40, 40)).toEqual(f);
    expect(clampView({ ...z, left: -50 }).left).toBe(0);
  });

  it('centres on a cell and resizes keeping the centre', () => {
    const z = zoomAt(fitView(1000, 500, 500), 0, 0, 10);
    const c = centreOn(z, 500, 600);
    expect(cellAt(c, 250, 250)).toEqual({ i: 500, j: 600 });
    const r = resizeView(c, 700, 300);
    expect(r.scale).toBe(c.scale);
    expect(cellAt(r, 350, 150)).toEqual({ i: 500, j: 600 });
    expect(isFit(resizeView(fitView(100, 200, 200), 300, 300))).toBe(true);
  });

  it('asks the core for the visible window at device pixels, never more pixels than cells', () => {
    // Whole 100 000-frame matrix on 400 css px at dpr 2: 800 × 800 pixels, all cells.
    const big = imageRequest(fitView(100_000, 400, 400), 2);
    expect(big).toMatchObject({ row0: 0, row1: 100_000, col0: 0, col1: 100_000, width: 800, height: 800, x: 0, y: 0, w: 400, h: 400 });
    // 282 frames on 400 px at dpr 2: one pixel per cell (the canvas scales it up, unsmoothed).
    const small = imageRequest(fitView(282, 400, 400), 2);
    expect(small).toMatchObject({ row0: 0, row1: 282, col0: 0, col1: 282, width: 282, height: 282 });
    // Zoomed in: whole cells covering the canvas, drawn where they fall.
    const z = panBy(zoomAt(fitView(1000, 500, 500), 0, 0, 8), -3, -7); // 4 px per cell
    const q = imageRequest(z, 1);
    expect(q).not.toBeNull();
    if (!q) return;
    expect(q.col0).toBe(Math.floor(z.left));
    expect(q.col1 - q.col0).toBeGreaterThanOrEqual(125);
    expect(q.width).toBe(q.col1 - q.col0);
    expect(q.x).toBeCloseTo(xOfCol(z, q.col0), 12);
    expect(q.x).toBeLessThanOrEqual(0);
    expect(q.x + q.w).toBeGreaterThanOrEqual(500);
    expect(imageRequest(fitView(0, 100, 100), 1)).toBeNull();
  });

  it('decimates contour rows to about two per css px, keeping the last row in sight', () => {
    const all = contourRows(fitView(200, 400, 400));
    expect(all).toEqual(Array.from({ length: 200 }, (_, k) => k));
    const dec = contourRows(fitView(100_000, 500, 500)); // 0.005 px per row
    expect(dec.length).toBeGreaterThan(900);
    expect(dec.length).toBeLessThan(1100);
    expect(dec[0]).toBe(0);
    expect(dec.at(-1)).toBe(99_999);
    const steps = new Set(dec.slice(1, -1).map((r, k) => r - (dec[k] ?? 0)));
    expect(steps.size).toBe(1);
  });
});
