// The evaluation page: over the annotated trials of the
// library (or of the library filter's view), paper Table 2 (mean ± std of each measure per
// method) and Fig. 6 (histograms of cut offsets and of the number of cuts per method),
// computed in the analysis worker a few trials per request with progress and Cancel (the
// Table 2 pooling too: the core's, `table2Rows`);
// exported as CSV and PNG. A peer comparison table (`handseg score --json`,
// docs/benchmarks.md) can be loaded and is listed beside ours.
import {
  ANALYSIS_METHODS, histogram, METHOD_LABEL, methodParamsJson, table2Csv, type AnalysisMethod, type Histogram,
  type Table2Row, type TrialMeasures,
} from '../model/analysis';
import { parsePeerScores, type PeerTable } from '../model/peer-scores';
import { colours, onPaletteChange } from '../model/palette';
import { ComputeError } from '../worker/client';
import { AnalysisWorker, textBatches, withSet } from './analysis-source';
import type { Page, PageHost } from './page';
import { download, pm, ProgressLine } from '../view/analysis-ui';
import { SetChoice } from './set-choice';
import { h } from '../view/dom';

/** Trials per worker request (progress is posted per trial × method within it). */
const BATCH = 4;
/** Fig. 6 bins: cut offsets 0…29 frames one frame wide, ≥ 30 in the last; cuts 0…11, ≥ 12 in the last. */
const OFFSET_BINS = 31;
const CUT_BINS = 13;

/** What one evaluation gathered, per method in trial order. */
interface Gathered {
  trials: string[];
  perMethod: Map<AnalysisMethod, TrialMeasures[]>;
  failures: string[];
  elapsedMs: number;
  /** The parameters used, as text. */
  params: string;
  /** The reference set's name. */
  set: string;
}

/** e.g. `R 5 mm, B 3 frames, offsets -2,0,2, full wrist, band search` */
function paramsText(p: { radiusConstMm: number; ignorebandFrames: number; offsets: number[]; wrist: string; search: string }): string {
  return `R ${p.radiusConstMm} mm, B ${p.ignorebandFrames} frames, offsets ${p.offsets.join(',')}, ${p.wrist} wrist, ${p.search} search`;
}

export class EvaluatePage implements Page {
  readonly id = 'evaluate';
  readonly label = 'Evaluate';
  readonly root: HTMLElement;
  private readonly worker: AnalysisWorker;
  private readonly scope: HTMLSelectElement;
  private readonly setChoice: SetChoice;
  private readonly runButton: HTMLButtonElement;
  private readonly progress: ProgressLine;
  private readonly message: HTMLElement;
  private readonly results: HTMLElement;
  private readonly tableBody: HTMLTableSectionElement;
  private readonly caption: HTMLElement;
  private readonly canvas: HTMLCanvasElement;
  /** The histograms drawn (redrawn on a palette change). */
  private fig6: { offsets: Histogram[]; cuts: Histogram[] } | null = null;
  private readonly figSummary: HTMLElement;
  private readonly csvButton: HTMLButtonElement;
  private readonly pngButton: HTMLButtonElement;
  private readonly peerInput: HTMLInputElement;
  private readonly peerSection: HTMLElement;
  private rows: Table2Row[] = [];
  private seq = 0;

