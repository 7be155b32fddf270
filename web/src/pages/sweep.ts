// The parameter sweep page (paper §6.1 / Fig. 3): heatmaps of the mean
// overlap union ratio and cut localisation over radius constant R × ignoreband B, without
// and with reprojection, over the annotated trials; computed in the analysis worker
// (`sweep::SweepJob`: one trial × one R per step, the contours of one R shared across B and
// reprojection), a few trials per request so the maps fill in as it runs. Clicking a cell
// applies its parameters to the workbench's panel.
import {
  DEFAULT_SWEEP_GRID, methodParamsJson, range, scalePosition, type SweepGridSpec,
} from '../model/analysis';
import { colours, hex, onPaletteChange, textOn } from '../model/palette';
import { ComputeError } from '../worker/client';
import type { SweepCellResult } from '../model/analysis';
import { AnalysisWorker, textBatches, withSet } from './analysis-source';
import type { Page, PageHost } from './page';
import { ProgressLine } from '../view/analysis-ui';
import { SetChoice } from './set-choice';
import { h } from '../view/dom';

/** Trials per worker request. */
const BATCH = 3;

type Measure = 'overlapUnion' | 'cutLocalisation';
type GridInput = 'r0' | 'r1' | 'rStep' | 'b0' | 'b1';
const MEASURES: readonly { key: Measure; title: string; digits: number; lowerIsBetter: boolean }[] = [
  { key: 'overlapUnion', title: 'Overlap union ratio (best 1.0)', digits: 3, lowerIsBetter: false },
  { key: 'cutLocalisation', title: 'Cut localisation in frames (best 0.0)', digits: 2, lowerIsBetter: true },
];

export class SweepPage implements Page {
  readonly id = 'sweep';
  readonly label = 'Sweep';
  readonly root: HTMLElement;
  private readonly worker: AnalysisWorker;
  private readonly inputs: Record<GridInput, HTMLInputElement>;
  private readonly runButton: HTMLButtonElement;
  private readonly progress: ProgressLine;
  private readonly message: HTMLElement;
  private readonly maps: HTMLElement;
  private readonly scope: HTMLSelectElement;
  private readonly setChoice: SetChoice;
  private seq = 0;
  private grid: SweepGridSpec = DEFAULT_SWEEP_GRID;
  private cells: SweepCellResult[] = [];
  /** Trials behind the drawn maps (null: none drawn). */
  private drawnTrials: number | null = null;

  constructor(private readonly host: PageHost) {
    this.worker = new AnalysisWorker('Sweep', (m, tone) => host.notify(m, tone));
    onPaletteChange(() => { if (this.drawnTrials !== null && this.cells.length) this.render(this.drawnTrials); });
    const num = (id: string, label: string, value: number, step: number) =>
      h('input', { type: 'number', id, step, value, min: 0, 'aria-label': label, class: 'num-input' });
    this.inputs = {
      r0: num('sweep-r0', 'R from (mm)', 3.5, 0.25), r1: num('sweep-r1', 'R to (mm)', 5.5, 0.25), rStep: num('sweep-rstep', 'R step (mm)', 0.25, 0.05),
      b0: num('sweep-b0', 'B from (frames)', 2, 1), b1: num('sweep-b1', 'B to (frames)', 6, 1),
    };
    this.scope = h('select', { id: 'sweep-scope', 'aria-label': 'Trials to sweep over' },
      h('option', { value: 'all' }, 'all annotated trials'), h('option', { value: 'filter' }, 'annotated trials the library filter shows'));
    this.setChoice = new SetChoice(host, 'sweep-set');
    this.runButton = h('button', { type: 'button', class: 'primary' }, 'Run sweep');
    this.runButton.addEventListener('click', () => void this.run());
    this.progress = new ProgressLine('Sweep', () => this.cancel());
    this.message = h('p', { class: 'muted', role: 'status' }, 'Run the sweep to fill the maps (paper Fig. 3); click a cell to apply its R and B to the workbench.');
    this.maps = h('div', { class: 'sweep-maps' });
    const i = this.inputs;
    this.root = h('div', { class: 'analysis sweep', 'data-status': 'idle' },
      h('header', { class: 'page-head' }, h('h2', {}, 'Sweep'),
        h('div', { class: 'tools' },
          h('span', { class: 'field' }, 'R ', i.r0, '…', i.r1, ' step ', i.rStep, ' mm'),
          h('span', { class: 'field' }, 'B ', i.b0, '…', i.b1, ' frames'), this.scope, this.setChoice.root, this.runButton, this.progress.root)),
      h('p', { class: 'hint' }, 'Means over the annotated trials of the panel’s method with each R (search radius r = R·√N) and ignoreband B, without (left) and with (right) the reprojection test. Brighter is better, one scale per measure (viridis; cividis in the colour-blind-safe palette).'),
      this.message, this.maps);
  }

