import { defineConfig, type Plugin } from 'vitest/config';
import { fileURLToPath } from 'node:url';
import { dirname, resolve } from 'node:path';

const web = dirname(fileURLToPath(import.meta.url));
const repo = resolve(web, '..');

/**
 * The Content-Security-Policy of the built app: scripts, styles, workers, WASM,
 * data and images only from the app's own origin; WASM compiled with 'wasm-unsafe-eval'
 * (no JS eval); nothing inline, no plugins, no base or form targets. A meta tag added at
 * build time only: Vite's dev server injects inline styles for hot reload.
 */
export const CSP = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "worker-src 'self' blob:",
  "style-src 'self'",
  "img-src 'self' data: blob:",
  "font-src 'self'",
  "connect-src 'self'",
  "object-src 'none'",
  "base-uri 'none'",
  "form-action 'none'",
].join('; ');

function csp(): Plugin {
  return {
    name: 'handseg-csp',
    apply: 'build',
    transformIndexHtml: () => [{ tag: 'meta', attrs: { 'http-equiv': 'Content-Security-Policy', content: CSP }, injectTo: 'head-prepend' }],
  };
}

export default defineConfig({
  plugins: [csp()],
  root: web,
  publicDir: resolve(repo, 'public'),
  base: './',
  // three.js alone is ~600 kB minified; one chunk for it is fine for a local workbench.
  // Demo texts stay files (never inlined as data: URLs, which the CSP's connect-src 'self' refuses to fetch).
  build: {
    outDir: resolve(repo, 'dist'), emptyOutDir: true, target: 'es2022', chunkSizeWarningLimit: 1000,
    assetsInlineLimit: (file: string) => (file.endsWith('.txt') ? false : undefined),
  },
  worker: { format: 'es' },
  server: { fs: { allow: [repo] } },
  test: {
    dir: repo,
    // Tests live beside the code they test (`web/src/<layer>/<module>.test.ts`).
    include: ['web/src/**/*.test.ts'],
    environment: 'node',
  },
});
