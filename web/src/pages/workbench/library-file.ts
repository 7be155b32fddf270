// The library as one file: "Export library" saves every object store to a
// `handseg-library/1` JSON file; "Restore library…" replaces the library with one (in one
// transaction: a bad file or a full disk changes nothing). After a restore the other open
// tabs are told over the library channel and re-read the list.
import { exportLibrary, restoreLibrary, type LibraryChannel } from '../../store/backup';
import type { LibraryStore } from '../../store/db';
import { h } from '../../view/dom';

/** What the two buttons need from the workbench. */
export interface LibraryFileDeps {
  store: LibraryStore;
  channel: LibraryChannel;
  notify: (text: string, opts?: { tone?: 'info' | 'warn'; ms?: number }) => void;
  /** Re-reads the library after a restore. */
  refresh: () => Promise<void>;
}

const plural = (n: number, word: string) => `${n} ${word}${n === 1 ? '' : 's'}`;

/** The export button, the restore button and its (hidden) file input. */
export function libraryFileControls(deps: LibraryFileDeps): HTMLElement[] {
  const exportButton = h('button', { type: 'button', title: 'Save every trial, annotation, result and setting to one file' }, 'Export library');
  exportButton.addEventListener('click', () => void (async () => {
    try {
      const { blob, summary } = await exportLibrary(deps.store.connection);
      const a = h('a', { href: URL.createObjectURL(blob), download: `handseg-library-${new Date().toISOString().slice(0, 10)}.json` });
      document.body.append(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
      deps.notify(`Exported ${plural(summary.counts.trials ?? 0, 'trial')} (${(summary.bytes / 2 ** 20).toFixed(1)} MiB).`);
    } catch (e) {
      deps.notify(`Export failed: ${e instanceof Error ? e.message : String(e)}`, { tone: 'warn', ms: 0 });
    }
  })());
  const input = h('input', { type: 'file', accept: '.json,application/json', class: 'visually-hidden', 'aria-label': 'Library file to restore', tabindex: -1 });
  input.addEventListener('change', () => void (async () => {
    const f = input.files?.[0];
    input.value = '';
    if (!f) return;
    try {
      const r = await restoreLibrary(deps.store.connection, f.name, await f.text());
      deps.channel.changed(Object.keys(r.counts));
      await deps.refresh();
      const skipped = r.skipped.length ? `; not restored (unknown to this version): ${r.skipped.join(', ')}` : '';
      deps.notify(`Restored ${plural(r.counts.trials ?? 0, 'trial')} from ${f.name}${skipped}.`);
    } catch (e) {
      deps.notify(`${e instanceof Error ? e.message : String(e)}`, { tone: 'warn', ms: 0 });
    }
  })());
  const restoreButton = h('button', { type: 'button', title: 'Replace the library with an exported file' }, 'Restore library…');
  restoreButton.addEventListener('click', () => input.click());
  return [exportButton, restoreButton, input];
}
