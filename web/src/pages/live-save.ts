// The library summary of a live recording's trial text, from the compute worker's reader
// (the same reader every added file goes through).
import type { PageHost } from './page';
import type { TrialSummary } from '../model/trial';

/** Parses `text` as trial `name` in the compute worker; rejects with the reader's error. */
export function ingestSummary(host: PageHost, name: string, text: string): Promise<TrialSummary> {
  return host.client.request('summarizeTrial', { name, text });
}
