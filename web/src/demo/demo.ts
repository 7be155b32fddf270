// The demo library: the trials the project made itself in `data/demo/` (trials and their
// `_annot.txt`), bundled at build time. An empty or missing folder yields no demo.
import type { TextFile } from '../app/ingest';

const files = import.meta.glob<string>('../../../data/demo/*.txt', { query: '?raw', import: 'default' });

/** The demo files, sorted by name. */
export async function demoFiles(): Promise<TextFile[]> {
  const entries = Object.entries(files).sort(([a], [b]) => (a < b ? -1 : a > b ? 1 : 0));
  return Promise.all(entries.map(async ([path, load]) => ({ name: path.slice(path.lastIndexOf('/') + 1), text: await load() })));
}
