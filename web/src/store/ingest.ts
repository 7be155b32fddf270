// Adding a batch of files to the library: sort them into trials and annotations, parse
// each in the worker, pair annotations with their trials (in the batch or already
// stored), and store what parsed. One bad file never stops the others.
import { planBatch, type TrialEntry } from '../model/library';
import type { Interval, ReaderError, TrialSummary } from '../model/trial';
import type { TrialSource } from './db';
import { storageError } from './backup';

/** A file's name and text. */
export interface TextFile {
  name: string;
  text: string;
}

/** The core's readers, as the worker exposes them; they reject with a reader error. */
export interface Readers {
  summarizeTrial(name: string, text: string): Promise<TrialSummary>;
  parseAnnotation(name: string, text: string, nFrames: number): Promise<Interval[]>;
}

/** What ingest needs from the library store. */
export interface IngestStore {
  list(): Promise<TrialEntry[]>;
  source(id: string): Promise<TrialSource | undefined>;
  put(entry: TrialEntry, source: TrialSource): Promise<void>;
}

/** What a batch did. */
export interface IngestResult {
  /** Trials stored (new or replaced), by id. */
  stored: string[];
  /** Trials that got an annotation from this batch. */
  annotated: string[];
  errors: ReaderError[];
}

/** The reader error carried by `e` (a ComputeError or anything with `.error`), or a wrapped message. */
export function toReaderError(file: string, e: unknown): ReaderError {
  const inner = (e as { error?: unknown } | null)?.error as Partial<ReaderError> | undefined;
  if (inner && typeof inner.message === 'string' && typeof inner.file === 'string') {
    return { file: inner.file, line: typeof inner.line === 'number' ? inner.line : null, message: inner.message };
  }
  return { file, line: null, message: e instanceof Error ? e.message : String(e) };
}

/**
 * Parses and stores a batch. `onProgress(done, total)` is called after each file.
 * Re-adding a stored trial replaces it and keeps its annotation when that still fits.
 */
export async function ingest(files: readonly TextFile[], store: IngestStore, readers: Readers,
  onProgress: (done: number, total: number) => void = () => {}, now: () => number = Date.now): Promise<IngestResult> {
  const existing = new Map((await store.list()).map((e) => [e.id, e]));
  const plan = planBatch(files, new Set(existing.keys()));
  const result: IngestResult = { stored: [], annotated: [], errors: [] };
  for (const r of plan.rejected) result.errors.push({ file: r.file.name, line: null, message: r.reason });
  const total = plan.trials.length + plan.annotations.length;
  let done = 0;
  const tick = () => onProgress(++done, total);

  // Trials of this batch that parsed, with what will be stored.
  const parsed = new Map<string, { entry: TrialEntry; source: TrialSource }>();
  const failed = new Set<string>();
  for (const f of plan.trials) {
    try {
      const summary = await readers.summarizeTrial(f.name, f.text);
      parsed.set(f.name, {
        entry: { id: f.name, summary, annotation: null, addedAt: now() },
        source: { id: f.name, trialText: f.text, annotation: null },
      });
    } catch (e) {
      failed.add(f.name);
      result.errors.push(toReaderError(f.name, e));
    }
    tick();
  }

  const annotatedNow = new Set<string>();
  for (const { file, trialId } of plan.annotations) {
    try {
      let target = parsed.get(trialId);
      if (!target && failed.has(trialId)) throw new Error(`not paired: its trial ${trialId} could not be read`);
      if (!target) {
        const entry = existing.get(trialId);
        const source = await store.source(trialId);
        if (!entry || !source) throw new Error(`not paired: ${trialId} is not in the library`);
        target = { entry: { ...entry }, source: { ...source } };
        parsed.set(trialId, target);
      }
      const intervals = await readers.parseAnnotation(file.name, file.text, target.entry.summary.nFrames);
      target.entry.annotation = { name: file.name, intervals };
      target.source.annotation = { name: file.name, text: file.text };
      annotatedNow.add(trialId);
    } catch (e) {
      result.errors.push(toReaderError(file.name, e));
    }
    tick();
  }

  // A re-added trial keeps its stored annotation when that still parses against it.
  for (const [id, t] of parsed) {
    const old = existing.get(id);
    if (annotatedNow.has(id) || !old?.annotation) continue;
    const oldSource = await store.source(id);
    if (!oldSource?.annotation) continue;
    try {
      const a = oldSource.annotation;
      t.entry.annotation = { name: a.name, intervals: await readers.parseAnnotation(a.name, a.text, t.entry.summary.nFrames) };
      t.source.annotation = a;
    } catch (e) {
      result.errors.push({ ...toReaderError(oldSource.annotation.name, e),
        message: `${toReaderError(oldSource.annotation.name, e).message} (the stored annotation no longer fits the replaced trial and was dropped)` });
    }
  }

  for (const [id, t] of parsed) {
    try {
      await store.put(t.entry, t.source);
      result.stored.push(id);
    } catch (e) {
      // One transaction per trial: a full disk (or any refused write) stores none of it.
      result.errors.push({ file: id, line: null, message: storageError(e, 'this trial').message });
    }
  }
  result.annotated = [...annotatedNow];
  return result;
}

/** A trial the core converted from a recording (MAT, CSV/TSV): GraspDB14 text, its own labels, its source. */
export interface ConvertedTrial {
  name: string;
  text: string;
  /** The file's labels as a GraspDB14 annotation, or null. */
  annotation: TextFile | null;
  /** `NinaPro MAT`, `MAT`, `CSV`, `TSV`. */
  format: string;
}

/**
 * Stores converted trials (each replacing a stored trial of its name, with the file's own
 * labels as its reference annotation). Each is parsed by the same readers as a dropped
 * GraspDB14 file; one that does not parse is an error and the others are still stored.
 */
export async function ingestConverted(trials: readonly ConvertedTrial[], store: IngestStore, readers: Readers,
  onProgress: (done: number, total: number) => void = () => {}, now: () => number = Date.now): Promise<IngestResult> {
  const result: IngestResult = { stored: [], annotated: [], errors: [] };
  let done = 0;
  for (const t of trials) {
    try {
      const summary = { ...(await readers.summarizeTrial(t.name, t.text)), sourceFormat: t.format };
      const intervals = t.annotation ? await readers.parseAnnotation(t.annotation.name, t.annotation.text, summary.nFrames) : null;
      const entry: TrialEntry = { id: t.name, summary, annotation: t.annotation && intervals ? { name: t.annotation.name, intervals } : null, addedAt: now() };
      try {
        await store.put(entry, { id: t.name, trialText: t.text, annotation: t.annotation });
      } catch (e) {
        result.errors.push({ file: t.name, line: null, message: storageError(e, 'this trial').message });
        continue;
      }
      result.stored.push(t.name);
      if (t.annotation) result.annotated.push(t.name);
    } catch (e) {
      result.errors.push(toReaderError(t.name, e));
    }
    onProgress(++done, trials.length);
  }
  return result;
}
