// What the analysis pages (compare, evaluate, sweep) read from the library: the annotated
// trials, their reference sets and texts, and a compute worker of their own (so cancelling
// a long evaluation or sweep — which replaces the worker — leaves the workbench's worker,
// its open trial and its SSSM cache untouched, and the two run on separate cores).
import type { TrialEntry } from '../model/library';
import { ComputeClient } from '../worker/client';
import type { AnalysisTrial, ReferenceSet } from '../worker/protocol';
import type { PageHost } from './pages';

/** The name of the single reference set taken from a trial's paired `_annot.txt`. */
export const PAIRED_SET = 'reference';

/** Entries that have a reference annotation, in the order given. */
export function annotatedEntries(entries: readonly TrialEntry[]): TrialEntry[] {
  return entries.filter((e) => e.annotation !== null && e.annotation.intervals.length > 0);
}

/** The reference sets of a trial (the paired annotation as the set {@link PAIRED_SET}). */
export async function referenceSets(_host: PageHost, entry: TrialEntry): Promise<ReferenceSet[]> {
  return entry.annotation ? [{ name: PAIRED_SET, intervals: entry.annotation.intervals }] : [];
}

/** A trial with its text and reference sets, or null when its source is gone. */
export async function analysisTrial(host: PageHost, entry: TrialEntry): Promise<AnalysisTrial | null> {
  const source = await host.store.source(entry.id);
  if (!source) return null;
  return { name: entry.id, text: source.trialText, references: await referenceSets(host, entry) };
}

/** A compute worker made on first use; {@link AnalysisWorker.cancel} replaces it. */
export class AnalysisWorker {
  private client: ComputeClient | null = null;

  /** The worker (started now if not yet). */
  get(): ComputeClient {
    this.client ??= new ComputeClient();
    return this.client;
  }

  /** Stops whatever it computes (terminate + respawn); pending requests reject as cancelled. */
  cancel(): void {
    this.client?.cancel();
  }

  /** Times the worker was replaced to cancel. */
  get cancels(): number {
    return this.client?.cancels ?? 0;
  }
}
