const worker = new Worker(new URL('./worker/compute.worker.ts', import.meta.url), { type: 'module' });
worker.onmessage = (ev: MessageEvent<{ kind: string; version: string }>) => {
  const boot = document.getElementById('boot');
  if (boot) boot.textContent = `handseg ${ev.data.version}`;
};
worker.postMessage({ kind: 'version' });
