// The clustering page (paper §5, §6.3): choose trials (by person as the paper's
// sets, by set-up and object, or the library's text filter; the core chooses the sets, on a
// pool worker), the similarity criterion and its parameters; run on a pool of workers (one
// WASM core each) with progress and Cancel;
// then Fig. 7's classes × clusters matrix of a set (coloured by agreement; a cell lists its
// trials, each opens in the workbench), Table 3's measures per set and mean/total, and the
// segment clusters as colours on the workbench's timeline and SSSM squares.
import {
  cellTrials, chosenSets, coreSetChoice, DEFAULT_CHOICE, matchSegment, matrixView, segmentClusterColour, segmentColouring, setCandidates,
  type ChosenSet, type ClassKey, type ColouredSegments, type TrialChoice,
} from '../model/cluster-view';
import { colours, onPaletteChange } from '../model/palette';
import { coreParamsJson } from '../model/seg-params';
import type { Setup } from '../model/trial';
import type { TrialEntry } from '../model/library';
import type { ClusterSummary, SegmentSource, SetScores } from '../model/cluster';
import { ClusterError, ClusterPool, defaultWorkers, type ClusterRun, type ClusterRunSet } from '../worker/cluster-pool';
import type { Page, PageHost } from './page';
import { restartNotice } from '../worker/client';
import { h } from '../view/dom';

/** Table 3's rows: label, field, digits (null: a count). */
const MEASURE_ROWS: readonly [string, keyof SetScores, number | null][] = [
  ['# clusters', 'clusters', null], ['# classes', 'classes', null], ['purity', 'purity', 3], ['# trials', 'trials', null],
  ['found', 'found', null], ['correct', 'correct', null], ['incorrect', 'incorrect', null], ['unidentified', 'unidentified', null],
  ['precision', 'precision', 3], ['recall', 'recall', 3], ['F1', 'f1', 3], ['ARI', 'ari', 3], ['NMI', 'nmi', 3],
];

/** The numeric parameters of the form: id, label, default, lower bound, upper bound, integer. */
const NUMBERS: readonly { key: string; label: string; value: number; min: number; max: number; int: boolean; title: string }[] = [
  { key: 'coverage_threshold', label: 'Coverage', value: 0.66, min: 0, max: 1, int: false, title: 'least populated fraction of a block (area), or least covered fraction of both segments by the path (paper: 0.66)' },
  { key: 'radius_const_mm', label: 'Radius R (mm)', value: 4.25, min: 0.01, max: 100, int: false, title: 'radius constant of the cross-trial neighbours, r = R·√N' },
  { key: 'min_path_nodes', label: 'Min path nodes', value: 5, min: 0, max: 10000, int: true, title: 'a valid warping path has at least this many nodes' },
  { key: 'outside_cost_r', label: 'Outside cost (r)', value: 1, min: 0, max: 100, int: false, title: 'cost of a frame outside the path’s extent, in units of r' },
  { key: 'lcs_threshold', label: 'LCS threshold', value: 0.75, min: 0, max: 1, int: false, title: 'least weighted LCS (LCS / min length) that joins two trials' },
  { key: 'min_common_ids', label: 'Min common ids', value: 2, min: 0, max: 1000, int: true, title: 'least LCS length that joins two trials' },
];

