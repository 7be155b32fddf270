// The one table of keyboard shortcuts. Keys are scoped to the app and ignored while the
// user types in a field; Alt chords and Ctrl/Meta chords other than undo/redo are left to
// the browser (Alt+← is Back, Alt+digit switches tabs).
import { NUMBER_LABELS } from './annotation-edit';

/** What a shortcut does. */
export type Action =
  | { type: 'toggle-play' }
  | { type: 'step'; frames: number }
  | { type: 'first' }
  | { type: 'last' }
  | { type: 'speed'; dir: -1 | 0 | 1 }
  | { type: 'reset-camera' }
  | { type: 'help' }
  | { type: 'escape' }
  // The annotation editor: the active set of the open trial.
  | { type: 'boundary' }
  /** `key`: 0–4 for keys 1–5; `label`: the default label (the trial's own label of that phase is used when it has one). */
  | { type: 'label'; label: string; key: number }
  | { type: 'free-label' }
  | { type: 'nudge'; frames: number }
  | { type: 'split' }
  | { type: 'merge'; dir: 1 | -1 }
  | { type: 'select'; dir: 1 | -1 }
  | { type: 'delete' }
  | { type: 'undo' }
  | { type: 'redo' };

/** The parts of a KeyboardEvent the map looks at. */
export interface KeyLike {
  key: string;
  shiftKey: boolean;
  ctrlKey: boolean;
  altKey: boolean;
  metaKey: boolean;
}

/** One row of the table: the keys as shown in the help overlay, and what they do. */
export interface Binding {
  keys: string;
  description: string;
  match: (e: KeyLike) => boolean;
  action: Action;
  /** True for Ctrl (or ⌘) chords; the others match only without Ctrl, ⌘ and Alt. */
  chord?: boolean;
  /** Heading of the help overlay's section (`Playback` when absent). */
  group?: string;
  /** False for the second key of a pair the row before names (`N / P`): not listed again. */
  help?: false;
}

const plain = (key: string) => (e: KeyLike) => e.key === key && !e.shiftKey;
const plainOrShift = (key: string) => (e: KeyLike) => e.key === key;
const ANNOTATING = 'Annotating';

const shifted = (key: string) => (e: KeyLike) => e.key === key && e.shiftKey;
const anyShift = (...keys: string[]) => (e: KeyLike) => keys.includes(e.key);

