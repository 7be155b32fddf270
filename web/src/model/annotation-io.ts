// Pure helpers of annotation import/export (docs/formats.md): the annotation data as it
// crosses the worker, its `handseg-annotations/1` JSON bridge to the core's
// `annotation_io`, file names of exported files, and a stored (uncompressed) ZIP for
// exports of many files. The formats themselves are read and written in Rust.
import type { Interval } from './trial';

/** The annotation file formats (`annotation_io::Format`). */
export type AnnotationFormat = 'graspdb14' | 'json' | 'csv' | 'eaf';

/** Every format with its menu label, in menu order. */
export const FORMATS: readonly { format: AnnotationFormat; label: string }[] = [
  { format: 'graspdb14', label: '_annot.txt' },
  { format: 'json', label: 'JSON' },
  { format: 'csv', label: 'CSV' },
  { format: 'eaf', label: 'ELAN .eaf' },
];

/** The annotation sets of one trial as they cross the worker. */
export interface TrialAnnotations {
  /** Trial name: the trial file's name without `.txt`. */
  trial: string;
  /** Sample rate, Hz (seconds in CSV, milliseconds in `.eaf`). */
  rateHz: number;
  /** Frame count when known. */
  nFrames: number | null;
  /** One per annotator; intervals half-open 0-based. */
  sets: { name: string; intervals: Interval[] }[];
}

interface JInterval { start_frame: number; end_frame: number; label: string }
interface JSet { annotator: string; intervals: JInterval[] }
interface JTrial { trial: string; rate_hz: number; n_frames: number | null; sets: JSet[] }

/** The `handseg-annotations/1` JSON (library shape; frames 1-based inclusive) of `trials`. */
export function toHandsegJson(trials: readonly TrialAnnotations[]): string {
  const doc = {
    format: 'handseg-annotations/1',
    trials: trials.map((t): JTrial => ({
      trial: t.trial, rate_hz: t.rateHz, n_frames: t.nFrames,
      sets: t.sets.map((s) => ({ annotator: s.name, intervals: s.intervals.map((iv) => ({ start_frame: iv.startFrame + 1, end_frame: iv.endFrame, label: iv.label })) })),
    })),
  };
  return JSON.stringify(doc);
}

/** Reads the core's `handseg-annotations/1` JSON (either shape) into {@link TrialAnnotations}. */
export function fromHandsegJson(json: string): TrialAnnotations[] {
  const doc = JSON.parse(json) as Partial<JTrial> & { trials?: JTrial[] };
  const list: JTrial[] = doc.trials ?? [{ trial: doc.trial ?? '', rate_hz: doc.rate_hz ?? 0, n_frames: doc.n_frames ?? null, sets: doc.sets ?? [] }];
  return list.map((t) => ({
    trial: t.trial, rateHz: t.rate_hz, nFrames: t.n_frames ?? null,
    sets: t.sets.map((s) => ({ name: s.annotator, intervals: s.intervals.map((iv) => ({ startFrame: iv.start_frame - 1, endFrame: iv.end_frame, label: iv.label })) })),
  }));
}

/** A trial's name in the formats: its library id without `.txt`. */
export function trialStem(trialId: string): string {
  return trialId.replace(/\.txt$/i, '');
}

/** The set name as a file-name part: percent-encoded (also `*`), so it decodes back exactly. */
function encodeName(name: string): string {
  return encodeURIComponent(name).replace(/\*/g, '%2A');
}

/**
 * The `_annot.txt` name of set `setName` of trial `trialId`: `<stem>_annot.txt` for the
 * reference set (it pairs with its trial like the GraspDB14 files), `<stem>@<set>_annot.txt`
 * for the others.
 */
export function annotFileName(trialId: string, setName: string, reference: string): string {
  return setName === reference ? `${trialStem(trialId)}_annot.txt` : `${trialStem(trialId)}@${encodeName(setName)}_annot.txt`;
}

/** The trial stem and set name an `_annot.txt` name stands for (see {@link annotFileName}). */
export function parseAnnotName(fileName: string, reference: string): { stem: string; set: string } | null {
  const base = fileName.split(/[\\/]/).pop() ?? fileName;
  const m = /^(.*?)(?:@([^@]*))?_annot-?\.txt$/i.exec(base);
  if (!m?.[1]) return null;
  let set = reference;
  try {
    if (m[2] !== undefined) set = decodeURIComponent(m[2]);
  } catch {
    set = m[2] ?? reference;
  }
  return { stem: m[1], set: set || reference };
}