export class ClusterPage implements Page {
  readonly id = 'cluster';
  readonly label = 'Clustering';
  readonly root: HTMLElement;
  private readonly pool = new ClusterPool();
  private readonly text: HTMLInputElement;
  private readonly setup: HTMLSelectElement;
  private readonly subject: HTMLSelectElement;
  private readonly object: HTMLSelectElement;
  private readonly excerpt: HTMLInputElement;
  private readonly listed: HTMLInputElement;
  private readonly grouping: HTMLSelectElement;
  private readonly criterion: HTMLSelectElement;
  private readonly classKey: HTMLSelectElement;
  private readonly source: HTMLSelectElement;
  private readonly workers: HTMLInputElement;
  private readonly numbers = new Map<string, HTMLInputElement>();
  private readonly chosenLine: HTMLElement;
  private readonly runButton: HTMLButtonElement;
  private readonly cancelButton: HTMLButtonElement;
  private readonly progress: HTMLProgressElement;
  private readonly status: HTMLElement;
  private readonly results: HTMLElement;
  private readonly setSelect: HTMLSelectElement;
  private readonly matrixBox: HTMLElement;
  private readonly measuresBox: HTMLElement;
  private readonly cellBox: HTMLElement;
  private run: ClusterRun | null = null;
  private colours: Map<string, ColouredSegments> | null = null;
  private running = false;
  /** Number of the latest run: progress of an earlier one (its last tasks finish after a failure) is ignored. */
  private runSeq = 0;
  /** Cancel was pressed during this run (also while the trials were still being read). */
  private cancelled = false;
  /** True while the page is shown (the chosen sets are asked for then). */
  private visible = false;
  /** The last set selection asked of the core: its input, its answer and whether that has arrived. */
  private chosen: { key: string; sets: Promise<{ sets: ChosenSet[]; left: number }>; settled: boolean } | null = null;
  /** Number of the latest update of the chosen line (an older answer is not shown). */
  private chosenSeq = 0;

  constructor(private readonly host: PageHost) {
    onPaletteChange(() => this.showSet());
    const field = (label: string, control: HTMLElement, title = '') =>
      h('label', { class: 'field', title: title || null }, h('span', { class: 'name' }, label), control);
    const select = (name: string, options: [string, string][]) =>
      h('select', { name }, ...options.map(([v, l]) => h('option', { value: v }, l)));
    this.text = h('input', { type: 'search', name: 'text', placeholder: 'e.g. su01 crate', autocomplete: 'off' });
    this.setup = select('setup', [['controlled', 'controlled transport'], ['all', 'all set-ups'], ['uncontrolled', 'uncontrolled'], ['single-action', 'single action']]);
    this.subject = select('subject', [['', 'all people']]);
    this.object = select('object', [['', 'all objects']]);
    this.excerpt = h('input', { type: 'checkbox', name: 'excerpt' });
    this.listed = h('input', { type: 'checkbox', name: 'listed' });
    this.grouping = select('grouping', [['person', 'one set per person (paper)'], ['one', 'one set of all chosen']]);
    this.criterion = select('criterion', [['path', 'path coverage'], ['area', 'segment area coverage']]);
    this.classKey = select('class', [['object', 'object (paper)'], ['grasp', 'grasp']]);
    this.source = select('segments', [['computed', 'computed (panel parameters)'], ['reference', 'reference annotation']]);
    this.workers = h('input', { type: 'number', name: 'workers', min: 1, max: 16, step: 1, value: defaultWorkers(), inputmode: 'numeric' });
    for (const n of NUMBERS) {
      this.numbers.set(n.key, h('input', { type: 'number', name: n.key, min: n.min, max: n.max, step: n.int ? 1 : 'any', value: n.value, inputmode: 'decimal' }));
    }
    this.chosenLine = h('p', { class: 'cluster-chosen', 'aria-live': 'polite' });
    for (const el of [this.text, this.setup, this.subject, this.object, this.excerpt, this.listed, this.grouping, this.classKey]) {
      el.addEventListener('input', () => this.updateChosen());
      el.addEventListener('change', () => this.updateChosen());
    }
    this.runButton = h('button', { type: 'submit', class: 'primary' }, 'Cluster');
    this.cancelButton = h('button', { type: 'button', disabled: true }, 'Cancel');
    this.cancelButton.addEventListener('click', () => {
      this.cancelled = true;
      if (this.chosen && !this.chosen.settled) this.chosen = null; // its worker is stopped too: ask again
      this.pool.cancel();
    });
    this.progress = h('progress', { max: 1, value: 0, 'aria-label': 'Clustering progress' });
    this.status = h('p', { class: 'cluster-status', role: 'status' }, 'Choose trials and press Cluster.');
    const form = h('form', { class: 'cluster-form', 'aria-label': 'Clustering' },
      h('fieldset', {}, h('legend', {}, 'Trials'),
        field('Filter', this.text, 'the library’s text filter: every word must occur'), field('Set-up', this.setup),
        field('Person', this.subject), field('Object', this.object),
        h('label', { class: 'field check', title: 'per person and object only the trials of the smallest grasp id (the paper’s excerpt)' }, this.excerpt, h('span', {}, 'one grasp per object')),
        h('label', { class: 'field check', title: 'only the trials the library list shows (its filter)' }, this.listed, h('span', {}, 'library filter')),
        field('Sets', this.grouping), this.chosenLine),
      h('fieldset', {}, h('legend', {}, 'Similarity'),
        field('Criterion', this.criterion), field('Class', this.classKey), field('Segments', this.source),
        ...NUMBERS.map((n) => field(n.label, this.numbers.get(n.key) as HTMLInputElement, n.title)),
        field('Workers', this.workers, 'dedicated workers, each with its own WASM core')),
      h('div', { class: 'cluster-run' }, this.runButton, this.cancelButton, this.progress, this.status));
    form.addEventListener('submit', (e) => {
      e.preventDefault();
      void this.start();
    });
    this.setSelect = h('select', { name: 'set', 'aria-label': 'Set shown in the matrix' });
    this.setSelect.addEventListener('change', () => this.showSet());
    this.matrixBox = h('div', { class: 'cluster-matrix-box' });
    this.measuresBox = h('div', { class: 'cluster-measures-wrap' });
    this.cellBox = h('div', { class: 'cluster-cell', 'aria-live': 'polite' });
    this.results = h('div', { class: 'cluster-results', hidden: true },
      h('div', { class: 'cluster-matrix-col' }, h('h2', {}, 'Classes × clusters (Fig. 7)'), h('label', { class: 'field' }, h('span', { class: 'name' }, 'Set'), this.setSelect), this.matrixBox, this.cellBox),
      h('div', { class: 'cluster-measures-col' }, h('h2', {}, 'Measures (Table 3)'), this.measuresBox));
    this.root = h('section', { class: 'cluster-page', 'aria-label': 'Clustering' }, form, this.results);
    host.onLibraryChange(() => { if (this.visible) this.updateChoices(); });
  }

