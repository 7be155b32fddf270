// The timeline under the hand: transport buttons, speed, frame/time readout, and a track
// with a time ruler, the reference annotation as coloured phases, the computed segments
// (labelled with their method, numbered as the squares of the SSSM view), and the playhead,
// which is an accessible slider. Pointer scrubbing is applied on requestAnimationFrame.
import { displayLabel, intervalAt, phaseColour, phaseOf } from '../model/phases';
import { colours, onPaletteChange, swatchOf } from '../model/palette';
import {
  formatSeconds, frameAtX, xOfTime, playheadValueText, SPEEDS, timeTicks, xOfFrame, xOfFrameEdge, formatSpeed,
} from '../model/timeline-math';
import type { Interval } from '../model/trial';
import { h, trackContext } from './dom';
import { icon, type IconName } from './icons';

/** What the timeline asks the app to do. */
export interface TimelineActions {
  seek(frame: number): void;
  togglePlay(): void;
  step(frames: number): void;
  first(): void;
  last(): void;
  setSpeed(speed: number): void;
  /** Scrubbing started (true) or ended (false); playback pauses while scrubbing. */
  scrubbing(active: boolean): void;
}

/** The trial the timeline shows. */
export interface TimelineTrial {
  nFrames: number;
  /** Seconds since the first frame, one per frame. */
  timeS: Float64Array;
  /** Reference annotation, half-open 0-based. */
  intervals: Interval[];
}

const RULER_PX = 18;
const LANE_PX = 30;
const SEG_LANE_PX = 24;
const TRACK_PX = RULER_PX + LANE_PX + SEG_LANE_PX + 2;

/** Computed segments as the timeline draws them. */
export interface TimelineSegments {
  segments: { startFrame: number; endFrame: number }[];
  /** Method name, the lane's label. */
  method: string;
  /** True while a newer result is being computed (drawn dimmed). */
  stale: boolean;
}

/** A computed segment's own fill (e.g. its cluster colour), or null for the default. */
export type SegmentFill = (seg: { startFrame: number; endFrame: number }) => string | null;

/** One entry of a colour key: a swatch and what it means. */
export interface KeyItem {
  colour: string;
  label: string;
}

export class TimelineView {
  readonly root: HTMLElement;
  private readonly track: HTMLElement;
  private readonly canvas: HTMLCanvasElement;
  private readonly playhead: HTMLElement;
  private readonly playButton: HTMLButtonElement;
  private readonly speedSelect: HTMLSelectElement;
  private readonly readout: HTMLOutputElement;
  private trial: TimelineTrial | null = null;
  private segs: TimelineSegments | null = null;
  private segMessage = '';
  private segFill: SegmentFill | null = null;
  private readonly segLabel: HTMLElement;
  private readonly refLabel: HTMLElement;
  private readonly segKey: HTMLElement;
  private segKeyItems: { text: string; items: readonly KeyItem[] } | null = null;
  /** The set drawn in the reference lane (undefined: the trial's own annotation; null intervals: the trial has no such set). */
  private reference: { name: string; intervals: Interval[] | null } | undefined;
  private pendingFrame = -1;
  private raf = 0;
  private shown = { frame: -1, playing: false, speed: 0 };

