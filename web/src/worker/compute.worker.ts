/// <reference lib="webworker" />
// The compute worker: owns the one WASM instance; the main thread never imports pkg.
import init, { version } from '../wasm/pkg/handseg.js';

const ready = init();

self.onmessage = async (ev: MessageEvent<{ kind: 'version' }>) => {
  await ready;
  if (ev.data.kind === 'version') self.postMessage({ kind: 'version', version: version() });
};
