// The folders of web/src are layers, and imports run one way: down. Each row below is one
// level, the highest first; a file may import its own folder and any folder of a lower
// row, never a folder of its own row or of a higher one:
//
//   app                    start-up and routing (main.ts, at the top of web/src, is part of it)
//   pages                  one module per page (Workbench, Compare, Evaluate, Sweep, Clustering, Live)
//   view | worker          renderers of what they are given | every worker, its protocol and
//                          its main-thread client (the only code that talks to the core)
//   wasm | store | glove   the core's typed facade over the generated bindings | IndexedDB,
//                          backup, migrations, ingest | Web Serial, glove protocols, recording names
//   model                  pure TS: domain types, edits, maths; imports nothing above it
//
// One more rule: only worker/ (and wasm/ itself) imports wasm/: the main thread never loads
// the core (docs/architecture.md). Tests beside the code follow the same rules as the code.
// And no source file (tests aside) grows past MAX_LINES.
import { readdirSync, readFileSync } from 'node:fs';
import { dirname, join, posix, relative, sep } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';

const LAYERS: readonly (readonly string[])[] = [
  ['app'],
  ['pages'],
  ['view', 'worker'],
  ['wasm', 'store', 'glove'],
  ['model'],
];
/** Folders whose code may import wasm/. */
const CORE_USERS = new Set(['worker', 'wasm']);
/** A source file longer than this is split (tests are not counted). */
const MAX_LINES = 700;

const SRC = dirname(fileURLToPath(import.meta.url));

/** Row of `layer` in LAYERS (0 = top), or -1 for a folder that is no layer. */
function rowOf(layer: string): number {
  return LAYERS.findIndex((row) => row.includes(layer));
}

/** The layer of a path relative to web/src (posix): its first folder; files at the top belong to app. */
function layerOf(path: string): string {
  const slash = path.indexOf('/');
  return slash < 0 ? 'app' : path.slice(0, slash);
}

/**
 * Why `from` (relative to web/src) may not import `to` (relative to web/src), or null when it
 * may. Both are posix paths.
 */
function violation(from: string, to: string): string | null {
  const a = layerOf(from), b = layerOf(to);
  if (a === b) return null;
  const ra = rowOf(a), rb = rowOf(b);
  if (ra < 0) return `${a}/ is no layer`;
  if (rb < 0) return `${b}/ is no layer`;
  if (rb < ra) return `${a} → ${b}: ${b} is above ${a}`;
  if (rb === ra) return `${a} → ${b}: ${a} and ${b} are beside each other, neither may import the other`;
  if (b === 'wasm' && !CORE_USERS.has(a)) return `${a} → wasm: only worker/ uses the core`;
  return null;
}

/** Every TypeScript file of web/src (posix, relative), without the generated bindings. */
function sources(dir = SRC): string[] {
  return readdirSync(dir, { withFileTypes: true }).flatMap((e) => {
    const p = join(dir, e.name);
    if (e.isDirectory()) return e.name === 'pkg' || e.name === 'node_modules' ? [] : sources(p);
    return e.name.endsWith('.ts') && !e.name.endsWith('.d.ts') ? [relative(SRC, p).split(sep).join('/')] : [];
  }).sort();
}

/** The code of a file without its comments (an import named in a comment is no import). */
function code(text: string): string {
  return text.replace(/\/\*[\s\S]*?\*\//g, '').replace(/^\s*\/\/.*$/gm, '');
}

/**
 * The relative module paths a file names: static and dynamic imports, re-exports, and the
 * `new URL('./x.worker.ts', import.meta.url)` a worker is started from.
 */
function importsOf(text: string): string[] {
  const out = new Set<string>();
  const re = /(?:\bfrom\s*|\bimport\s*\(\s*|^\s*import\s+|\bnew URL\(\s*|import\.meta\.glob(?:<[^>]*>)?\(\s*)['"](\.{1,2}\/[^'"]+)['"]/gm;
  for (const m of code(text).matchAll(re)) if (m[1]) out.add(m[1]);
  return [...out];
}

describe('the layers of web/src', () => {
  const files = sources();

  it('finds the source tree', () => {
    expect(files).toContain('main.ts');
    expect(files).toContain('pages/workbench/workbench.ts');
    expect(files.length).toBeGreaterThan(50);
  });

  it('has every file in a layer', () => {
    const strays = files.filter((f) => rowOf(layerOf(f)) < 0);
    expect(strays, `files outside the layers ${LAYERS.flat().join(', ')}`).toEqual([]);
  });

  it('imports only downwards', () => {
    const found: string[] = [];
    for (const file of files) {
      for (const spec of importsOf(readFileSync(join(SRC, file), 'utf8'))) {
        const target = posix.normalize(posix.join(posix.dirname(file), spec));
        if (target.startsWith('../')) continue; // outside web/src: data and fixtures, not code
        const why = violation(file, target);
        if (why) found.push(`${file} imports '${spec}' (${why})`);
      }
    }
    expect(found, found.join('\n')).toEqual([]);
  });

  it('keeps source files under MAX_LINES lines', () => {
    const long = files.filter((f) => !f.endsWith('.test.ts'))
      .map((f) => ({ f, n: readFileSync(join(SRC, f), 'utf8').split('\n').length }))
      .filter(({ n }) => n > MAX_LINES).map(({ f, n }) => `${f}: ${n} lines`);
    expect(long, long.join('\n')).toEqual([]);
  });

  it('the rule itself: down is allowed, up, sideways and the core outside worker/ are not', () => {
    expect(violation('pages/compare.ts', 'view/dom.ts')).toBeNull();
    expect(violation('pages/live.ts', 'worker/live-client.ts')).toBeNull();
    expect(violation('worker/compute.worker.ts', 'wasm/core.ts')).toBeNull();
    expect(violation('view/heatmap.ts', 'model/palette.ts')).toBeNull();
    expect(violation('main.ts', 'app/app.ts')).toBeNull();
    expect(violation('view/help.ts', 'app/keymap.ts')).toMatch(/view → app: app is above view/);
    expect(violation('view/analysis-ui.ts', 'pages/page.ts')).toMatch(/view → pages/);
    expect(violation('model/palette.ts', 'worker/protocol.ts')).toMatch(/model → worker/);
    expect(violation('view/seg-panel.ts', 'worker/client.ts')).toMatch(/beside each other/);
    expect(violation('store/db.ts', 'glove/naming.ts')).toMatch(/beside each other/);
    expect(violation('pages/workbench/workbench.ts', 'wasm/core.ts')).toMatch(/only worker\/ uses the core/);
    expect(violation('demo/demo.ts', 'model/trial.ts')).toMatch(/demo\/ is no layer/);
  });

  it('reads imports the way the code writes them', () => {
    const text = [
      "import { a } from './a';",
      "import type { B } from '../model/b';",
      "export { c } from '../view/c';",
      "import './styles.css';",
      "const w = new Worker(new URL('./x.worker.ts', import.meta.url));",
      "const m = await import('../store/db');",
      "// import { no } from '../app/app';",
      "/** import { nor } from '../pages/page'; */",
      "import { three } from 'three';",
    ].join('\n');
    expect(importsOf(text).sort()).toEqual(['../model/b', '../store/db', '../view/c', './a', './styles.css', './x.worker.ts']);
  });
});