  constructor(private readonly host: PageHost) {
    this.worker = new AnalysisWorker('Evaluate', (m, tone) => host.notify(m, tone));
    onPaletteChange(() => { if (this.fig6) this.drawFig6(this.fig6.offsets, this.fig6.cuts); });
    this.scope = h('select', { id: 'evaluate-scope', 'aria-label': 'Trials to evaluate' },
      h('option', { value: 'all' }, 'all annotated trials'), h('option', { value: 'filter' }, 'annotated trials the library filter shows'));
    this.setChoice = new SetChoice(host, 'evaluate-set');
    this.runButton = h('button', { type: 'button', class: 'primary' }, 'Evaluate');
    this.runButton.addEventListener('click', () => void this.run());
    this.progress = new ProgressLine('Evaluation', () => this.cancel());
    this.message = h('p', { class: 'muted', role: 'status' }, 'Evaluate segments every annotated trial with every method and scores it against its reference (paper §6.2).');
    this.caption = h('caption', {});
    this.tableBody = h('tbody');
    const table = h('table', { class: 'table2' }, this.caption,
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col' }, 'Method'), h('th', { scope: 'col', class: 'num' }, 'Trials'),
        h('th', { scope: 'col', class: 'num', title: 'best IoU reading, pooled over the reference intervals' }, 'Overlap union ratio'),
        h('th', { scope: 'col', class: 'num', title: 'the largest overlapping interval (paper’s literal wording)' }, 'Overlap (literal)'),
        h('th', { scope: 'col', class: 'num', title: 'frames, pooled over the reference cuts' }, 'Cut localisation'),
        h('th', { scope: 'col', class: 'num', title: 'per trial' }, 'Number of cuts'))),
      this.tableBody);
    this.csvButton = h('button', { type: 'button' }, 'Download CSV');
    this.csvButton.addEventListener('click', () => download('handseg-table2.csv', new Blob([table2Csv(this.rows)], { type: 'text/csv' })));
    this.pngButton = h('button', { type: 'button' }, 'Download PNG');
    this.pngButton.addEventListener('click', () => this.canvas.toBlob((b) => { if (b) download('handseg-fig6.png', b); }, 'image/png'));
    this.canvas = h('canvas', { class: 'fig6', role: 'img', 'aria-label': 'Histograms of cut offsets and numbers of cuts per method (paper Fig. 6)' });
    this.figSummary = h('p', { class: 'muted' });
    this.results = h('section', { class: 'eval-results', 'aria-label': 'Evaluation results', hidden: true },
      h('h3', {}, 'Table 2 — mean ± std'), table, h('div', { class: 'tools' }, this.csvButton, this.pngButton),
      h('h3', {}, 'Fig. 6 — cut offsets and number of cuts'), this.canvas, this.figSummary);
    this.peerInput = h('input', { type: 'file', accept: '.json,application/json', class: 'visually-hidden', tabindex: -1, 'aria-label': 'Peer scores JSON file' });
    this.peerInput.addEventListener('change', () => {
      const f = this.peerInput.files?.[0];
      this.peerInput.value = '';
      if (f) void f.text().then((t) => this.loadPeers(f.name, t));
    });
    const peerButton = h('button', { type: 'button' }, 'Load peer table…');
    peerButton.addEventListener('click', () => this.peerInput.click());
    this.peerSection = h('section', { class: 'peer-results', 'aria-label': 'Peer comparison table', hidden: true });
    this.root = h('div', { class: 'analysis evaluate', 'data-status': 'idle' },
      h('header', { class: 'page-head' }, h('h2', {}, 'Evaluate'),
        h('div', { class: 'tools' }, this.scope, this.setChoice.root, this.runButton, this.progress.root, peerButton, this.peerInput)),
      h('p', { class: 'hint' }, 'Paper Table 2 and Fig. 6 over the annotated trials: every method of the core with the panel’s R, B, offsets and wrist (reprojection as each method’s preset), scored against each trial’s reference annotation.'),
      this.message, this.results, this.peerSection);
  }

  shown(): void {
    this.setChoice.shown();
  }

  hidden(): void {
    this.setChoice.hidden();
  }

  /** The entries in scope that have the chosen set, sorted by name, with that set. */
  private scoped() {
    const base = this.scope.value === 'filter' ? this.host.filteredEntries() : this.host.entries();
    return withSet(this.host, base, this.setChoice.value);
  }

  private setStatus(status: 'idle' | 'running' | 'done' | 'error' | 'cancelled', text: string): void {
    this.root.dataset.status = status;
    this.message.textContent = text;
  }

  /** Evaluates the trials in scope, a batch per request. */
  private async run(): Promise<void> {
    const seq = ++this.seq;
    const entries = await this.scoped();
    if (seq !== this.seq) return;
    if (entries.length === 0) {
      this.setStatus('idle', `No trial with the annotation set “${this.setChoice.value}” to evaluate (add trials with their _annot.txt, annotate, or widen the filter).`);
      return;
    }
    const params = this.host.segParams();
    const methods = [...ANALYSIS_METHODS];
    const paramsJson = Object.fromEntries(methods.map((m) => [m, methodParamsJson(m, params)]));
    const g: Gathered = { trials: [], perMethod: new Map(methods.map((m) => [m, []])), failures: [], elapsedMs: 0, params: paramsText(params), set: this.setChoice.value };
    const total = entries.length * methods.length;
    this.setStatus('running', `Evaluating ${entries.length} trials × ${methods.length} methods…`);
    this.runButton.disabled = true;
    this.progress.set(0, `0 of ${entries.length} trials`);
    const t0 = performance.now();
    try {
      for await (const { start, trials } of textBatches(this.host, entries, BATCH)) {
        const batch = trials.map((t) => ({ name: t.name, text: t.text, references: [t.set] }));
        const res = await this.worker.get().request('analyseTrials', { trials: batch, methods, paramsJson }, (done) => {
          if (seq === this.seq) this.progress.set((start * methods.length + done) / total, `${Math.min(entries.length, start + Math.ceil(done / methods.length))} of ${entries.length} trials`);
        });
        if (seq !== this.seq) return;
        for (const tr of res) {
          g.trials.push(tr.name);
          for (const run of tr.runs) {
            const m = run.measures[0]?.measures;
            if (run.error || !m) g.failures.push(`${tr.name} · ${run.method}: ${run.error ?? 'no reference'}`);
            else g.perMethod.get(run.method as AnalysisMethod)?.push(m);
          }
        }
      }
      const rows = await this.worker.get().request('table2Rows', { rows: ANALYSIS_METHODS.map((m) => ({ method: m, trials: g.perMethod.get(m) ?? [] })) });
      if (seq !== this.seq) return;
      g.elapsedMs = performance.now() - t0;
      this.progress.hide();
      this.show(g, rows);
    } catch (e) {
      if (seq !== this.seq) return;
      this.progress.hide();
      if (e instanceof ComputeError && e.cancelled) this.setStatus('cancelled', 'Cancelled.');
      else this.setStatus('error', `Not evaluated: ${e instanceof Error ? e.message : String(e)}`);
    } finally {
      if (seq === this.seq) this.runButton.disabled = false;
    }
  }

  private cancel(): void {
    this.seq++;
    this.worker.cancel();
    this.progress.hide();
    this.runButton.disabled = false;
    this.setStatus('cancelled', 'Cancelled.');
  }

  private show(g: Gathered, rows: Table2Row[]): void {
    this.rows = rows;
    this.caption.textContent = `${g.trials.length} trials against the set “${g.set}”, ${g.params}; mean ± population std (overlap union and cut localisation pooled over the reference intervals and cuts, cuts over trials).`;
    this.tableBody.replaceChildren(...this.rows.map((r) => h('tr', { 'data-method': r.method },
      h('th', { scope: 'row' }, METHOD_LABEL[r.method as AnalysisMethod] ?? r.method), h('td', { class: 'num' }, String(r.trials)),
      h('td', { class: 'num' }, pm(r.overlapUnion, 3)), h('td', { class: 'num' }, pm(r.overlapUnionLiteral, 3)),
      h('td', { class: 'num' }, pm(r.cutLocalisation, 3)), h('td', { class: 'num' }, pm(r.numberOfCuts, 3)))));
    const offsets = ANALYSIS_METHODS.map((m) => histogram((g.perMethod.get(m) ?? []).flatMap((t) => t.cutLocalisationFrames), 1, OFFSET_BINS));
    const cuts = ANALYSIS_METHODS.map((m) => histogram((g.perMethod.get(m) ?? []).map((t) => t.numberOfCuts), 1, CUT_BINS));
    this.drawFig6(offsets, cuts);
    this.figSummary.textContent = ANALYSIS_METHODS.map((m, k) => {
      const o = offsets[k], c = cuts[k];
      const within = o ? o.counts.slice(0, 6).reduce((a, b) => a + b, 0) : 0;
      const all = o ? o.counts.reduce((a, b) => a + b, 0) : 0;
      const mode = c ? c.counts.indexOf(Math.max(...c.counts)) : 0;
      return `${METHOD_LABEL[m]}: ${all ? Math.round((100 * within) / all) : 0} % of the reference cuts within 5 frames, most often ${mode} cuts`;
    }).join('; ') + '.';
    this.results.hidden = false;
    this.root.dataset.elapsedMs = String(Math.round(g.elapsedMs));
    this.root.dataset.trials = String(g.trials.length);
    const fails = g.failures.length ? ` ${g.failures.length} runs failed: ${g.failures.slice(0, 3).join('; ')}${g.failures.length > 3 ? '…' : ''}` : '';
    this.setStatus('done', `Evaluated ${g.trials.length} trials × ${ANALYSIS_METHODS.length} methods in ${(g.elapsedMs / 1000).toFixed(1)} s.${fails}`);
  }

  /** Paper Fig. 6: one row per method, cut offsets (frames) left, number of cuts right. */
  private drawFig6(offsets: Histogram[], cuts: Histogram[]): void {
    this.fig6 = { offsets, cuts };
    const [offsetColour, cutsColour] = colours().series;
    const dpr = Math.min(2, window.devicePixelRatio || 1);
    const W = 860, rowH = 96, top = 28, H = top + rowH * ANALYSIS_METHODS.length + 24;
    this.canvas.width = W * dpr;
    this.canvas.height = H * dpr;
    this.canvas.style.width = `${W}px`;
    this.canvas.style.height = `${H}px`;
    const ctx = this.canvas.getContext('2d');
    if (!ctx) return;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, W, H);
    ctx.font = '12px system-ui, sans-serif';
    ctx.fillStyle = '#1f2933';
    const labelW = 130, gap = 30, leftW = 440, rightW = W - labelW - leftW - gap - 20;
    ctx.fillText('cut offset to the closest computed cut (frames; last bin ≥ 30)', labelW, 16);
    ctx.fillText('number of cuts per trial (reference: 4)', labelW + leftW + gap, 16);
    ANALYSIS_METHODS.forEach((m, k) => {
      const y0 = top + k * rowH;
      ctx.fillStyle = '#1f2933';
      ctx.fillText(METHOD_LABEL[m], 4, y0 + rowH / 2);
      const panel = (hist: Histogram | undefined, x0: number, w: number, colour: string, tickEvery: number) => {
        if (!hist) return;
        const max = Math.max(1, ...hist.counts);
        const bw = w / hist.counts.length, ph = rowH - 30;
        ctx.strokeStyle = '#d9dee4';
        ctx.strokeRect(x0, y0, w, ph);
        ctx.fillStyle = colour;
        hist.counts.forEach((c, i) => {
          const bh = (ph * c) / max;
          ctx.fillRect(x0 + i * bw + 1, y0 + ph - bh, Math.max(1, bw - 2), bh);
        });
        ctx.fillStyle = '#5b6672';
        for (let i = 0; i < hist.counts.length; i += tickEvery) ctx.fillText(String(i * hist.width), x0 + i * bw + 1, y0 + ph + 12);
        ctx.fillText(`max ${max}`, x0 + w - 44, y0 + 12);
      };
      panel(offsets[k], labelW, leftW, offsetColour, 5);
      panel(cuts[k], labelW + leftW + gap, rightW, cutsColour, 2);
    });
  }

  /** Shows a peer comparison table (`handseg score --json`) beside ours. */
  private loadPeers(name: string, text: string): void {
    let t: PeerTable;
    try {
      t = parsePeerScores(text);
    } catch (e) {
      this.host.notify(`${name}: ${e instanceof Error ? e.message : String(e)}`, 'warn');
      return;
    }
    const sets = [...new Set(t.rows.map((r) => r.set))];
    const fmt = (v: number | null, d: number) => (v === null ? '—' : v.toFixed(d));
    this.peerSection.replaceChildren(h('h3', {}, `Peer comparison — ${name}`),
      t.meta.length ? h('p', { class: 'muted' }, t.meta.map(([k, v]) => `${k}: ${v}`).join(' · ')) : '',
      ...sets.map((set) => h('table', { class: 'table2 peers', 'data-set': set },
        h('caption', {}, `set ${set}`),
        h('thead', {}, h('tr', {}, ...['Method', 'Trials', 'Overlap union', 'Overlap (literal)', 'Cut localisation', 'Number of cuts', 'Covering', 'F1 @5', 'F1 @1 %', 'Hausdorff', 'Warm (ms)']
          .map((c, i) => h('th', { scope: 'col', class: i ? 'num' : '' }, c)))),
        h('tbody', {}, ...t.rows.filter((r) => r.set === set).map((r) => h('tr', {},
          h('th', { scope: 'row' }, r.method), h('td', { class: 'num' }, `${r.trials}${r.failed ? ` (${r.failed} failed)` : ''}`),
          h('td', { class: 'num' }, pm(r.overlapUnion, 3)), h('td', { class: 'num' }, pm(r.overlapUnionLiteral, 3)),
          h('td', { class: 'num' }, pm(r.cutLocalisation, 2)), h('td', { class: 'num' }, pm(r.numberOfCuts, 2)),
          h('td', { class: 'num' }, fmt(r.covering, 3)), h('td', { class: 'num' }, fmt(r.f1At5, 3)), h('td', { class: 'num' }, fmt(r.f1At1Percent, 3)),
          h('td', { class: 'num' }, fmt(r.hausdorffFrames, 1)), h('td', { class: 'num' }, r.warmMedianS === null ? '—' : (r.warmMedianS * 1000).toFixed(1))))))));
    this.peerSection.hidden = false;
    this.host.notify(`Loaded ${t.rows.length} peer rows from ${name}.`);
  }
}
