import { describe, expect, it } from 'vitest';
import { PALETTES } from '../model/palette';
import { maskColours, rgbOf } from './live-sssm';

describe('the live SSSM’s colours', () => {
  it('are the Workbench SSSM’s: its empty colour, the middle of its distance scale, its frame grey', () => {
    for (const p of Object.values(PALETTES)) {
      const c = maskColours(p);
      expect(c[0]).toEqual(rgbOf(p.sssmLegend.empty));
      const near = rgbOf(p.sssmLegend.near), far = rgbOf(p.sssmLegend.far);
      c[1].forEach((v, k) => expect(v).toBe(Math.round(((near[k] ?? 0) + (far[k] ?? 0)) / 2)));
      expect(c[2]).toEqual([207, 214, 222]);
      // Populated and empty cells are told apart (no white on white, as before).
      expect(c[0]).not.toEqual(c[1]);
    }
    expect(maskColours(PALETTES.paper)[0]).toEqual([35, 60, 150]);
    expect(maskColours(PALETTES.paper)[1]).toEqual([158, 158, 158]);
  });

  it('reads rgb() and #rrggbb', () => {
    expect(rgbOf('rgb(35,60,150)')).toEqual([35, 60, 150]);
    expect(rgbOf('rgb( 1, 2 ,3 )')).toEqual([1, 2, 3]);
    expect(rgbOf('#0072B2')).toEqual([0, 114, 178]);
    expect(rgbOf('nonsense')).toEqual([0, 0, 0]);
  });
});
