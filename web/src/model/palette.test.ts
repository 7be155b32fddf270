import { afterEach, describe, expect, it } from 'vitest';
import { closestPair, deltaE2000, parseHex, simulate, toLab, VISIONS, type Rgb as VisionRgb } from './colour-vision';
import { colours, hex, onPaletteChange, PALETTE_NAMES, PALETTES, paletteName, rgbOf, setPalette, type Colours } from './palette';
import { phaseColour } from './phases';

/**
 * The stated bound: every two colours of a categorical set differ by at least this CIEDE2000
 * under normal vision and simulated protanopia, deuteranopia and tritanopia (Machado 2009,
 * severity 1). ΔE00 ≈ 2 is a just-noticeable difference; 10 is "clearly another colour" for
 * the small areas drawn here (Okabe–Ito's closest pair, orange/purple for tritanopes, is 10.9).
 */
const MIN_DELTA_E = 10;

/** The categorical sets a palette draws side by side. */
function categoricalSets(c: Colours): Record<string, string[]> {
  return {
    'reference matches + no match': [...c.matches, c.noMatch],
    'segment clusters + lone segment': [...c.clusters, c.loneSegment],
    'reference phases': Object.values(c.phases),
    'histogram series': [...c.series],
  };
}

/** `hsl(h, s%, l%)` → sRGB (the paper palette's agreement scale). */
function cssRgb(colour: string): VisionRgb {
  const m = /^hsl\((\d+), (\d+)%, (\d+)%\)$/.exec(colour);
  if (!m) return parseHex(colour);
  const hue = Number(m[1]), s = Number(m[2]) / 100, l = Number(m[3]) / 100;
  const k = (n: number) => (n + hue / 30) % 12;
  const a = s * Math.min(l, 1 - l);
  const f = (n: number) => 255 * (l - a * Math.max(-1, Math.min(k(n) - 3, Math.min(9 - k(n), 1))));
  return [f(0), f(8), f(4)];
}

/** WCAG 2 contrast ratio of two colours. */
function contrast(a: VisionRgb, b: VisionRgb): number {
  const lum = (c: VisionRgb) => {
    const [r, g, bl] = c.map((v) => {
      const x = v / 255;
      return x <= 0.03928 ? x / 12.92 : ((x + 0.055) / 1.055) ** 2.4;
    }) as [number, number, number];
    return 0.2126 * r + 0.7152 * g + 0.0722 * bl;
  };
  const [hi, lo] = [lum(a), lum(b)].sort((x, y) => y - x) as [number, number];
  return (hi + 0.05) / (lo + 0.05);
}

afterEach(() => setPalette('paper'));

describe('colour-vision arithmetic', () => {
  it('CIEDE2000 equals Sharma, Wu & Dalal’s test data', () => {
    // Pairs 1, 7, 13, 17, 25 and 34 of the 34-pair table.
    const pairs: [[number, number, number], [number, number, number], number][] = [
      [[50, 2.6772, -79.7751], [50, 0, -82.7485], 2.0425],
      [[50, 0, 0], [50, -1, 2], 2.3669],
      [[50, 2.49, -0.001], [50, -2.49, 0.0011], 7.2195],
      [[50, 2.5, 0], [73, 25, -18], 27.1492],
      [[60.2574, -34.0099, 36.2677], [60.4626, -34.1751, 39.4387], 1.2644],
      [[2.0776, 0.0795, -1.135], [0.9033, -0.0636, -0.5514], 0.9082],
    ];
    for (const [a, b, want] of pairs) expect(deltaE2000(a, b)).toBeCloseTo(want, 4);
  });

  it('sRGB ↔ Lab and the dichromacy matrices', () => {
    const white = toLab([255, 255, 255]);
    expect(white[0]).toBeCloseTo(100, 3);
    expect(Math.abs(white[1]) + Math.abs(white[2])).toBeLessThan(0.01);
    expect(toLab([255, 0, 0]).map((v) => Math.round(v))).toEqual([53, 80, 67]);
    // Greys stay grey (every Machado row sums to 1); red and green meet for a deuteranope.
    for (const v of VISIONS) simulate([128, 128, 128], v).forEach((c) => expect(c).toBeCloseTo(128, 0));
    const red = toLab(simulate(parseHex('#d62728'), 'deuteranopia')), green = toLab(simulate(parseHex('#2ca02c'), 'deuteranopia'));
    expect(deltaE2000(red, green)).toBeLessThan(MIN_DELTA_E);
    expect(deltaE2000(toLab(parseHex('#d62728')), toLab(parseHex('#2ca02c')))).toBeGreaterThan(50);
  });

  it('the check fails for a palette that is not colour-blind safe (Tableau 10)', () => {
    const tab10 = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22', '#17becf'];
    expect(closestPair(tab10, 'normal').deltaE).toBeGreaterThan(MIN_DELTA_E);
    expect(closestPair(tab10, 'protanopia').deltaE).toBeLessThan(MIN_DELTA_E);
    expect(closestPair(tab10, 'deuteranopia').deltaE).toBeLessThan(MIN_DELTA_E);
  });
});