  constructor(private readonly actions: TimelineActions) {
    const button = (label: string, name: IconName, fn: () => void, cls = '') => {
      const b = h('button', { type: 'button', 'aria-label': label, title: label, class: `icon ${cls}` }, icon(name));
      b.addEventListener('click', fn);
      return b;
    };
    this.playButton = button('Play (Space)', 'play', () => actions.togglePlay(), 'play');
    this.speedSelect = h('select', { 'aria-label': 'Playback speed (− / + / 0)' },
      ...SPEEDS.map((s) => h('option', { value: String(s) }, formatSpeed(s))));
    this.speedSelect.addEventListener('change', () => actions.setSpeed(Number(this.speedSelect.value)));
    // Real time until a trial is open (the select is disabled without one).
    this.speedSelect.value = '1';
    this.speedSelect.disabled = true;
    this.readout = h('output', { class: 'readout', 'aria-live': 'off' }, 'no trial');
    const transport = h('div', { class: 'transport' },
      button('First frame (Home)', 'first', () => actions.first()),
      button('Previous frame (←)', 'previous', () => actions.step(-1)),
      this.playButton,
      button('Next frame (→)', 'next', () => actions.step(1)),
      button('Last frame (End)', 'last', () => actions.last()),
      h('label', { class: 'speed' }, 'Speed ', this.speedSelect),
      this.readout);

    this.canvas = h('canvas', { class: 'track-canvas', 'aria-hidden': 'true' });
    this.playhead = h('div', { class: 'playhead' });
    this.track = h('div', {
      class: 'track', role: 'slider', tabindex: 0, 'aria-label': 'Playhead', 'aria-valuemin': 1,
      'aria-valuemax': 1, 'aria-valuenow': 1, 'aria-valuetext': 'no trial', 'aria-disabled': 'true',
    }, this.canvas, this.playhead);
    this.segLabel = h('span', { class: 'lane-label seg' }, 'segments');
    this.refLabel = h('span', { class: 'lane-label ref' }, 'reference');
    const labels = h('div', { class: 'lane-labels', 'aria-hidden': 'true' },
      h('span', { class: 'lane-label ruler' }, 'time'), this.refLabel, this.segLabel);
    this.segKey = h('p', { class: 'segment-key swatches', role: 'group', 'aria-label': 'Colours of the computed segments' });
    this.root = h('section', { class: 'timeline', 'aria-label': 'Timeline' }, transport, h('div', { class: 'track-row' }, labels, this.track), this.segKey);
    this.renderSegKey();

    this.track.addEventListener('pointerdown', (e) => {
      if (!this.trial || e.button !== 0) return;
      this.track.setPointerCapture(e.pointerId);
      this.track.focus();
      actions.scrubbing(true);
      this.scrubTo(e.clientX);
    });
    this.track.addEventListener('pointermove', (e) => {
      if (this.track.hasPointerCapture(e.pointerId)) this.scrubTo(e.clientX);
    });
    const end = (e: PointerEvent) => {
      if (!this.track.hasPointerCapture(e.pointerId)) return;
      this.track.releasePointerCapture(e.pointerId);
      actions.scrubbing(false);
    };
    this.track.addEventListener('pointerup', end);
    this.track.addEventListener('pointercancel', end);
    new ResizeObserver(() => this.draw()).observe(this.track);
    onPaletteChange(() => { this.renderSegKey(); this.draw(); });
  }

  /** The key of the segment lane's colours: the default alternation, or the colouring's own key (e.g. clusters). */
  private renderSegKey(): void {
    const item = (colour: string, label: string) => h('span', { class: 'key-item' }, h('span', { class: 'sw', style: `background: ${colour}`, 'aria-hidden': 'true' }), label);
    const k = this.segKeyItems;
    if (k) {
      this.segKey.replaceChildren(h('span', { class: 'muted' }, k.text), ...k.items.map((x) => item(x.colour, x.label)));
      return;
    }
    const [a, b] = colours().segmentFill;
    this.segKey.replaceChildren(h('span', { class: 'muted' }, 'Computed segments'), item(a, ''), item(b ?? a, 'alternate, numbered as the SSSM’s squares; blank: transitions'));
  }

  private scrubTo(clientX: number): void {
    if (!this.trial) return;
    const r = this.track.getBoundingClientRect();
    this.pendingFrame = frameAtX(clientX - r.left, r.width, this.trial.nFrames);
    if (!this.raf) {
      this.raf = requestAnimationFrame(() => {
        this.raf = 0;
        this.actions.seek(this.pendingFrame);
      });
    }
  }

