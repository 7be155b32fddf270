// The app-wide colour setting: a native select in the header, so it is
// reached by Tab and changed with the arrow keys; it follows changes made elsewhere.
import { onPaletteChange, PALETTE_NAMES, PALETTES, paletteName, type Palette } from '../model/palette';
import { h } from './dom';

/** The palette select; `choose(p)` runs when the user picks `p`. */
export function paletteSelect(choose: (p: Palette) => void): HTMLSelectElement {
  const select = h('select', { class: 'palette-select', 'aria-label': 'Colour palette', title: 'Colours of every view (also the SSSM)' },
    ...PALETTE_NAMES.map((p) => h('option', { value: p }, PALETTES[p].label)));
  select.value = paletteName();
  select.addEventListener('change', () => {
    const p = PALETTE_NAMES.find((n) => n === select.value);
    if (p) choose(p);
  });
  onPaletteChange((p) => { select.value = p; });
  return select;
}
