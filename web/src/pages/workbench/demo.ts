// The demo library: the trials the project made itself in `data/demo/` (trials and their
// `_annot.txt`), emitted as static files at build time and fetched on demand. An empty or
// missing folder yields no demo.
import type { TextFile } from '../../store/ingest';

const urls = import.meta.glob<string>('../../../../data/demo/*.txt', { query: '?url', import: 'default', eager: true });

/** The demo files, sorted by name, fetched in parallel. */
export async function demoFiles(): Promise<TextFile[]> {
  const entries = Object.entries(urls).sort(([a], [b]) => (a < b ? -1 : a > b ? 1 : 0));
  return Promise.all(entries.map(async ([path, url]) => {
    const res = await fetch(url);
    if (!res.ok) throw new Error(`demo file ${path}: HTTP ${res.status}`);
    return { name: path.slice(path.lastIndexOf('/') + 1), text: await res.text() };
  }));
}