  /** Shows `trial` (or nothing). */
  setTrial(trial: TimelineTrial | null): void {
    this.trial = trial;
    this.reference = undefined;
    this.refLabel.textContent = 'reference';
    this.speedSelect.disabled = !trial;
    this.track.setAttribute('aria-valuemax', String(trial?.nFrames ?? 1));
    this.track.setAttribute('aria-disabled', trial ? 'false' : 'true');
    this.shown.frame = -1;
    this.draw();
  }

  /** Shows computed segments in their lane (or `message` there when there are none). */
  setSegments(segs: TimelineSegments | null, message = ''): void {
    this.segs = segs;
    this.segMessage = message;
    this.segLabel.textContent = segs ? segs.method : 'segments';
    this.draw();
  }

  /**
   * Draws set `name` in the reference lane (the set chosen under "Score against"); null
   * intervals: the open trial has no set of that name.
   */
  setReference(name: string, intervals: Interval[] | null): void {
    this.reference = { name, intervals };
    this.refLabel.textContent = name;
    this.refLabel.title = `the reference lane shows the annotation set “${name}” (Score against)`;
    this.shown.frame = -1;
    this.draw();
  }

  /** The intervals of the reference lane. */
  private refIntervals(): readonly Interval[] {
    return this.reference ? this.reference.intervals ?? [] : this.trial?.intervals ?? [];
  }

  /** Fills the computed segments by `fill` (null: the default alternating slate). */
  setSegmentFill(fill: SegmentFill | null, key: { text: string; items: readonly KeyItem[] } | null = null): void {
    this.segFill = fill;
    this.segKeyItems = fill ? key : null;
    this.renderSegKey();
    this.draw();
  }

  /** The key of the current segment colouring (for another open trial). */
  setSegmentKey(key: { text: string; items: readonly KeyItem[] } | null): void {
    if (!this.segFill) return;
    this.segKeyItems = key;
    this.renderSegKey();
  }

  /** Moves the playhead and refreshes the readout (cheap when nothing changed). */
  update(frame: number, playing: boolean, speed: number): void {
    if (this.shown.playing !== playing) {
      this.playButton.replaceChildren(icon(playing ? 'pause' : 'play'));
      const label = playing ? 'Pause (Space)' : 'Play (Space)';
      this.playButton.setAttribute('aria-label', label);
      this.playButton.title = label;
    }
    if (this.shown.speed !== speed) this.speedSelect.value = String(speed);
    if (this.shown.frame !== frame || this.shown.playing !== playing) {
      const t = this.trial;
      if (t && t.nFrames > 0) {
        const timeS = t.timeS[frame] ?? 0;
        const iv = intervalAt(this.refIntervals(), frame);
        const label = iv ? displayLabel(iv.label) : null;
        this.readout.textContent = `Frame ${frame + 1} / ${t.nFrames} · ${formatSeconds(timeS)} / ${formatSeconds(t.timeS[t.nFrames - 1] ?? 0)}${label ? ` · ${label}` : ''}`;
        this.track.setAttribute('aria-valuenow', String(frame + 1));
        this.track.setAttribute('aria-valuetext', playheadValueText(frame, timeS, label));
        this.playhead.style.transform = `translateX(${xOfFrame(frame, this.track.clientWidth, t.nFrames)}px)`;
        this.playhead.hidden = false;
      } else {
        this.readout.textContent = 'no trial';
        this.track.setAttribute('aria-valuetext', 'no trial');
        this.playhead.hidden = true;
      }
    }
    this.shown = { frame, playing, speed };
  }

