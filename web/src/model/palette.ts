// The app's colours, in one place: every categorical and sequential colour
// the views draw — reference phases, computed and matched intervals, segment clusters, the
// Fig. 7 agreement matrix, the sweep heatmaps and histograms, the SSSM image and overlays —
// comes from the current palette. Two palettes: `paper` (the default: the paper's red/green
// in Fig. 2 and Fig. 7) and `safe` (Okabe–Ito categories, cividis scales, nothing told apart
// by red against green). Views read `colours()` when they draw and redraw on `onPaletteChange`.
import type { Phase } from './phases';

/** Colours of the SSSM image: paper Fig. 2, or colour-blind and greyscale safe. */
export type Palette = 'paper' | 'safe';

/** An sRGB colour, 0–255 per channel. */
export type Rgb = [number, number, number];

/** A fill and the text colour that reads on it. */
export interface Swatch {
  fill: string;
  text: string;
}

/** Everything a palette colours. Categorical lists are cycled by index. */
export interface Colours {
  name: Palette;
  /** Shown in the setting. */
  label: string;
  /** Reference intervals and the computed intervals matched to them (Compare, Fig. 5). */
  matches: readonly string[];
  /** A computed interval matching no reference interval. */
  noMatch: string;
  /** Segment clusters (timeline, SSSM squares) of ≥ 2 segments. */
  clusters: readonly string[];
  /** A segment alone in its cluster. */
  loneSegment: string;
  /** Reference-annotation phases. */
  phases: Readonly<Record<Phase, string>>;
  /** Computed segments without a cluster colour, alternating. */
  segmentFill: readonly [string, string];
  /** Fig. 7 cell of agreement `a` ∈ [0, 1] (0: split or mixed, 1: the cluster is the class). */
  agreement(a: number): Swatch;
  /** What the agreement colours mean, for the matrix legend. */
  agreementLegend: string;
  /** The "unidentified" column's cells. */
  alone: Swatch;
  /** Sequential scale at `t` ∈ [0, 1], brighter is better (sweep heatmaps). */
  sequential(t: number): Rgb;
  /** Name of the sequential scale, for legends. */
  scaleName: string;
  /** Two series (histograms: offsets, cuts; Live: the pending cut). */
  series: readonly [string, string];
  /** The core's SSSM image palette (raster.rs); the same name. */
  sssm: Palette;
  /** SSSM overlays: contours (the lower one dashed when `lowerDash` is not empty), squares, crosshair. */
  sssmOverlay: { upper: string; lower: string; lowerDash: readonly number[]; square: string; cross: string };
  /** The core's SSSM image colours (raster.rs), for the legend. */
  sssmLegend: { near: string; far: string; empty: string };
}

/** `#rrggbb` of an RGB triple. */
export function hex([r, g, b]: readonly [number, number, number]): string {
  return `#${[r, g, b].map((v) => Math.round(v).toString(16).padStart(2, '0')).join('')}`;
}

/** RGB of `#rrggbb` (0, 0, 0 for anything else). */
export function rgbOf(colour: string): Rgb {
  const m = /^#([0-9a-f]{2})([0-9a-f]{2})([0-9a-f]{2})$/i.exec(colour);
  return m ? [parseInt(m[1] ?? '0', 16), parseInt(m[2] ?? '0', 16), parseInt(m[3] ?? '0', 16)] : [0, 0, 0];
}

/** Black or white, whichever contrasts more with `rgb` (WCAG relative luminance). */
export function textOn(rgb: readonly [number, number, number]): '#000000' | '#ffffff' {
  const lin = rgb.map((v) => {
    const c = v / 255;
    return c <= 0.03928 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
  });
  const l = 0.2126 * (lin[0] ?? 0) + 0.7152 * (lin[1] ?? 0) + 0.0722 * (lin[2] ?? 0);
  return (l + 0.05) / 0.05 >= 1.05 / (l + 0.05) ? '#000000' : '#ffffff';
}

/** Piecewise-linear scale through `stops` at `t` ∈ [0, 1] (clamped; NaN gives the first stop). */
export function interpolate(stops: readonly (readonly [number, number, number])[], t: number): Rgb {
  const x = Number.isFinite(t) ? Math.min(1, Math.max(0, t)) : 0;
  const f = x * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(f));
  const u = f - i;
  const a = stops[i] ?? [0, 0, 0], b = stops[i + 1] ?? [0, 0, 0];
  return [0, 1, 2].map((c) => Math.round((a[c] ?? 0) + ((b[c] ?? 0) - (a[c] ?? 0)) * u)) as Rgb;
}

/** Viridis (matplotlib), 5 stops: perceptually uniform. */
export const VIRIDIS: readonly (readonly [number, number, number])[] = [
  [68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37],
];

/** Cividis (Nuñez et al. 2018, matplotlib), 9 stops: blue to yellow, near-identical for dichromats. */
export const CIVIDIS: readonly (readonly [number, number, number])[] = [
  [0, 34, 78], [18, 53, 112], [59, 73, 108], [87, 93, 109], [112, 113, 115],
  [138, 134, 120], [165, 156, 116], [195, 179, 105], [254, 232, 56],
];