  shown(): void {
    this.visible = true;
    this.updateChoices();
  }

  hidden(): void {
    this.visible = false;
  }

  /** The person and object lists from the library. */
  private updateChoices(): void {
    const subjects = new Set<number>(), objects = new Map<number, string>();
    for (const e of this.host.entries()) {
      const m = e.summary.meta;
      if (m.subject !== null) subjects.add(m.subject);
      if (m.objectId !== null) objects.set(m.objectId, m.objectName ?? `object ${m.objectId}`);
    }
    const refill = (sel: HTMLSelectElement, all: string, items: [number, string][]) => {
      const keep = sel.value;
      sel.replaceChildren(h('option', { value: '' }, all), ...items.map(([v, l]) => h('option', { value: String(v) }, l)));
      sel.value = items.some(([v]) => String(v) === keep) ? keep : '';
    };
    refill(this.subject, 'all people', [...subjects].sort((a, b) => a - b).map((s) => [s, `person ${String(s).padStart(2, '0')}`]));
    refill(this.object, 'all objects', [...objects].sort(([a], [b]) => a - b).map(([id, name]) => [id, `${id} ${name}`]));
    this.updateChosen();
  }

  /** The library, or what its list shows when *library filter* is on. */
  private poolEntries(): readonly TrialEntry[] {
    return this.listed.checked ? this.host.filteredEntries() : this.host.entries();
  }