  /** Redraws the ruler and the annotation lane (on resize and trial change). */
  private draw(): void {
    const w = this.track.clientWidth, hgt = TRACK_PX;
    const ctx = trackContext(this.canvas, w, hgt);
    if (!ctx) return;
    const t = this.trial;
    if (!t || t.nFrames === 0) {
      ctx.fillStyle = '#8a94a0';
      ctx.fillText('Open a trial to see its timeline', 8, RULER_PX + LANE_PX / 2);
      return;
    }
    const duration = t.timeS[t.nFrames - 1] ?? 0;
    ctx.fillStyle = '#5b6672';
    ctx.strokeStyle = '#b8c1cc';
    for (const s of timeTicks(duration, w)) {
      const x = xOfTime(t.timeS, s, w);
      ctx.beginPath();
      ctx.moveTo(x + 0.5, RULER_PX - 6);
      ctx.lineTo(x + 0.5, RULER_PX);
      ctx.stroke();
      ctx.textAlign = x < 20 ? 'left' : x > w - 20 ? 'right' : 'center';
      ctx.fillText(`${Number(s.toFixed(3))} s`, x, 7);
    }
    ctx.textAlign = 'left';
    this.drawSegments(ctx, w, t.nFrames);
    const ref = this.refIntervals();
    if (ref.length === 0) {
      ctx.fillStyle = '#dde2e8';
      ctx.fillRect(0, RULER_PX + 4, w, LANE_PX - 8);
      ctx.fillStyle = '#4f5964';
      ctx.fillText(this.reference ? `no annotation set “${this.reference.name}” on this trial` : 'no reference annotation', 8, RULER_PX + LANE_PX / 2);
      this.shown.frame = -1;
      return;
    }
    for (const iv of ref) {
      const x0 = xOfFrameEdge(iv.startFrame, w, t.nFrames), x1 = xOfFrameEdge(iv.endFrame, w, t.nFrames);
      const c = phaseColour(phaseOf(iv.label));
      ctx.fillStyle = c.fill;
      ctx.fillRect(x0, RULER_PX + 2, Math.max(1, x1 - x0 - 1), LANE_PX - 4);
      const label = displayLabel(iv.label);
      if (x1 - x0 > 24) {
        ctx.save();
        ctx.beginPath();
        ctx.rect(x0, RULER_PX, x1 - x0 - 2, LANE_PX);
        ctx.clip();
        ctx.fillStyle = c.text;
        ctx.fillText(label, x0 + 5, RULER_PX + LANE_PX / 2);
        ctx.restore();
      }
    }
    this.shown.frame = -1;
  }

  /** The computed-segments lane under the reference lane. */
  private drawSegments(ctx: CanvasRenderingContext2D, w: number, nFrames: number): void {
    const y = RULER_PX + LANE_PX + 2, hgt = SEG_LANE_PX - 4;
    ctx.fillStyle = '#eef1f4';
    ctx.fillRect(0, y, w, hgt);
    const s = this.segs;
    if (!s || s.segments.length === 0) {
      ctx.fillStyle = '#5b6672';
      ctx.fillText(s ? 'no segments found' : this.segMessage, 8, y + hgt / 2);
      return;
    }
    ctx.save();
    const fills = colours().segmentFill;
    ctx.font = '600 11px system-ui, sans-serif';
    s.segments.forEach((iv, k) => {
      const x0 = xOfFrameEdge(iv.startFrame, w, nFrames), x1 = xOfFrameEdge(iv.endFrame, w, nFrames);
      const fill = swatchOf(this.segFill?.(iv) ?? fills[k % 2] ?? fills[0]);
      ctx.globalAlpha = s.stale ? 0.45 : 1;
      ctx.fillStyle = fill.fill;
      ctx.fillRect(x0, y, Math.max(1, x1 - x0 - 1), hgt);
      // The number on a dark label of its own (white on ≥ 72 % black: readable on any fill, dimmed or not).
      ctx.globalAlpha = 1;
      const label = String(k + 1), tw = ctx.measureText(label).width;
      if (x1 - x0 > tw + 8) {
        ctx.fillStyle = 'rgba(0,0,0,0.72)';
        ctx.fillRect(x0 + 2, y + 3, tw + 6, hgt - 6);
        ctx.fillStyle = '#ffffff';
        ctx.fillText(label, x0 + 5, y + hgt / 2);
      }
    });
    ctx.restore();
  }
}
