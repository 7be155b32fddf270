// The 3D hand's tool row (the Workbench and the Live page): mesh or skeleton, right or left
// hand, and whatever else the page adds (wrist mode, camera reset). Holds the choice, so it
// applies to a hand view created later (after the core is loaded) and is kept across pages.
import { h } from './dom';
import type { Handedness, HandStyle } from './hand3d';

/** What the row can tell its page. */
export interface HandChoice {
  style: HandStyle;
  hand: Handedness;
}

const STYLES: readonly [HandStyle, string, string][] = [
  ['mesh', 'Mesh', 'a skinned hand (the WebXR generic hand) posed by the joints'],
  ['skeleton', 'Skeleton', 'joints as spheres and bones as cylinders'],
];
const HANDS: readonly [Handedness, string, string][] = [
  ['right', 'Right', 'a right hand, as the glove measured'],
  ['left', 'Left', 'a left hand: the joints mirrored'],
];

/** A group of toggle buttons, one pressed. */
function segmented<T extends string>(label: string, options: readonly [T, string, string][], value: T, pick: (v: T) => void): { root: HTMLElement; set(v: T): void } {
  const buttons = new Map<T, HTMLButtonElement>();
  const root = h('div', { class: 'segmented', role: 'group', 'aria-label': label });
  for (const [v, text, title] of options) {
    const b = h('button', { type: 'button', 'aria-pressed': v === value ? 'true' : 'false', title }, text);
    b.addEventListener('click', () => pick(v));
    buttons.set(v, b);
    root.append(b);
  }
  return { root, set: (v) => { for (const [k, b] of buttons) b.setAttribute('aria-pressed', k === v ? 'true' : 'false'); } };
}

export class HandTools {
  /** The row (put at the top of the 3D view). */
  readonly root: HTMLElement;
  private value: HandChoice;
  private readonly style: { set(v: HandStyle): void };
  private readonly side: { set(v: Handedness): void };

  /** `change` is called after every choice; `extra` follows the two groups. */
  constructor(initial: HandChoice, private readonly change: (c: HandChoice) => void, ...extra: HTMLElement[]) {
    this.value = { ...initial };
    const style = segmented('Hand drawn as', STYLES, initial.style, (v) => this.set({ ...this.value, style: v }));
    const side = segmented('Which hand', HANDS, initial.hand, (v) => this.set({ ...this.value, hand: v }));
    this.style = style;
    this.side = side;
    this.root = h('div', { class: 'view-tools' }, style.root, side.root, ...extra);
  }

  /** The choice shown. */
  get choice(): HandChoice {
    return { ...this.value };
  }

  /** Shows choice `c` and reports it. */
  set(c: HandChoice): void {
    this.value = { ...c };
    this.style.set(c.style);
    this.side.set(c.hand);
    this.change(this.choice);
  }
}