  private choice(): TrialChoice {
    const num = (v: string) => (v === '' ? null : Number(v));
    return {
      ...DEFAULT_CHOICE, text: this.text.value, setup: this.setup.value as Setup | 'all', subject: num(this.subject.value),
      object: num(this.object.value), excerpt: this.excerpt.checked, grouping: this.grouping.value === 'one' ? 'one' : 'person',
      classKey: this.classKey.value as ClassKey,
    };
  }

  /**
   * The sets of `choice` over the library (paper §6.3), chosen by the core on a pool worker;
   * the last answer is kept, so asking again for the same trials and choice costs nothing.
   */
  private chooseSets(choice: TrialChoice): Promise<{ sets: ChosenSet[]; left: number }> {
    const ids = setCandidates(this.poolEntries(), choice);
    const core = coreSetChoice(choice);
    const key = JSON.stringify([ids, core]);
    if (this.chosen?.key !== key) {
      const entry = { key, sets: this.pool.chooseSets(ids, core).then((r) => ({ sets: chosenSets(ids, r), left: r.left })), settled: false };
      entry.sets.then(() => { entry.settled = true; }, () => { if (this.chosen === entry) this.chosen = null; }); // a failure is asked again
      this.chosen = entry;
    }
    return this.chosen.sets;
  }

  private updateChosen(): void {
    const seq = ++this.chosenSeq;
    this.chooseSets(this.choice()).then(({ sets, left }) => {
      if (seq !== this.chosenSeq) return;
      const n = sets.reduce((k, s) => k + s.ids.length, 0);
      this.chosenLine.textContent = `${n} trials in ${sets.length} set${sets.length === 1 ? '' : 's'}` +
        (left ? ` (${left} without a person or class left out)` : '');
      if (!this.running) this.runButton.disabled = n < 2;
    }, (e: unknown) => {
      if (seq !== this.chosenSeq || (e instanceof ClusterError && e.cancelled)) return; // a cancelled run asks again when it ends
      this.chosenLine.textContent = `The sets could not be chosen: ${e instanceof Error ? e.message : String(e)}`;
    });
  }

  /** The clustering parameters as `cluster::ClusterParams` JSON, or the first problem. */
  private paramsJson(): { json: string } | { error: string } {
    const out: Record<string, string | number> = { criterion: this.criterion.value };
    for (const n of NUMBERS) {
      const input = this.numbers.get(n.key) as HTMLInputElement;
      const v = Number(input.value);
      if (input.value.trim() === '' || !Number.isFinite(v) || v < n.min || v > n.max || (n.int && !Number.isInteger(v))) {
        input.setAttribute('aria-invalid', 'true');
        return { error: `${n.label}: ${input.value || 'empty'} is not ${n.int ? 'a whole number' : 'a number'} in [${n.min}, ${n.max}]` };
      }
      input.removeAttribute('aria-invalid');
      out[n.key] = v;
    }
    return { json: JSON.stringify(out) };
  }