describe('palettes', () => {
  for (const name of PALETTE_NAMES) {
    const c = PALETTES[name];
    for (const [what, set] of Object.entries(categoricalSets(c))) {
      it(`${name}: ${what} pairwise ≥ ${MIN_DELTA_E} ΔE00 under normal vision, protanopia, deuteranopia, tritanopia`, () => {
        expect(new Set(set.map((s) => s.toLowerCase())).size).toBe(set.length);
        for (const v of VISIONS) {
          const p = closestPair(set, v);
          expect(p.deltaE, `${v}: ${set[p.i]} vs ${set[p.j]}`).toBeGreaterThanOrEqual(MIN_DELTA_E);
        }
      });
    }

    it(`${name}: text on every agreement cell, phase and sequential step has WCAG contrast ≥ 4.5`, () => {
      setPalette(name);
      for (let k = 0; k <= 20; k++) {
        const s = c.agreement(k / 20);
        expect(contrast(cssRgb(s.fill), parseHex(s.text)), `agreement ${k / 20}`).toBeGreaterThanOrEqual(4.5);
      }
      expect(contrast(parseHex(c.alone.fill), parseHex(c.alone.text))).toBeGreaterThanOrEqual(4.5);
      for (const ph of ['rest', 'reaching', 'grasp', 'retraction', 'other'] as const) {
        const s = phaseColour(ph);
        expect(s.fill).toBe(c.phases[ph]);
        expect(contrast(parseHex(s.fill), parseHex(s.text))).toBeGreaterThanOrEqual(4.5);
      }
    });
  }

  it('safe: the agreement matrix and the sweep scale are read by lightness alone, for every vision', () => {
    const c = PALETTES.safe;
    for (const scale of [(t: number) => cssRgb(c.agreement(t).fill), (t: number) => c.sequential(t) as VisionRgb]) {
      for (const v of VISIONS) {
        const L = Array.from({ length: 11 }, (_, k) => toLab(simulate(scale(k / 10), v))[0]);
        for (let k = 1; k < L.length; k++) expect(L[k] ?? 0, `${v} step ${k}`).toBeGreaterThan((L[k - 1] ?? 0) + 3);
        expect((L[10] ?? 0) - (L[0] ?? 0), v).toBeGreaterThan(60);
      }
    }
  });

  it('Fig. 7 agreements half a scale apart: lost for dichromats in the paper palette, kept in the safe one', () => {
    /** The closest two agreements on a 0.05 grid at least 0.5 apart, as seen with `v`. */
    const closest = (c: Colours, v: (typeof VISIONS)[number]) => {
      const lab = Array.from({ length: 21 }, (_, k) => toLab(simulate(cssRgb(c.agreement(k / 20).fill), v)));
      let best = Infinity;
      for (let i = 0; i < 21; i++) for (let j = i + 10; j < 21; j++) best = Math.min(best, deltaE2000(lab[i] ?? [0, 0, 0], lab[j] ?? [0, 0, 0]));
      return best;
    };
    // Red → yellow → green rises to yellow and falls to green in lightness: e.g. 0.35 and 0.9 meet.
    expect(closest(PALETTES.paper, 'normal')).toBeGreaterThan(15);
    expect(closest(PALETTES.paper, 'deuteranopia')).toBeLessThan(2);
    expect(closest(PALETTES.paper, 'protanopia')).toBeLessThan(2);
    for (const v of VISIONS) expect(closest(PALETTES.safe, v), v).toBeGreaterThan(25);
  });

  it('the SSSM contours are not red against green in the safe palette', () => {
    const o = PALETTES.safe.sssmOverlay;
    for (const v of VISIONS) expect(deltaE2000(toLab(simulate(parseHex(o.upper), v)), toLab(simulate(parseHex(o.lower), v)))).toBeGreaterThanOrEqual(MIN_DELTA_E);
    expect(o.lowerDash.length).toBeGreaterThan(0);
    expect(PALETTES.paper.sssm).toBe('paper');
    expect(PALETTES.safe.sssm).toBe('safe');
  });

  it('switching tells every listener once and changes what colours() gives', () => {
    const seen: string[] = [];
    const off = onPaletteChange((p) => seen.push(p));
    expect(paletteName()).toBe('paper');
    setPalette('paper');
    expect(seen).toEqual([]);
    setPalette('safe');
    expect(colours()).toBe(PALETTES.safe);
    expect(phaseColour('grasp').fill).toBe(PALETTES.safe.phases.grasp);
    off();
    setPalette('paper');
    expect(seen).toEqual(['safe']);
    expect(colours().name).toBe('paper');
  });

  it('hex and rgbOf round-trip', () => {
    expect(hex(rgbOf('#0072B2'))).toBe('#0072b2');
    expect(rgbOf('nonsense')).toEqual([0, 0, 0]);
  });
});
