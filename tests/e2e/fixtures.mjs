// Test inputs made on the fly: small GraspDB14-shaped trial texts (the real recordings are
// read from ../shared and never copied), and helpers shared by the end-to-end tests.
import { existsSync } from 'node:fs';
import { join, resolve } from 'node:path';

/** The real recordings beside the repository (absent in a user's clone). */
export const REAL = resolve('..', 'shared', 'data', 'graspdb14');
export const REAL_TRIAL = join(REAL, '01_11_ex03-rad-004-grasp-su04.txt');
export const REAL_ANNOT = join(REAL, '01_11_ex03-rad-004-grasp-su04_annot.txt');
/** Why tests that need the real recordings are skipped, or null when they are present. */
export const NO_REAL = existsSync(REAL_TRIAL) && existsSync(REAL_ANNOT) ? null : `${REAL} is absent`;

/**
 * A GraspDB14 trial text of `nFrames` frames at 60 Hz: 6 date/time columns, the switch
 * column and 23 sensor values (radians) that bend the fingers slowly; `broken` puts a
 * non-number on that 1-based line.
 */
export function trialText(nFrames, { broken = null, phase = 0 } = {}) {
  const lines = [];
  for (let i = 0; i < nFrames; i++) {
    const sec = 9.024 + i / 60;
    const bend = -0.6 * (1 - Math.cos((2 * Math.PI * i) / nFrames + phase)) / 2;
    const angles = Array.from({ length: 23 }, (_, k) => (k === 7 || k === 20 ? 0 : bend * (k % 4 === 3 ? 0.2 : 1)));
    const vals = angles.map((a) => a.toFixed(5));
    if (broken === i + 1) vals[5] = 'oops';
    lines.push(`2014 09 15 08 02 ${sec.toFixed(5).padStart(8, '0')} 1 ${vals.join(' ')}`);
  }
  return `${lines.join('\n')}\n`;
}

/** A GraspDB14 annotation for a trial of `nFrames` frames: five phases, 1-based inclusive. */
export function annotText(nFrames) {
  const c = [0, 0.15, 0.35, 0.65, 0.85, 1].map((x) => Math.round(x * nFrames));
  const labels = ['.rest', 'reach-closing', '.grasp', 'retract-opening', '.rest'];
  return `# interval annotation\n${labels.map((l, i) => `${c[i] + 1} ${c[i + 1]} ${l}`).join('\n')}\n`;
}

/**
 * Opens the app and waits until it has started (library read, demo loaded on a first
 * start). Without `demo` it starts with an empty library (`?demo=off`), which keeps the
 * tests that do not need the demo fast.
 */
export async function openApp(page, url, { demo = false } = {}) {
  await page.goto(demo ? url : `${url}?demo=off`);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
}

/** The app's state through its test hooks. */
export function state(page) {
  return page.evaluate(() => window.__handseg.state());
}

/** The library row of trial `id`. */
export function row(page, id) {
  return page.locator(`tr[data-id="${id}"]`);
}

/**
 * A long GraspDB14 trial text of `nFrames` frames at 60 Hz whose fingers never repeat a
 * pose for long (sums of sines of unrelated periods per sensor), so its SSSM is sparse and
 * full neighbour lists stay small while their search takes a while.
 */
export function variedTrialText(nFrames) {
  const lines = [];
  const freq = Array.from({ length: 23 }, (_, k) => [0.031 + 0.017 * k, 0.11 + 0.013 * ((k * 7) % 23)]);
  for (let i = 0; i < nFrames; i++) {
    const t = i / 60, s = 9.024 + t;
    const stamp = `${String(2 + Math.floor(s / 60)).padStart(2, '0')} ${(s % 60).toFixed(5).padStart(8, '0')}`;
    const vals = freq.map(([f, g], k) => (k === 7 || k === 20 ? 0 : -0.35 - 0.3 * Math.sin(2 * Math.PI * f * t + k) - 0.2 * Math.sin(2 * Math.PI * g * t)).toFixed(5));
    lines.push(`2014 09 15 08 ${stamp} 1 ${vals.join(' ')}`);
  }
  return `${lines.join('\n')}\n`;
}

/**
 * A GraspDB14 trial text of `nFrames` frames at 60 Hz with the five phases `annotText`
 * marks: rest (hand flat), closing ramp, grasp held, opening ramp, rest; so it segments
 * into rest, grasp, rest like a real transport.
 */
export function graspTrialText(nFrames) {
  const c = [0.15, 0.35, 0.65, 0.85].map((x) => Math.round(x * nFrames));
  const lines = [];
  for (let i = 0; i < nFrames; i++) {
    const sec = 9.024 + i / 60;
    const ramp = (a, b) => Math.min(1, Math.max(0, (i - a) / (b - a)));
    const bend = -0.9 * (i < c[2] ? ramp(c[0], c[1]) : 1 - ramp(c[2], c[3]));
    const angles = Array.from({ length: 23 }, (_, k) => (k === 7 || k === 20 ? 0 : bend * (k % 4 === 3 ? 0.2 : 1)));
    lines.push(`2014 09 15 08 02 ${sec.toFixed(5).padStart(8, '0')} 1 ${angles.map((a) => a.toFixed(5)).join(' ')}`);
  }
  return `${lines.join('\n')}\n`;
}
