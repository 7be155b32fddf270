// What the analysis pages (compare, evaluate, sweep) read from the library: the annotated
// trials, their named annotation sets (the store's `annotationSets`; the paired `_annot.txt`
// is the set `reference`) and texts, and a compute worker of their own (so cancelling a
// long evaluation or sweep — which replaces the worker — leaves the workbench's worker, its
// open trial and its SSSM cache untouched, and the two run on separate cores).
import { REFERENCE_SET } from '../store/db';
import type { TrialEntry } from '../model/library';
import { ComputeClient, restartNotice } from '../worker/client';
import type { AnalysisTrial, ReferenceSet } from '../model/analysis';
import type { PageHost } from './page';

/** The name of the set made from a trial's paired `_annot.txt`. */
export const PAIRED_SET = REFERENCE_SET;

/** The reference sets of a trial (reference first, then by name), without empty ones. */
export async function referenceSets(host: PageHost, entry: TrialEntry): Promise<ReferenceSet[]> {
  const sets = await host.store.annotationSets(entry.id);
  return sets.filter((s) => s.intervals.length > 0).map((s) => ({ name: s.name, intervals: s.intervals }));
}

/** A trial with its text and reference sets, or null when its source is gone. */
export async function analysisTrial(host: PageHost, entry: TrialEntry): Promise<AnalysisTrial | null> {
  const source = await host.store.source(entry.id);
  if (!source) return null;
  return { name: entry.id, text: source.trialText, references: await referenceSets(host, entry) };
}

/**
 * The entries (sorted by name, as `handseg evaluate` gets them from a sorted listing) that
 * have an annotation set named `setName`, each with that set.
 */
export async function withSet(host: PageHost, entries: readonly TrialEntry[], setName: string): Promise<{ entry: TrialEntry; set: ReferenceSet }[]> {
  const byTrial = new Map<string, ReferenceSet>();
  for (const s of await host.store.allAnnotationSets()) {
    if (s.name === setName && s.intervals.length > 0) byTrial.set(s.trialId, { name: s.name, intervals: s.intervals });
  }
  return entries.flatMap((entry) => {
    const set = byTrial.get(entry.id);
    return set ? [{ entry, set }] : [];
  }).sort((a, b) => (a.entry.id < b.entry.id ? -1 : a.entry.id > b.entry.id ? 1 : 0));
}

/**
 * The trials of `entries` (from {@link withSet}) with their texts, `size` at a time (a
 * worker request each), with the index of the batch's first entry; entries whose source is
 * gone are left out.
 */
export async function* textBatches(host: PageHost, entries: readonly { entry: TrialEntry; set: ReferenceSet }[], size: number):
  AsyncGenerator<{ start: number; trials: { name: string; text: string; set: ReferenceSet }[] }> {
  for (let start = 0; start < entries.length; start += size) {
    const trials = [];
    for (const { entry, set } of entries.slice(start, start + size)) {
      const source = await host.store.source(entry.id);
      if (source) trials.push({ name: entry.id, text: source.trialText, set });
    }
    yield { start, trials };
  }
}

/** The set names in the library, the reference first, then by how many trials have them. */
export async function setNames(host: PageHost): Promise<{ name: string; trials: number }[]> {
  const count = new Map<string, number>();
  for (const s of await host.store.allAnnotationSets()) if (s.intervals.length > 0) count.set(s.name, (count.get(s.name) ?? 0) + 1);
  return [...count].map(([name, trials]) => ({ name, trials }))
    .sort((a, b) => Number(b.name === PAIRED_SET) - Number(a.name === PAIRED_SET) || b.trials - a.trials || (a.name < b.name ? -1 : 1));
}

/** A compute worker made on first use; {@link AnalysisWorker.cancel} replaces it. */
export class AnalysisWorker {
  private client: ComputeClient | null = null;

  /** `page` names the worker in the message `notify` shows when it crashed and was replaced. */
  constructor(private readonly page: string, private readonly notify: PageHost['notify']) {}

  /** The worker (started now if not yet). */
  get(): ComputeClient {
    if (!this.client) {
      const c = new ComputeClient();
      c.onRestart = (message, lost) => this.notify(restartNotice(`${this.page} page's worker`, message, lost), 'warn');
      this.client = c;
    }
    return this.client;
  }

  /** Times the worker was replaced after a crash. */
  get restarts(): number {
    return this.client?.restarts ?? 0;
  }

  /** Stops whatever it computes (terminate + respawn); pending requests reject as cancelled. */
  cancel(): void {
    this.client?.cancel();
  }
}