/** Every shortcut, in the order the help overlay lists them. */
export const KEYMAP: readonly Binding[] = [
  { keys: 'Space', description: 'play / pause', match: anyShift(' '), action: { type: 'toggle-play' } },
  { keys: '→', description: 'next frame', match: plain('ArrowRight'), action: { type: 'step', frames: 1 } },
  { keys: '←', description: 'previous frame', match: plain('ArrowLeft'), action: { type: 'step', frames: -1 } },
  { keys: 'Shift+→, Page Down', description: '10 frames forward', match: (e) => shifted('ArrowRight')(e) || e.key === 'PageDown', action: { type: 'step', frames: 10 } },
  { keys: 'Shift+←, Page Up', description: '10 frames back', match: (e) => shifted('ArrowLeft')(e) || e.key === 'PageUp', action: { type: 'step', frames: -10 } },
  { keys: 'Home', description: 'first frame', match: anyShift('Home'), action: { type: 'first' } },
  { keys: 'End', description: 'last frame', match: anyShift('End'), action: { type: 'last' } },
  { keys: '−', description: 'slower', match: anyShift('-', '_'), action: { type: 'speed', dir: -1 } },
  { keys: '+', description: 'faster', match: anyShift('+', '='), action: { type: 'speed', dir: 1 } },
  { keys: '0', description: 'real-time speed (1×)', match: anyShift('0'), action: { type: 'speed', dir: 0 } },
  { keys: 'R', description: 'reset the 3D camera', match: anyShift('r', 'R'), action: { type: 'reset-camera' } },
  { keys: '?', description: 'show / hide this help', match: anyShift('?'), action: { type: 'help' } },
  { keys: 'Esc', description: 'close dialogs; deselect', match: anyShift('Escape'), action: { type: 'escape' } },
  ...(['rest', 'reaching', 'grasp', 'retraction', 'rest'] as const).map((name, k): Binding => ({
    keys: String(k + 1), description: `label the segment ${name} (the trial’s own ${name} label, shown beside the lane; else ${NUMBER_LABELS[k]})`, group: ANNOTATING,
    match: plainOrShift(String(k + 1)), action: { type: 'label', label: NUMBER_LABELS[k] ?? name, key: k },
  })),
  { keys: 'Enter', description: 'boundary at the playhead (also while playing)', group: ANNOTATING, match: anyShift('Enter'), action: { type: 'boundary' } },
  { keys: 'L', description: 'free label for the segment…', group: ANNOTATING, match: anyShift('l', 'L'), action: { type: 'free-label' } },
  { keys: 'N / P', description: 'select the next / previous segment or boundary', group: ANNOTATING, match: anyShift('n', 'N'), action: { type: 'select', dir: 1 } },
  { keys: 'P', description: 'select the previous segment or boundary', group: ANNOTATING, match: anyShift('p', 'P'), action: { type: 'select', dir: -1 }, help: false },
  { keys: ', / .', description: 'nudge the selected boundary 1 frame back / on', group: ANNOTATING, match: plain(','), action: { type: 'nudge', frames: -1 } },
  { keys: '.', description: 'nudge the selected boundary 1 frame on', group: ANNOTATING, match: plain('.'), action: { type: 'nudge', frames: 1 }, help: false },
  { keys: 'Shift+, / Shift+.', description: 'nudge the selected boundary 10 frames', group: ANNOTATING, match: (e) => e.key === '<' || shifted(',')(e), action: { type: 'nudge', frames: -10 } },
  { keys: 'Shift+.', description: 'nudge 10 frames on', group: ANNOTATING, match: (e) => e.key === '>' || shifted('.')(e), action: { type: 'nudge', frames: 10 }, help: false },
  { keys: 'X', description: 'split the segment in the middle', group: ANNOTATING, match: anyShift('x', 'X'), action: { type: 'split' } },
  { keys: 'M / Shift+M', description: 'merge the segment with the next / previous', group: ANNOTATING, match: plain('m'), action: { type: 'merge', dir: 1 } },
  { keys: 'Shift+M', description: 'merge with the previous', group: ANNOTATING, match: (e) => e.key === 'M', action: { type: 'merge', dir: -1 }, help: false },
  { keys: 'Backspace, Delete', description: 'delete the selected boundary or segment', group: ANNOTATING, match: anyShift('Backspace', 'Delete'), action: { type: 'delete' } },
  { keys: 'Ctrl+Z', description: 'undo', group: ANNOTATING, chord: true, match: (e) => e.key.toLowerCase() === 'z' && !e.shiftKey, action: { type: 'undo' } },
  { keys: 'Ctrl+Shift+Z, Ctrl+Y', description: 'redo', group: ANNOTATING, chord: true,
    match: (e) => (e.key.toLowerCase() === 'z' && e.shiftKey) || e.key.toLowerCase() === 'y', action: { type: 'redo' } },
];

/** Rows the help overlay shows (pairs once). */
export const HELP_ROWS: readonly Binding[] = KEYMAP.filter((b) => b.help !== false);

/** The action bound to `e`, or null (Alt chords and unbound Ctrl/Meta chords are never taken). */
export function actionFor(e: KeyLike): Action | null {
  if (e.altKey) return null;
  const chord = e.ctrlKey || e.metaKey;
  return KEYMAP.find((b) => (b.chord === true) === chord && b.match(e))?.action ?? null;
}

/** Elements whose own Enter key activates them (Enter there is not the boundary key). */
export function isActivatable(t: TargetLike & { getAttribute?: (n: string) => string | null } | null): boolean {
  if (!t) return false;
  const tag = (t.tagName ?? '').toLowerCase();
  const role = t.getAttribute?.('role') ?? '';
  return tag === 'button' || tag === 'a' || tag === 'summary' || ['button', 'tab', 'link', 'menuitem', 'option'].includes(role);
}

/** The parts of an event target the map needs to decide whether the user is typing. */
export interface TargetLike {
  tagName?: string;
  isContentEditable?: boolean;
  type?: string;
}

/** Text fields, menus and editable content keep their keys (Escape still closes dialogs). */
export function isTypingTarget(t: TargetLike | null): boolean {
  if (!t) return false;
  const tag = (t.tagName ?? '').toLowerCase();
  return tag === 'input' || tag === 'textarea' || tag === 'select' || t.isContentEditable === true;
}
