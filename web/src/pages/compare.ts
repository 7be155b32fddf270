// The comparison page (paper Fig. 5): for the trial open in the workbench,
// one track per reference set (at the bottom) and one per automatic method above, each
// showing the intervals between its cuts coloured by the best-matched interval of the
// set chosen under "Score against" (the one choice of every page, pages/score-against.ts),
// with the paper §6.2 measures beside it and a legend of the colours. Clicking an interval
// seeks the workbench's playhead there. Everything is computed in the analysis worker.
import {
  ANALYSIS_METHODS, bestMatch, cutsToIntervals, matchColour, METHOD_LABEL, methodParamsJson, segmentsToCuts,
  type AnalysisMethod, type Span, type TrialMeasures,
} from '../model/analysis';
import { onPaletteChange } from '../model/palette';
import { displayLabel } from '../model/phases';
import type { Interval } from '../model/trial';
import { ComputeError } from '../worker/client';
import type { ReferenceSet, TrialAnalysis } from '../model/analysis';
import { AnalysisWorker, analysisTrial, PAIRED_SET } from './analysis-source';
import type { Page, PageHost } from './page';
import { SetChoice } from './set-choice';
import { ProgressLine } from '../view/analysis-ui';
import { h } from '../view/dom';
import { shortName } from '../view/library-view';

/** Methods top to bottom (paper Fig. 5: the baseline on top, the reference at the bottom). */
const TRACK_ORDER: readonly AnalysisMethod[] = ['speed', 'voegele', 'paper-nr', 'paper', 'handseg'];

type Agreement = Map<string, TrialMeasures>;

/** The reference segments (`.`-labelled intervals) of a set. */
function referenceSegments(intervals: readonly Interval[]): Span[] {
  return intervals.filter((iv) => iv.label.startsWith('.')).map((iv) => ({ startFrame: iv.startFrame, endFrame: iv.endFrame }));
}

/** The label of the annotation interval holding frame `f`, for naming a reference partition interval. */
function labelAt(intervals: readonly Interval[], f: number): string {
  const iv = intervals.find((i) => f >= i.startFrame && f < i.endFrame);
  return iv ? displayLabel(iv.label) : 'unlabelled';
}

export class ComparePage implements Page {
  readonly id = 'compare';
  readonly label = 'Compare';
  readonly root: HTMLElement;
  private readonly worker: AnalysisWorker;
  private readonly title: HTMLElement;
  private readonly message: HTMLElement;
  private readonly progress: ProgressLine;
  private readonly refChoice: SetChoice;
  private readonly legend: HTMLElement;
  private readonly table: HTMLTableElement;
  private readonly body: HTMLTableSectionElement;
  private readonly recompute: HTMLButtonElement;
  private visible = false;
  private seq = 0;
  private shownKey: string | null = null;
  private analysis: TrialAnalysis | null = null;
  private refs: ReferenceSet[] = [];
  private readonly cache = new Map<string, { analysis: TrialAnalysis; refs: ReferenceSet[]; agreement: Agreement }>();
  /** Measures of reference set `r` against set `k`, under the key `k/r` (inter-annotator agreement). */
  private agreement: Agreement = new Map();
  private cursorRaf = 0;
  private lastCursor = -1;

