import { describe, expect, it } from 'vitest';
import { actionFor, isTypingTarget, KEYMAP } from './keymap';

const key = (k: string, mods: Partial<{ shiftKey: boolean; ctrlKey: boolean; altKey: boolean; metaKey: boolean }> = {}) =>
  ({ key: k, shiftKey: false, ctrlKey: false, altKey: false, metaKey: false, ...mods });

describe('keymap', () => {
  it('maps the transport keys', () => {
    expect(actionFor(key(' '))).toEqual({ type: 'toggle-play' });
    expect(actionFor(key('ArrowRight'))).toEqual({ type: 'step', frames: 1 });
    expect(actionFor(key('ArrowLeft'))).toEqual({ type: 'step', frames: -1 });
    expect(actionFor(key('ArrowRight', { shiftKey: true }))).toEqual({ type: 'step', frames: 10 });
    expect(actionFor(key('ArrowLeft', { shiftKey: true }))).toEqual({ type: 'step', frames: -10 });
    expect(actionFor(key('PageDown'))).toEqual({ type: 'step', frames: 10 });
    expect(actionFor(key('Home'))).toEqual({ type: 'first' });
    expect(actionFor(key('End'))).toEqual({ type: 'last' });
    expect(actionFor(key('-'))).toEqual({ type: 'speed', dir: -1 });
    expect(actionFor(key('+', { shiftKey: true }))).toEqual({ type: 'speed', dir: 1 });
    expect(actionFor(key('='))).toEqual({ type: 'speed', dir: 1 });
    expect(actionFor(key('0'))).toEqual({ type: 'speed', dir: 0 });
    expect(actionFor(key('?', { shiftKey: true }))).toEqual({ type: 'help' });
  });
  it('leaves browser chords and unknown keys alone', () => {
    expect(actionFor(key('ArrowLeft', { altKey: true }))).toBeNull(); // Chrome's Back
    expect(actionFor(key(' ', { ctrlKey: true }))).toBeNull();
    expect(actionFor(key('r', { metaKey: true }))).toBeNull(); // reload
    expect(actionFor(key('q'))).toBeNull();
  });
  it('has one action per key (no binding shadows another)', () => {
    const probe = [' ', 'ArrowRight', 'ArrowLeft', 'PageUp', 'PageDown', 'Home', 'End', '-', '+', '=', '0', 'r', '?', 'Escape'];
    for (const k of probe) for (const shiftKey of [false, true]) {
      const hits = KEYMAP.filter((b) => b.match(key(k, { shiftKey })));
      expect(hits.length, `${shiftKey ? 'Shift+' : ''}${k}`).toBeLessThanOrEqual(1);
    }
  });
  it('treats fields and menus as typing targets', () => {
    expect(isTypingTarget({ tagName: 'INPUT' })).toBe(true);
    expect(isTypingTarget({ tagName: 'textarea' })).toBe(true);
    expect(isTypingTarget({ tagName: 'SELECT' })).toBe(true);
    expect(isTypingTarget({ tagName: 'DIV', isContentEditable: true })).toBe(true);
    expect(isTypingTarget({ tagName: 'BUTTON' })).toBe(false);
    expect(isTypingTarget(null)).toBe(false);
  });
});