/** The format of an annotation file by its name, or null (`.txt` only as `_annot.txt`). */
export function formatOfFile(name: string): AnnotationFormat | null {
  const l = name.toLowerCase();
  if (l.endsWith('.json')) return 'json';
  if (l.endsWith('.csv')) return 'csv';
  if (l.endsWith('.eaf')) return 'eaf';
  if (/_annot-?\.txt$/.test(l)) return 'graspdb14';
  return null;
}

/** True when a dropped file is an annotation set file rather than a trial or its paired `_annot.txt`. */
export function isSetFile(name: string): boolean {
  const f = formatOfFile(name);
  return f === 'json' || f === 'csv' || f === 'eaf' || (f === 'graspdb14' && name.includes('@'));
}

/** File extension and MIME type per format. */
export const FILE_TYPE: Readonly<Record<AnnotationFormat, { ext: string; mime: string }>> = {
  graspdb14: { ext: '_annot.txt', mime: 'text/plain' },
  json: { ext: '.json', mime: 'application/json' },
  csv: { ext: '.csv', mime: 'text/csv' },
  eaf: { ext: '.eaf', mime: 'application/xml' },
};

let crcTable: Uint32Array | null = null;

/** CRC-32 (IEEE, as ZIP uses) of `bytes`. */
export function crc32(bytes: Uint8Array): number {
  if (!crcTable) {
    crcTable = new Uint32Array(256);
    for (let n = 0; n < 256; n++) {
      let c = n;
      for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
      crcTable[n] = c >>> 0;
    }
  }
  let c = 0xffffffff;
  for (const b of bytes) c = (crcTable[(c ^ b) & 0xff] ?? 0) ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

/**
 * A ZIP archive of `files` stored without compression (UTF-8 names and texts, date
 * 1980-01-01 so the bytes depend only on the files).
 */
export function zipStored(files: readonly { name: string; text: string }[]): Uint8Array {
  const enc = new TextEncoder();
  const parts: Uint8Array[] = [];
  const central: Uint8Array[] = [];
  let offset = 0;
  for (const f of files) {
    const name = enc.encode(f.name), data = enc.encode(f.text), crc = crc32(data);
    const local = new DataView(new ArrayBuffer(30));
    local.setUint32(0, 0x04034b50, true);
    local.setUint16(4, 20, true);
    local.setUint16(6, 0x0800, true); // UTF-8 names
    local.setUint16(8, 0, true); // stored
    local.setUint16(10, 0, true);
    local.setUint16(12, 0x21, true); // 1980-01-01
    local.setUint32(14, crc, true);
    local.setUint32(18, data.length, true);
    local.setUint32(22, data.length, true);
    local.setUint16(26, name.length, true);
    local.setUint16(28, 0, true);
    const dir = new DataView(new ArrayBuffer(46));
    dir.setUint32(0, 0x02014b50, true);
    dir.setUint16(4, 20, true);
    dir.setUint16(6, 20, true);
    dir.setUint16(8, 0x0800, true);
    dir.setUint16(10, 0, true);
    dir.setUint16(12, 0, true);
    dir.setUint16(14, 0x21, true);
    dir.setUint32(16, crc, true);
    dir.setUint32(20, data.length, true);
    dir.setUint32(24, data.length, true);
    dir.setUint16(28, name.length, true);
    dir.setUint32(42, offset, true);
    parts.push(new Uint8Array(local.buffer), name, data);
    central.push(new Uint8Array(dir.buffer), name);
    offset += 30 + name.length + data.length;
  }
  const dirSize = central.reduce((s, p) => s + p.length, 0);
  const end = new DataView(new ArrayBuffer(22));
  end.setUint32(0, 0x06054b50, true);
  end.setUint16(8, files.length, true);
  end.setUint16(10, files.length, true);
  end.setUint32(12, dirSize, true);
  end.setUint32(16, offset, true);
  const all = [...parts, ...central, new Uint8Array(end.buffer)];
  const out = new Uint8Array(all.reduce((s, p) => s + p.length, 0));
  let at = 0;
  for (const p of all) { out.set(p, at); at += p.length; }
  return out;
}
