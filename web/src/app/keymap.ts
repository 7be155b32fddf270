// The one table of keyboard shortcuts. Keys are scoped to the app and ignored while the
// user types in a field; Ctrl/Alt/Meta chords are left to the browser (Alt+← is Back).

/** What a shortcut does. */
export type Action =
  | { type: 'toggle-play' }
  | { type: 'step'; frames: number }
  | { type: 'first' }
  | { type: 'last' }
  | { type: 'speed'; dir: -1 | 0 | 1 }
  | { type: 'reset-camera' }
  | { type: 'help' }
  | { type: 'escape' };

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
}

const plain = (key: string) => (e: KeyLike) => e.key === key && !e.shiftKey;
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
  { keys: 'Esc', description: 'close dialogs', match: anyShift('Escape'), action: { type: 'escape' } },
];

/** The action bound to `e`, or null (chords with Ctrl, Alt or Meta are never taken). */
export function actionFor(e: KeyLike): Action | null {
  if (e.ctrlKey || e.altKey || e.metaKey) return null;
  return KEYMAP.find((b) => b.match(e))?.action ?? null;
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
