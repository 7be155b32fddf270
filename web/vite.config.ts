import { defineConfig } from 'vitest/config';
import { fileURLToPath } from 'node:url';
import { dirname, resolve } from 'node:path';

const web = dirname(fileURLToPath(import.meta.url));
const repo = resolve(web, '..');

export default defineConfig({
  root: web,
  publicDir: resolve(repo, 'public'),
  base: './',
  // three.js alone is ~600 kB minified; one chunk for it is fine for a local workbench.
  build: { outDir: resolve(repo, 'dist'), emptyOutDir: true, target: 'es2022', chunkSizeWarningLimit: 1000 },
  worker: { format: 'es' },
  server: { fs: { allow: [repo] } },
  test: {
    dir: repo,
    include: ['tests/unit/**/*.test.ts', 'web/src/**/*.test.ts'],
    environment: 'node',
  },
});
