// The live worker: one `LiveSession` of the core per stream (glove bytes → records →
// calibrated angles → joint positions → online segmentation). Chunks are fed as they come;
// a snapshot (hand, counters, segments) goes back at most every SNAPSHOT_MS, the SSSM picture
// when asked, so the page draws at its own pace and never blocks on the core.
import {
  GloveBytes, LiveSession, calibration_with_table, check_calibration_json, default_calibration_json, fit_two_pose_json, glove_protocol_info,
} from '../wasm/pkg/handseg.js';
import { CoreTrial, debugHook, fatalError, loadCore } from '../wasm/core';
import type { LiveSegment } from '../model/segmentation';
import type { CalibrationOp, CalibrationResult, LiveRequest, LiveResponse, LiveSnapshot } from './live-protocol';

const SNAPSHOT_MS = 50;

const post = (msg: LiveResponse, transfer: Transferable[] = []): void => (self as unknown as Worker).postMessage(msg, transfer);

let session: LiveSession | null = null;
let sessionId = -1;
let busyMs = 0;
let fedFrames = 0;
let lastSnapshot = 0;
let pendingSnapshot: ReturnType<typeof setTimeout> | null = null;
const ready = loadCore().then(() => post({ kind: 'ready' }));

function pairs(flat: Uint32Array, final: boolean): LiveSegment[] {
  const out: LiveSegment[] = [];
  for (let i = 0; i + 1 < flat.length; i += 2) out.push({ startFrame: flat[i] ?? 0, endFrame: flat[i + 1] ?? 0, final });
  return out;
}

function snapshot(s: LiveSession, maskSize = 0): LiveSnapshot {
  const [good = 0, bad = 0, dropped = 0, discardedBytes = 0] = s.counters();
  const n = s.n_frames();
  let mask: Uint8Array | null = null, size = 0;
  if (maskSize > 0 && n > 0) {
    const m = s.sssm_mask(maskSize);
    size = (m[0] ?? 0) | ((m[1] ?? 0) << 8) | ((m[2] ?? 0) << 16) | ((m[3] ?? 0) << 24);
    mask = m.slice(4);
  }
  const snap: LiveSnapshot = {
    session: sessionId, nFrames: n, good, bad, dropped, discardedBytes,
    jointsMm: n > 0 ? s.joint_positions_mm() : null,
    segments: [...pairs(s.final_segments(), true), ...pairs(s.pending_segments(), false)],
    delaysFrames: [...s.delays_frames()], mask, maskSize: size, busyMs, fedFrames,
  };
  busyMs = 0;
  fedFrames = 0;
  return snap;
}

function sendSnapshot(maskSize = 0): void {
  if (!session) return;
  if (pendingSnapshot !== null) { clearTimeout(pendingSnapshot); pendingSnapshot = null; }
  lastSnapshot = performance.now();
  const snap = snapshot(session, maskSize);
  post({ kind: 'snapshot', snapshot: snap }, snap.mask ? [snap.mask.buffer] : []);
}

function scheduleSnapshot(): void {
  const wait = SNAPSHOT_MS - (performance.now() - lastSnapshot);
  if (wait <= 0) sendSnapshot();
  else if (pendingSnapshot === null) pendingSnapshot = setTimeout(() => { pendingSnapshot = null; sendSnapshot(); }, wait);
}

function feed(bytes: Uint8Array, hostTimeMs: number): void {
  if (!session) return;
  const t0 = performance.now();
  fedFrames += session.feed(bytes, hostTimeMs);
  busyMs += performance.now() - t0;
}

function calibration(op: CalibrationOp): CalibrationResult {
  switch (op.op) {
    case 'default': return { json: default_calibration_json(JSON.stringify(op.protocol), op.glove, op.person), warnings: [] };
    case 'check': return { json: check_calibration_json(JSON.stringify(op.protocol), op.json), warnings: [] };
    case 'table': return { json: calibration_with_table(op.json, op.tableName, op.csv), warnings: [] };
    case 'info': return { json: glove_protocol_info(JSON.stringify(op.protocol)), warnings: [] };
    case 'fit': {
      const r = JSON.parse(fit_two_pose_json(op.json, op.flatRaw, op.fistRaw)) as { calibration: unknown; report: { warnings: string[] } };
      return { json: JSON.stringify(r.calibration), warnings: r.report.warnings };
    }
  }
}

self.onmessage = async (ev: MessageEvent<LiveRequest>) => {
  await ready;
  const msg = ev.data;
  try {
    debugHook();
    if (msg.kind === 'start') {
      session?.free();
      session = null;
      sessionId = msg.session;
      session = new LiveSession(JSON.stringify(msg.protocol), msg.calibrationJson, msg.paramsJson);
      sendSnapshot();
      return;
    }
    if (msg.kind === 'simulate') {
      const g = GloveBytes.simulate(msg.name, msg.text, JSON.stringify(msg.protocol), msg.calibrationJson);
      const bytes = g.bytes(), recordEnds = g.record_ends(), rateHz = g.rate_hz();
      g.free();
      // The records' own time stamps: the simulated port replays them on the trial's clock.
      const trial = CoreTrial.parse(msg.name, msg.text);
      const timesS = trial.timeS();
      trial.free();
      post({ kind: 'simulated', id: msg.id, bytes, recordEnds, rateHz, timesS }, [bytes.buffer, recordEnds.buffer, timesS.buffer]);
      return;
    }
    if (msg.kind === 'calibration') {
      post({ kind: 'calibration', id: msg.id, result: calibration(msg.op) });
      return;
    }
    if (msg.session !== sessionId || !session) return;
    switch (msg.kind) {
      case 'chunk': feed(msg.bytes, msg.hostTimeMs); scheduleSnapshot(); break;
      case 'replay': for (const c of msg.chunks) feed(c.bytes, c.hostTimeMs); sendSnapshot(); break;
      case 'mask': sendSnapshot(msg.size); break;
      case 'rawMeans': {
        const means = new Float64Array(session.raw_means(msg.fromFrame, msg.toFrame));
        post({ kind: 'rawMeans', id: msg.id, means }, [means.buffer]);
        break;
      }
      case 'finish': {
        session.finish();
        const trialText = session.n_frames() > 0 ? session.trial_text(msg.name, msg.rateHz) : '';
        const rawCsv = session.raw_sidecar_csv();
        const snap = snapshot(session, 256);
        post({ kind: 'finished', id: msg.id, session: msg.session, trialText, rawCsv, snapshot: snap });
        session.free();
        session = null;
        sessionId = -1;
        break;
      }
    }
  } catch (e) {
    const fatal = fatalError(e);
    if (fatal) {
      post({ kind: 'fatal', message: fatal });
      return;
    }
    const id = 'id' in msg && typeof msg.id === 'number' ? msg.id : null;
    post({ kind: 'error', session: msg.session, id, message: e instanceof Error ? e.message : String(e) });
  }
};