  private async start(): Promise<void> {
    if (this.running) return;
    const params = this.paramsJson();
    if ('error' in params) {
      this.status.textContent = params.error;
      return;
    }
    const choice = this.choice();
    const workers = Math.max(1, Math.min(16, Math.floor(Number(this.workers.value)) || defaultWorkers()));
    this.running = true;
    const seq = ++this.runSeq;
    this.cancelled = false;
    this.runButton.disabled = true;
    this.cancelButton.disabled = false;
    this.progress.value = 0;
    this.status.textContent = 'reading trials…';
    let sets: ChosenSet[] = [];
    try {
      sets = (await this.chooseSets(choice)).sets;
      const specSets = [];
      for (const s of sets) {
        const trials = [];
        for (const id of s.ids) {
          const src = await this.host.store.source(id);
          if (src) trials.push({ name: id, text: src.trialText, annotation: src.annotation });
        }
        specSets.push({ key: s.key, label: s.label, trials, classes: s.classes });
      }
      if (this.cancelled) throw new ClusterError({ file: 'clustering', line: null, message: 'cancelled' }, true);
      const seg = this.host.segParams();
      const run = await this.pool.run({
        sets: specSets, segParamsJson: coreParamsJson(seg), offsets: seg.offsets,
        source: this.source.value as SegmentSource, paramsJson: params.json,
      }, workers, (stage, done, total) => {
        if (seq !== this.runSeq || !this.running) return;
        const share = { segmenting: [0, 0.1], clustering: [0.1, 0.97], merging: [0.97, 1] }[stage];
        this.progress.value = (share[0] ?? 0) + ((share[1] ?? 1) - (share[0] ?? 0)) * (total > 0 ? done / total : 1);
        this.status.textContent = stage === 'clustering'
          ? `clustering: ${done.toLocaleString('en-US')} of ${total.toLocaleString('en-US')} segment pairs`
          : `${stage}: ${done} of ${total} ${stage === 'segmenting' ? 'trials' : 'sets'}`;
      });
      this.progress.value = 1;
      this.status.textContent = `${run.sets.reduce((n, s) => n + s.names.length, 0)} trials in ${run.sets.length} sets clustered in ` +
        `${(run.timing.totalMs / 1000).toFixed(2)} s on ${run.workers} worker${run.workers === 1 ? '' : 's'} ` +
        `(segmenting ${(run.timing.prepareMs / 1000).toFixed(2)} s, pairs ${(run.timing.clusterMs / 1000).toFixed(2)} s)`;
      this.show(run);
    } catch (e) {
      this.progress.value = 0;
      this.status.textContent = e instanceof ClusterError && e.cancelled ? 'cancelled' : `failed: ${e instanceof Error ? e.message : String(e)}`;
      if (e instanceof ClusterError && e.crashed) {
        const n = sets.reduce((k, s) => k + s.ids.length, 0);
        this.host.notify(restartNotice('clustering worker', e.error.message, [`clustering ${n} trials in ${sets.length} set${sets.length === 1 ? '' : 's'}`]), 'warn');
      }
    } finally {
      this.running = false;
      this.cancelButton.disabled = true;
      this.updateChosen();
    }
  }

  private show(run: ClusterRun): void {
    this.run = run;
    this.colours = segmentColouring(run.sets);
    const colours = this.colours;
    this.host.setSegmentColour((trialId, seg) => {
      const c = colours.get(trialId);
      const m = c ? matchSegment(c.segments, seg) : null;
      return m ? segmentClusterColour(m.cluster, m.size) : null;
    }, (trialId) => {
      const segs = colours.get(trialId)?.segments ?? [];
      const clusters = new Map<number, number>();
      for (const s of segs) if (s.size >= 2) clusters.set(s.cluster, s.size);
      const items = [...clusters].sort((a, b) => a[0] - b[0]).slice(0, 8)
        .map(([id, size]) => ({ colour: segmentClusterColour(id, size), label: `cluster ${id + 1} (${size} segments)` }));
      items.push({ colour: segmentClusterColour(0, 1), label: 'similar to no other segment' });
      return { text: segs.length ? 'Segment colours: their segment cluster (Clustering page):' : 'Segment colours: this trial was not clustered (grey).', items };
    });
    this.setSelect.replaceChildren(...run.sets.map((s, i) => h('option', { value: String(i) }, `${s.label} (${s.names.length} trials)`)));
    this.results.hidden = false;
    this.renderMeasures(run.sets, run.summary);
    this.showSet();
  }

  private className(cls: number): string {
    const key = this.classKey.value;
    for (const e of this.host.entries()) {
      const m = e.summary.meta;
      if (key === 'object' && m.objectId === cls) return `${cls} ${m.objectName ?? ''}`.trim();
      if (key === 'grasp' && m.graspId === cls) return `${cls} ${m.graspName ?? ''}`.trim();
    }
    return String(cls);
  }

