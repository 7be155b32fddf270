// The playhead of the open trial: the frame shown, play/pause, the speed and the clock that
// advances it. Playback runs in real time over the trial's own timestamps (`timeS`, seconds
// since the first frame) scaled by the speed, so a trial with dropped samples plays at its
// recorded pace; the frame shown is the one the clock has reached (`frameAtTime`).
import { clampFrame, frameAtTime, nextSpeed } from '../../model/timeline-math';

/** What playback needs of the open trial. */
export interface TimedTrial {
  nFrames: number;
  /** Seconds since the first frame, one per frame. */
  timeS: Float64Array;
}

export class Playback {
  /** The frame shown, 0-based. */
  frame = 0;
  playing = false;
  /** Speed, × real time. */
  speed = 1;
  /** Playback clock, seconds since the first frame. */
  private playTime = 0;
  /** Time of the last animation frame while playing (ms), null right after a start. */
  private lastTick: number | null = null;
  private resumeAfterScrub = false;
  /** The frame shown (or its joint positions) changed since the views last drew it. */
  private dirty = true;

  /** `trial`: the open trial, or null. */
  constructor(private readonly trial: () => TimedTrial | null) {}

  /** Moves the playhead to `frame` (clamped to the trial); playback goes on from there. */
  seek(frame: number): void {
    const o = this.trial();
    this.frame = clampFrame(frame, o?.nFrames ?? 0);
    this.playTime = o?.timeS[this.frame] ?? 0;
    this.dirty = true;
  }

  /** Pauses, then moves the playhead to `frame`. */
  pauseAt(frame: number): void {
    this.playing = false;
    this.seek(frame);
  }

  /** Plays from the playhead (from the first frame when it stands on the last). */
  play(): void {
    const o = this.trial();
    if (!o) return;
    if (this.frame >= o.nFrames - 1) this.seek(0);
    this.playing = true;
    this.lastTick = null;
  }

  pause(): void {
    this.playing = false;
  }

  toggle(): void {
    if (this.playing) this.playing = false;
    else this.play();
  }

  /** A drag of the timeline's playhead began (`active`) or ended: playback pauses during it and then resumes. */
  scrubbing(active: boolean): void {
    if (active) {
      this.resumeAfterScrub = this.playing;
      this.playing = false;
    } else if (this.resumeAfterScrub) this.play();
  }

  /** One step slower (−1) or faster (1) through the speed list, or back to 1× (0). */
  changeSpeed(dir: -1 | 0 | 1): void {
    this.speed = nextSpeed(this.speed, dir);
  }

  /** The frame must be drawn again (its joint positions changed). */
  invalidate(): void {
    this.dirty = true;
  }

  /** True once after each change of the frame shown: the views then draw it. */
  takeDirty(): boolean {
    const d = this.dirty;
    this.dirty = false;
    return d;
  }

  /** Advances the clock to `now` (ms, the animation frame's time) while playing; stops on the last frame. */
  advance(now: number): void {
    const o = this.trial();
    if (!this.playing || !o) return;
    if (this.lastTick !== null) this.playTime += ((now - this.lastTick) / 1000) * this.speed;
    this.lastTick = now;
    const end = o.timeS[o.nFrames - 1] ?? 0;
    const f = frameAtTime(o.timeS, this.playTime);
    if (f !== this.frame) {
      this.frame = f;
      this.dirty = true;
    }
    if (this.playTime >= end) {
      this.playing = false;
      this.seek(o.nFrames - 1);
    }
  }
}
