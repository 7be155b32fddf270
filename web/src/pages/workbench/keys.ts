// The workbench's keyboard: the shortcuts of `model/keymap.ts` applied to playback, the 3D
// camera, the help overlay and the annotation editor. Keys are ignored while the user types
// in a field or a prompt of the editor is open; playback and editing keys act only while the
// workbench page is shown, help (?) and Escape on every page.
import { actionFor, isActivatable, isTypingTarget, type Action } from '../../model/keymap';
import type { HelpOverlay } from '../../view/help';
import type { Annotations } from './annotations';
import type { Playback } from './playback';

/** What the keys act on. */
export interface KeyTargets {
  playback: Playback;
  help: HelpOverlay;
  annotations: Annotations;
  resetCamera(): void;
  /** Escape with nothing else to close: the ghost hand goes. */
  clearGhost(): void;
  /** True while the workbench page is shown. */
  active(): boolean;
}

/** Listens to the document's keys for the workbench. */
export function installKeys(t: KeyTargets): void {
  document.addEventListener('keydown', (e) => onKey(t, e));
  // Space must not scroll the page or press the focused button a second time on release.
  document.addEventListener('keyup', (e) => { if (e.key === ' ' && !isTypingTarget(e.target as HTMLElement | null)) e.preventDefault(); });
}

function onKey(t: KeyTargets, e: KeyboardEvent): void {
  if (isTypingTarget(e.target as HTMLElement | null) || e.defaultPrevented) return;
  if (t.help.isOpen && e.key !== '?' && e.key !== 'Escape') return;
  // Another open dialog (a prompt, Generate…) has the keys: Esc closes it natively from any control.
  if ([...document.querySelectorAll('dialog[open]')].some((d) => d !== t.help.root)) return;
  const a = actionFor(e);
  if (!a) return;
  // Enter on a button, link or tab activates it; it is the boundary key elsewhere.
  if (a.type === 'boundary' && isActivatable(e.target as HTMLElement | null)) return;
  // Playback keys belong to the workbench page; help and Escape work everywhere.
  if (!t.active() && a.type !== 'help' && a.type !== 'escape') return;
  e.preventDefault();
  run(t, a);
}

function run(t: KeyTargets, a: Action): void {
  const p = t.playback;
  switch (a.type) {
    case 'toggle-play': p.toggle(); break;
    case 'step': p.pauseAt(p.frame + a.frames); break;
    case 'first': p.seek(0); break;
    case 'last': p.seek(Number.MAX_SAFE_INTEGER); break;
    case 'speed': p.changeSpeed(a.dir); break;
    case 'reset-camera': t.resetCamera(); break;
    case 'help': t.help.toggle(); break;
    case 'escape': if (t.help.isOpen) t.help.toggle(); else if (!t.annotations.escape()) t.clearGhost(); break;
    default: t.annotations.run(a, p.frame);
  }
}