  shown(): void {
    this.setChoice.shown();
  }

  hidden(): void {
    this.setChoice.hidden();
  }

  private setStatus(status: 'idle' | 'running' | 'done' | 'error' | 'cancelled', text: string): void {
    this.root.dataset.status = status;
    this.message.textContent = text;
  }

  /** The grid the inputs describe, or a message saying what is wrong. */
  private readGrid(): SweepGridSpec | string {
    const v = (k: GridInput) => Number(this.inputs[k].value);
    const radii = range(v('r0'), v('r1'), v('rStep'));
    const bands = range(Math.round(v('b0')), Math.round(v('b1')), 1);
    if (radii.length === 0 || radii.some((r) => !(r > 0))) return 'R: give positive numbers from ≤ to with a positive step (at most 1000 values).';
    if (bands.length === 0) return 'B: give whole frame counts from ≤ to.';
    if (radii.length * bands.length > 400) return `${radii.length} × ${bands.length} cells: choose at most 400 per map.`;
    return { radiiMm: radii, ignorebandsFrames: bands, reproject: [false, true] };
  }

  private async run(): Promise<void> {
    const grid = this.readGrid();
    if (typeof grid === 'string') {
      this.setStatus('error', grid);
      return;
    }
    const base = this.scope.value === 'filter' ? this.host.filteredEntries() : this.host.entries();
    const seq = ++this.seq;
    const entries = await withSet(this.host, base, this.setChoice.value);
    if (seq !== this.seq) return;
    if (entries.length === 0) {
      this.setStatus('idle', `No trial with the annotation set “${this.setChoice.value}” to sweep over.`);
      return;
    }
    this.grid = grid;
    this.cells = [];
    const params = this.host.segParams();
    const client = this.worker.get();
    this.runButton.disabled = true;
    this.setStatus('running', `Sweeping ${grid.radiiMm.length} × ${grid.ignorebandsFrames.length} × 2 cells of method ${params.method} over ${entries.length} trials…`);
    this.progress.set(0, `0 of ${entries.length} trials`);
    const t0 = performance.now();
    try {
      await client.request('sweepStart', { paramsJson: methodParamsJson(params.method, params), ...grid });
      const units = entries.length * grid.radiiMm.length;
      for await (const batch of textBatches(this.host, entries, BATCH)) {
        const trials = batch.trials.map((t) => ({ name: t.name, text: t.text, reference: t.set.intervals }));
        const res = await client.request('sweepTrials', { trials }, (done) => {
          if (seq === this.seq) this.progress.set(done / units, `${Math.floor(done / grid.radiiMm.length)} of ${entries.length} trials`);
        });
        if (seq !== this.seq) return;
        this.cells = res.cells;
        this.render(res.trialsDone);
      }
      const ms = performance.now() - t0;
      this.progress.hide();
      this.root.dataset.elapsedMs = String(Math.round(ms));
      this.root.dataset.trials = String(entries.length);
      this.setStatus('done', `Swept ${this.cells.length} cells of method ${params.method} (offsets ${params.offsets.join(',')}, ${params.wrist} wrist) over ${entries.length} trials in ${(ms / 1000).toFixed(1)} s. Click a cell to apply its parameters.`);
    } catch (e) {
      if (seq !== this.seq) return;
      this.progress.hide();
      if (e instanceof ComputeError && e.cancelled) this.setStatus('cancelled', 'Cancelled; the maps show the trials done before.');
      else this.setStatus('error', `Sweep failed: ${e instanceof Error ? e.message : String(e)}`);
    } finally {
      if (seq === this.seq) this.runButton.disabled = false;
    }
  }

  private cancel(): void {
    this.seq++;
    this.worker.cancel();
    this.progress.hide();
    this.runButton.disabled = false;
    this.setStatus('cancelled', 'Cancelled; the maps show the trials done before.');
  }