  constructor(private readonly host: PageHost) {
    this.worker = new AnalysisWorker('Compare', (m, tone) => host.notify(m, tone));
    this.title = h('h2', {}, 'Compare');
    this.recompute = h('button', { type: 'button' }, 'Recompute');
    this.recompute.addEventListener('click', () => { this.shownKey = null; this.cache.clear(); void this.ensure(); });
    this.progress = new ProgressLine('Comparison', () => this.cancel());
    this.refChoice = new SetChoice(host, 'compare-ref');
    host.scoreAgainst.onChange(() => this.render());
    onPaletteChange(() => this.render());
    this.legend = h('div', { class: 'compare-legend swatches', role: 'group', 'aria-label': 'What the colours mean' });
    this.message = h('p', { class: 'muted', role: 'status' });
    this.body = h('tbody');
    this.table = h('table', { class: 'compare-tracks' },
      h('caption', { class: 'visually-hidden' }, 'Segmentation tracks and their measures against the reference'),
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col' }, 'Track'), h('th', { scope: 'col', class: 'strip-col' }, 'Intervals between cuts'),
        h('th', { scope: 'col', class: 'num', title: 'mean over the reference intervals, best IoU reading' }, 'Overlap union'),
        h('th', { scope: 'col', class: 'num', title: 'mean over the reference intervals, the largest overlapping interval (paper’s literal wording)' }, 'Overlap (literal)'),
        h('th', { scope: 'col', class: 'num', title: 'mean distance of the reference cuts to the closest computed cut' }, 'Cut loc. (fr.)'),
        h('th', { scope: 'col', class: 'num', title: 'cuts found / cuts in the reference' }, 'Cuts'),
        h('th', { scope: 'col', class: 'num' }, 'Time'))),
      this.body);
    this.table.hidden = true;
    this.root = h('div', { class: 'analysis compare', 'data-status': 'idle' },
      h('header', { class: 'page-head' }, this.title, h('div', { class: 'tools' }, this.refChoice.root, this.recompute, this.progress.root)),
      h('p', { class: 'hint' }, 'Paper Fig. 5: each track shows the intervals between its cuts, coloured by the interval of the “Score against” set they match best (largest overlap union ratio; grey: none). Click an interval to move the workbench’s playhead there.'),
      this.message, h('div', { class: 'table-wrap' }, this.table), this.legend);
    host.onSelect(() => { if (this.visible) void this.ensure(); });
    host.onLibraryChange(() => { if (this.visible) void this.ensure(); });
  }

  shown(): void {
    this.visible = true;
    this.refChoice.shown();
    void this.ensure();
    const loop = () => {
      this.drawCursor();
      this.cursorRaf = requestAnimationFrame(loop);
    };
    this.cursorRaf = requestAnimationFrame(loop);
  }

  hidden(): void {
    this.visible = false;
    this.refChoice.hidden();
    cancelAnimationFrame(this.cursorRaf);
  }

  private setStatus(status: 'idle' | 'running' | 'done' | 'error' | 'cancelled', text = ''): void {
    this.root.dataset.status = status;
    this.message.textContent = text;
  }

  /** Computes (or takes from the cache) the tracks of the open trial. */
  private async ensure(): Promise<void> {
    const id = this.host.selectedId();
    const entry = id ? this.host.entries().find((e) => e.id === id) : undefined;
    if (!entry) {
      this.seq++;
      this.shownKey = null;
      this.analysis = null;
      this.title.textContent = 'Compare';
      this.table.hidden = true;
      this.progress.hide();
      this.setStatus('idle', 'Open a trial in the workbench to compare its segmentations.');
      return;
    }
    const trial = await analysisTrial(this.host, entry);
    if (!trial || this.host.selectedId() !== entry.id) return;
    const params = this.host.segParams();
    const paramsJson = Object.fromEntries(ANALYSIS_METHODS.map((m) => [m, methodParamsJson(m, params)]));
    const key = `${entry.id}|${trial.text.length}|${JSON.stringify(trial.references)}|${JSON.stringify(paramsJson)}`;
    if (key === this.shownKey) return;
    this.title.textContent = `Compare — ${shortName(entry.id)}`;
    const hit = this.cache.get(key);
    if (hit) {
      this.shownKey = key;
      this.show(hit.analysis, hit.refs, hit.agreement);
      return;
    }
    const seq = ++this.seq;
    this.shownKey = key;
    this.setStatus('running', trial.references.length ? '' : 'This trial has no reference annotation: the tracks are shown without measures.');
    this.progress.set(0, 'segmenting');
    const t0 = performance.now();
    try {
      const [res] = await this.worker.get().request('analyseTrials', { trials: [trial], methods: [...ANALYSIS_METHODS], paramsJson },
        (done, total, stage) => { if (seq === this.seq) this.progress.set(done / Math.max(1, total), stage?.split(' · ').pop() ?? ''); });
      if (seq !== this.seq || !res) return;
      // Every reference set against every other (inter-annotator agreement).
      const agreement: Agreement = new Map();
      for (const [k, a] of trial.references.entries()) {
        for (const [r, b] of trial.references.entries()) {
          if (r === k) continue;
          agreement.set(`${k}/${r}`, await this.worker.get().request('scoreAgainst', { reference: a.intervals, segments: referenceSegments(b.intervals), nFrames: res.nFrames }));
        }
      }
      if (seq !== this.seq) return;
      this.cache.set(key, { analysis: res, refs: trial.references, agreement });
      while (this.cache.size > 16) this.cache.delete(this.cache.keys().next().value as string);
      this.progress.hide();
      this.show(res, trial.references, agreement);
      this.root.dataset.elapsedMs = String(Math.round(performance.now() - t0));
    } catch (e) {
      if (seq !== this.seq) return;
      this.progress.hide();
      this.shownKey = null;
      if (e instanceof ComputeError && e.cancelled) this.setStatus('cancelled', 'Cancelled. Recompute to try again.');
      else this.setStatus('error', `Not compared: ${e instanceof Error ? e.message : String(e)}`);
    }
  }

  private cancel(): void {
    this.seq++;
    this.worker.cancel();
    this.progress.hide();
    this.shownKey = null;
    this.setStatus('cancelled', 'Cancelled. Recompute to try again.');
  }

  private show(analysis: TrialAnalysis, refs: ReferenceSet[], agreement: Agreement): void {
    this.analysis = analysis;
    this.refs = refs;
    this.agreement = agreement;
    this.root.dataset.status = 'done';
    this.render();
  }

  /** Draws the tracks against the chosen reference set. */
  private render(): void {
    const a = this.analysis;
    if (!a) return;
    const n = a.nFrames;
    const against = this.host.scoreAgainst.value;
    const k = this.refs.findIndex((r) => r.name === against);
    const primary = this.refs[k];
    if (this.root.dataset.status === 'done') {
      this.message.textContent = this.refs.length === 0 ? 'This trial has no annotation set: the tracks are shown without measures.'
        : primary ? '' : `This trial has no annotation set “${against}” to score against: choose another under Score against.`;
    }
    const primaryParts = primary ? cutsToIntervals(segmentsToCuts(referenceSegments(primary.intervals), n), n) : [];
    const rows: HTMLTableRowElement[] = [];
    for (const m of TRACK_ORDER) {
      const run = a.runs.find((r) => r.method === m);
      if (!run) continue;
      const parts = cutsToIntervals(run.cuts, n);
      const match = bestMatch(primaryParts, parts);
      const measures = run.measures[k]?.measures;
      const strip = this.strip(METHOD_LABEL[m], parts, n, (i) => match[i] ?? -1,
        (i) => (match[i] ?? -1) >= 0 ? `matches reference interval ${(match[i] ?? 0) + 1}` : 'matches no reference interval');
      const cells = run.error
        ? [h('td', { colspan: 4, class: 'error-text' }, run.error)]
        : measures
          ? [
            h('td', { class: 'num' }, measures.mean.overlapUnion.toFixed(3)),
            h('td', { class: 'num' }, measures.mean.overlapUnionLiteral.toFixed(3)),
            h('td', { class: 'num' }, measures.mean.cutLocalisationFrames.toFixed(2)),
            h('td', { class: 'num' }, `${measures.numberOfCuts} / ${measures.referenceNumberOfCuts}`),
          ]
          : [h('td', { class: 'num' }, '—'), h('td', { class: 'num' }, '—'), h('td', { class: 'num' }, '—'), h('td', { class: 'num' }, String(run.cuts.length))];
      rows.push(h('tr', { 'data-method': m }, h('th', { scope: 'row' }, METHOD_LABEL[m]), h('td', { class: 'strip-cell' }, strip), ...cells,
        h('td', { class: 'num muted' }, `${Math.round(run.elapsedMs)} ms`)));
    }
    this.refs.forEach((ref, r) => {
      const parts = cutsToIntervals(segmentsToCuts(referenceSegments(ref.intervals), n), n);
      const match = r === k ? parts.map((_, i) => i) : primary ? bestMatch(primaryParts, parts) : parts.map(() => -1);
      const strip = this.strip(ref.name, parts, n, (i) => match[i] ?? -1, (i) => labelAt(ref.intervals, parts[i]?.startFrame ?? 0));
      const nCuts = Math.max(0, parts.length - 1);
      const vs = this.agreement.get(`${k}/${r}`);
      const cells = r === k || !vs
        ? [h('td', { class: 'num muted' }, r === k ? '1.000' : '—'), h('td', { class: 'num muted' }, r === k ? '1.000' : '—'),
          h('td', { class: 'num muted' }, r === k ? '0.00' : '—'), h('td', { class: 'num' }, `${nCuts}`)]
        : [h('td', { class: 'num' }, vs.mean.overlapUnion.toFixed(3)), h('td', { class: 'num' }, vs.mean.overlapUnionLiteral.toFixed(3)),
          h('td', { class: 'num' }, vs.mean.cutLocalisationFrames.toFixed(2)), h('td', { class: 'num' }, `${vs.numberOfCuts} / ${vs.referenceNumberOfCuts}`)];
      rows.push(h('tr', { class: r === k ? 'reference scored-against' : 'reference', 'data-reference': ref.name },
        h('th', { scope: 'row' }, ref.name, r === k ? h('span', { class: 'muted' }, ' (scored against)') : ref.name === PAIRED_SET ? h('span', { class: 'muted' }, ' (file)') : null),
        h('td', { class: 'strip-cell' }, strip), ...cells, h('td', {})));
    });
    this.body.replaceChildren(...rows);
    this.renderLegend(primary, primaryParts);
    this.table.hidden = false;
    this.lastCursor = -1;
  }

  /** The colour key: one swatch per interval of the set scored against (its label), and grey for none. */
  private renderLegend(primary: ReferenceSet | undefined, parts: readonly Span[]): void {
    const item = (colour: string, text: string) => h('span', { class: 'key-item' }, h('span', { class: 'sw', style: `background: ${colour}`, 'aria-hidden': 'true' }), text);
    if (!primary) { this.legend.replaceChildren(h('span', { class: 'muted' }, 'Colours: no set to match against.')); return; }
    this.legend.replaceChildren(h('span', { class: 'muted' }, `Colours: the interval of “${primary.name}” matched best —`),
      ...parts.map((p, i) => item(matchColour(i), `${i + 1} ${labelAt(primary.intervals, p.startFrame)}`)), item(matchColour(-1), 'no match'));
  }

  /** One track: a button per interval, coloured by `colour(i)`, seeking to its start. */
  private strip(track: string, parts: readonly Span[], n: number, colour: (i: number) => number, describe: (i: number) => string): HTMLElement {
    const strip = h('div', { class: 'strip', role: 'group', 'aria-label': `${track}: ${parts.length} intervals` }, h('div', { class: 'cursor', 'aria-hidden': 'true' }));
    parts.forEach((p, i) => {
      const text = `${track}, interval ${i + 1}: frames ${p.startFrame + 1}–${p.endFrame}, ${describe(i)}`;
      const b = h('button', {
        type: 'button', class: 'interval', title: text, 'aria-label': text, 'data-start': p.startFrame, 'data-match': colour(i),
        style: `left: ${(100 * p.startFrame) / n}%; width: ${(100 * (p.endFrame - p.startFrame)) / n}%; background: ${matchColour(colour(i))}`,
      });
      b.addEventListener('click', () => {
        this.host.seek(p.startFrame);
        this.message.textContent = `Playhead at frame ${p.startFrame + 1} (${track}, interval ${i + 1}).`;
      });
      strip.append(b);
    });
    return strip;
  }

  /** Moves the playhead line of every track to the workbench's frame. */
  private drawCursor(): void {
    const f = this.host.frame();
    const n = this.analysis?.nFrames ?? 0;
    if (f === this.lastCursor || n === 0) return;
    this.lastCursor = f;
    this.table.style.setProperty('--cursor', `${(100 * (f + 0.5)) / n}%`);
  }
}