/** Okabe & Ito (2008) categorical colours. */
const OKABE_ITO = { black: '#000000', orange: '#E69F00', sky: '#56B4E9', green: '#009E73', yellow: '#F0E442', blue: '#0072B2', vermillion: '#D55E00', purple: '#CC79A7' } as const;
const O = OKABE_ITO;
/** A light grey for "none" (no match, lone segment, other phase): apart from every category. */
const NONE = '#dddddd';

const swatch = (rgb: Rgb): Swatch => ({ fill: hex(rgb), text: textOn(rgb) });

/** Every palette by name. */
export const PALETTES: Readonly<Record<Palette, Colours>> = {
  paper: {
    name: 'paper',
    label: 'Paper colours',
    matches: [O.orange, O.sky, O.green, O.yellow, O.blue, O.vermillion, O.purple],
    noMatch: NONE,
    // Paul Tol's muted scheme (nine colours; dark and light ones, labels take `textOn`).
    clusters: ['#332288', '#88CCEE', '#44AA99', '#117733', '#999933', '#DDCC77', '#CC6677', '#882255', '#AA4499'],
    loneSegment: NONE,
    phases: { rest: O.sky, reaching: O.orange, grasp: O.green, retraction: O.purple, other: NONE },
    segmentFill: ['#34495e', '#5f7287'],
    // Paper Fig. 7: red (0) over yellow to green (1), light enough for black text.
    agreement: (a) => ({ fill: `hsl(${Math.round(120 * Math.max(0, Math.min(1, a)))}, 75%, 72%)`, text: '#000000' }),
    agreementLegend: 'green: the cluster is the class, yellow to red: split or mixed',
    alone: { fill: '#d5d9de', text: '#000000' },
    scaleName: 'viridis',
    sequential: (t) => interpolate(VIRIDIS, t),
    series: [O.blue, O.vermillion],
    sssm: 'paper',
    // Paper Fig. 2: upper red, lower green.
    sssmOverlay: { upper: '#ff2a2a', lower: '#1fd15a', lowerDash: [], square: '#ffb000', cross: '#ffffff' },
    sssmLegend: { near: 'rgb(255,255,255)', far: 'rgb(60,60,60)', empty: 'rgb(35,60,150)' },
  },
  safe: {
    name: 'safe',
    label: 'Colour-blind safe',
    matches: [O.blue, O.orange, O.green, O.purple, O.sky, O.vermillion, O.yellow, O.black],
    noMatch: NONE,
    clusters: [O.blue, O.orange, O.green, O.purple, O.sky, O.vermillion, O.yellow, O.black],
    loneSegment: NONE,
    // Told apart by lightness as well: light sky rest, orange reach, dark blue grasp, yellow retract.
    phases: { rest: O.sky, reaching: O.orange, grasp: O.blue, retraction: O.yellow, other: NONE },
    segmentFill: ['#222222', '#6e6e6e'],
    // Cividis: agreement reads as dark blue (split or mixed) to yellow (the class), by lightness.
    agreement: (a) => swatch(interpolate(CIVIDIS, a)),
    agreementLegend: 'bright yellow: the cluster is the class, grey to dark blue: split or mixed',
    alone: swatchOf(NONE),
    scaleName: 'cividis',
    sequential: (t) => interpolate(CIVIDIS, t),
    series: [O.blue, O.orange],
    sssm: 'safe',
    // Okabe–Ito orange and sky blue, the lower one dashed too: told apart without hue.
    sssmOverlay: { upper: O.orange, lower: O.sky, lowerDash: [5, 3], square: O.yellow, cross: '#ffffff' },
    sssmLegend: { near: 'rgb(255,255,255)', far: 'rgb(120,120,120)', empty: 'rgb(10,30,70)' },
  },
};

/** Every palette name, the setting's options in order. */
export const PALETTE_NAMES: readonly Palette[] = ['paper', 'safe'];

/** True for a palette name (settings read back from storage). */
export function isPalette(v: unknown): v is Palette {
  return v === 'paper' || v === 'safe';
}

let current: Palette = 'paper';
const listeners = new Set<(p: Palette) => void>();

/** The current palette's colours. */
export function colours(): Colours {
  return PALETTES[current];
}

/** The current palette's name. */
export function paletteName(): Palette {
  return current;
}

/** Switches the palette and tells every listener (nothing when unchanged). */
export function setPalette(p: Palette): void {
  if (p === current) return;
  current = p;
  for (const l of [...listeners]) l(p);
}

/** Calls `l` after every palette change; returns the unsubscribe. */
export function onPaletteChange(l: (p: Palette) => void): () => void {
  listeners.add(l);
  return () => listeners.delete(l);
}

/** The swatch of `fill` (`#rrggbb`) with the text colour that reads on it. */
export function swatchOf(fill: string): Swatch {
  return { fill, text: textOn(rgbOf(fill)) };
}