  /** Draws the four maps (two measures × reprojection off, on) from `this.cells`. */
  private render(trialsDone: number): void {
    this.drawnTrials = trialsDone;
    const scale = colours().sequential;
    const applied = this.host.segParams();
    const maps: HTMLElement[] = [];
    for (const m of MEASURES) {
      const values = this.cells.map((c) => c[m.key]);
      const lo = Math.min(...values), hi = Math.max(...values);
      const bestValue = m.lowerIsBetter ? lo : hi;
      for (const rp of [false, true]) {
        const title = `${m.title} — ${rp ? 'with' : 'without'} reprojection`;
        const rows = this.grid.radiiMm.map((r) => h('tr', {}, h('th', { scope: 'row' }, r.toFixed(2)),
          ...this.grid.ignorebandsFrames.map((b) => {
            const c = this.cells.find((x) => x.radius === r && x.ignoreband === b && x.reproject === rp);
            if (!c) return h('td', {}, '');
            const rgb = scale(scalePosition(c[m.key], lo, hi, m.lowerIsBetter));
            const label = `R ${r}, B ${b}, reprojection ${rp ? 'on' : 'off'}: overlap union ${c.overlapUnion.toFixed(3)}, cut localisation ${c.cutLocalisation.toFixed(2)} frames, ${c.numberOfCuts.toFixed(2)} cuts`;
            const isApplied = applied.radiusConstMm === r && applied.ignorebandFrames === b && applied.reprojection === rp;
            const btn = h('button', {
              type: 'button', class: `cell${c[m.key] === bestValue ? ' best' : ''}${isApplied ? ' applied' : ''}`, title: `${label}. Click to apply.`,
              'aria-label': `${label}. Apply`, 'data-radius': r, 'data-ignoreband': b, 'data-reproject': rp ? 'on' : 'off',
              'data-ou': c.overlapUnion, 'data-cl': c.cutLocalisation, 'data-cuts': c.numberOfCuts,
              style: `background: ${hex(rgb)}; color: ${textOn(rgb)}`,
            }, c[m.key].toFixed(m.digits));
            btn.addEventListener('click', () => this.apply(r, b, rp));
            return h('td', {}, btn);
          })));
        maps.push(h('figure', { class: 'sweep-map', 'data-measure': m.key, 'data-reproject': rp ? 'on' : 'off' },
          h('figcaption', {}, title),
          h('table', {}, h('caption', { class: 'visually-hidden' }, `${title}; rows R in mm, columns B in frames`),
            h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'R \\ B'), ...this.grid.ignorebandsFrames.map((b) => h('th', { scope: 'col' }, String(b))))),
            h('tbody', {}, ...rows))));
      }
    }
    // The colour key: the scale from the worst to the best value of each measure (per map pair).
    const stops = [0, 0.25, 0.5, 0.75, 1].map((t) => hex(scale(t))).join(', ');
    const key = h('p', { class: 'sweep-key swatches' }, h('span', { class: 'muted' }, 'Colours, per measure:'),
      h('span', { class: 'key-item' }, 'worst', h('span', { class: 'sw wide', style: `background: linear-gradient(90deg, ${stops})`, 'aria-hidden': 'true' }), 'best'),
      ...MEASURES.map((m) => {
        const values = this.cells.map((c) => c[m.key]);
        const lo = Math.min(...values), hi = Math.max(...values);
        const [worst, best] = m.lowerIsBetter ? [hi, lo] : [lo, hi];
        return h('span', { class: 'muted' }, `${m.title}: ${worst.toFixed(m.digits)} … ${best.toFixed(m.digits)}`);
      }));
    this.maps.replaceChildren(...maps, key, h('p', { class: 'muted' }, `over ${trialsDone} trial${trialsDone === 1 ? '' : 's'}; outlined: the best cell of each measure.`));
  }

  /** Applies a cell's R, B and reprojection to the panel (which re-segments the open trial). */
  private apply(radius: number, ignoreband: number, reproject: boolean): void {
    const p = this.host.segParams();
    this.host.setSegParams({ ...p, radiusConstMm: radius, ignorebandFrames: ignoreband, reprojection: reproject });
    this.host.notify(`Applied R = ${radius} mm, B = ${ignoreband} frames, reprojection ${reproject ? 'on' : 'off'}.`);
    for (const b of this.maps.querySelectorAll<HTMLButtonElement>('button.cell')) {
      b.classList.toggle('applied', Number(b.dataset.radius) === radius && Number(b.dataset.ignoreband) === ignoreband && b.dataset.reproject === (reproject ? 'on' : 'off'));
    }
  }
}
