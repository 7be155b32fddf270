// Entry point: opens the library, starts the compute worker and the app.
import './styles.css';
import { App } from './app/app';
import type { TestHooks } from './pages/workbench/test-hooks';
import { LibraryStore } from './store/db';
import { ComputeClient } from './worker/client';

declare global {
  interface Window {
    /** For end-to-end tests: read state, seek, sample the 3D canvas. */
    __handseg?: TestHooks;
  }
}

async function main(): Promise<void> {
  const root = document.getElementById('app');
  if (!root) return;
  const app = await App.create(root, await LibraryStore.open(), new ComputeClient());
  window.__handseg = app.testHooks();
  await app.start();
  document.body.dataset.ready = 'true';
}

main().catch((e: unknown) => {
  const root = document.getElementById('app');
  if (root) {
    const p = document.createElement('p');
    p.className = 'fatal';
    p.setAttribute('role', 'alert');
    p.textContent = `handseg could not start: ${e instanceof Error ? e.message : String(e)}`;
    root.replaceChildren(p);
  }
  document.body.dataset.ready = 'failed';
  console.error(e);
});