  private showSet(): void {
    const set = this.run?.sets[Number(this.setSelect.value) || 0];
    this.cellBox.replaceChildren();
    if (!set) return;
    const v = matrixView(set.result.matrix);
    const head = h('tr', {}, h('th', { scope: 'col' }, 'class \\ cluster'),
      ...v.columns.map((c, k) => h('th', { scope: 'col', title: c.alone ? 'trials alone in their cluster (unidentified)' : `cluster of ${c.trials} trials` },
        c.alone ? 'alone' : String(k + 1))));
    const rows = v.classes.map((cls, r) => h('tr', {},
      h('th', { scope: 'row' }, this.className(cls)),
      ...v.columns.map((col, k) => {
        const cell = v.cells[r * v.columns.length + k];
        if (!cell || cell.count === 0) return h('td', {});
        const b = h('button', {
          type: 'button', class: 'cell', style: cell.colour ? `background:${cell.colour.fill}; color:${cell.colour.text}` : '',
          'aria-label': `${cell.count}/${cell.classTrials} trials of ${this.className(cls)} ${col.alone ? 'alone' : `in cluster ${k + 1}`}`,
        }, `${cell.count}/${cell.classTrials}`);
        b.addEventListener('click', () => this.showCell(set, cls, col.clusters, col.alone ? 'alone' : `cluster ${k + 1}`));
        return h('td', {}, b);
      })));
    const s = set.result.scores;
    // The matrix scrolls inside its own box, its class column and cluster row sticky; the
    // caption stays above it, in view however far the matrix is scrolled.
    this.matrixBox.replaceChildren(
      h('p', { class: 'cluster-matrix-caption', id: 'cluster-matrix-caption' },
        `${set.label}: ${s.clusters} clusters, ${s.classes} classes, ${s.unidentified} unidentified; ` +
          `${set.result.n_segment_clusters} segment clusters, ${set.result.n_edges.toLocaleString('en-US')} edges`),
      h('div', { class: 'cluster-matrix-wrap', tabindex: 0, role: 'region', 'aria-labelledby': 'cluster-matrix-caption' },
        h('table', { class: 'cluster-matrix', 'aria-labelledby': 'cluster-matrix-caption' }, h('thead', {}, head), h('tbody', {}, ...rows))),
      h('p', { class: 'cluster-legend' }, `Cells: trials of the class in the cluster / trials of the class; ${colours().agreementLegend} ` +
        '(agreement n² / (class · cluster)).'));
  }

  private showCell(set: ClusterRunSet, cls: number, clusters: number[], what: string): void {
    const trials = cellTrials(set.result, set.classes, cls, clusters);
    const list = h('ul', {}, ...trials.map((t) => {
      const name = set.names[t] ?? '';
      const b = h('button', { type: 'button', class: 'link open-trial' }, name);
      b.addEventListener('click', () => void this.host.open(name, true));
      const seq = (set.result.sequences[t] ?? []).join(' ');
      return h('li', {}, b, h('span', { class: 'seq', title: 'collapsed sequence of segment-cluster ids' }, ` ${seq}`));
    }));
    this.cellBox.replaceChildren(h('h3', {}, `${this.className(cls)} in ${what}: ${trials.length} trial${trials.length === 1 ? '' : 's'}`), list);
    list.querySelector('button')?.focus();
  }

  private renderMeasures(sets: readonly ClusterRunSet[], summary: ClusterSummary): void {
    const fmt = (v: number, digits: number | null) => (digits === null ? (Number.isInteger(v) ? String(v) : v.toFixed(1)) : v.toFixed(digits));
    this.measuresBox.replaceChildren(h('table', { class: 'cluster-measures' },
      h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'measure'), ...sets.map((s) => h('th', { scope: 'col' }, s.label)), h('th', { scope: 'col' }, 'mean/total'))),
      h('tbody', {}, ...MEASURE_ROWS.map(([label, key, digits]) => h('tr', {},
        h('th', { scope: 'row' }, label),
        ...sets.map((s) => h('td', {}, fmt(s.result.scores[key], digits))),
        h('td', { class: 'summary' }, fmt(summary[key], digits)))))));
  }
}
