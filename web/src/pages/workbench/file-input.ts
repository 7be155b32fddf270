// How trials come into the library: "Add trials…" (a file picker), dropping files on the
// page, "Reload demo" and "Generate…" (the core's synthetic database). Every way ends in
// `addFiles`: GraspDB14 trials and their `_annot.txt` go through `ingest` (parsed by the
// worker's readers, docs/formats.md), annotation set files (JSON, CSV, .eaf,
// `<trial>@<set>_annot.txt`) to the annotation editor, recordings (.mat, a CSV/TSV log) through
// the recording dialog to the core's importer. Reader errors go to the error list.
import { isSetFile } from '../../model/annotation-io';
import type { SynthPlanConfig } from '../../model/synth';
import type { LibraryStore } from '../../store/db';
import { companionOf, isRecordingFile, mappingKey, type ImportOptions, type RecordingMapping } from '../../model/recording';
import { ingest, ingestConverted, toReaderError, type IngestResult, type Readers, type TextFile } from '../../store/ingest';
import { h } from '../../view/dom';
import { GenerateDialog } from '../../view/generate-dialog';
import { RecordingDialog } from '../../view/recording-dialog';
import type { ErrorList, Notices, StatusLine } from '../../view/messages';
import type { ComputeClient } from '../../worker/client';
import { demoFiles } from './demo';

/** Files larger than this are refused before reading (the core's reader limit is 64 MiB). */
export const MAX_FILE_BYTES = 64 * 1024 * 1024;

/** MATLAB files larger than this are refused before reading (the core's MAT limit). */
export const MAX_MAT_BYTES = 256 * 1024 * 1024;

/** Trials generated per worker request (the page stays live and Stop takes effect between them). */
const GENERATE_CHUNK = 10;

/** What adding files needs from the workbench. */
export interface FileInputDeps {
  store: LibraryStore;
  client: ComputeClient;
  errors: ErrorList;
  notices: Notices;
  /** The status line in the header (reading progress, what a batch added). */
  status: StatusLine;
  /** Hands annotation set files to the annotation editor. */
  importSets(files: TextFile[]): Promise<void>;
  /** Tells the other tabs that trials were stored. */
  trialsChanged(): void;
  /** Re-reads the library list. */
  refresh(): Promise<void>;
  selectedId(): string | null;
  select(id: string): Promise<void>;
}

export class FileInput {
  /** The header's buttons (and the picker's hidden input), in their order. */
  readonly controls: HTMLElement[];
  /** The generator's dialog and the drop overlay (appended to the page). */
  readonly overlays: HTMLElement[];
  private readonly generator: GenerateDialog;
  private readonly recordingDialog = new RecordingDialog();

  constructor(private readonly deps: FileInputDeps) {
    this.generator = new GenerateDialog({ generate: (c, progress, stopped) => this.generate(c, progress, stopped) });
    const input = h('input', { type: 'file', multiple: true, accept: '.txt,text/plain,.json,.csv,.eaf,.mat,.tsv', class: 'visually-hidden', 'aria-label': 'GraspDB14 files to add', tabindex: -1 });
    input.addEventListener('change', () => {
      const files = [...(input.files ?? [])];
      input.value = '';
      void this.addFiles(files);
    });
    const addButton = h('button', { type: 'button', class: 'primary' }, 'Add trials…');
    addButton.addEventListener('click', () => input.click());
    const demoButton = h('button', { type: 'button' }, 'Reload demo');
    demoButton.addEventListener('click', () => void this.loadDemo(true));
    const generateButton = h('button', { type: 'button' }, 'Generate…');
    generateButton.addEventListener('click', () => this.generator.open());
    const dropOverlay = h('div', { class: 'drop-overlay', hidden: true }, h('p', {}, 'Drop GraspDB14 trials, _annot.txt, annotation files (.json, .csv, .eaf) or recordings (.mat, .csv, .tsv) to add them'));
    this.controls = [addButton, input, demoButton, generateButton];
    this.overlays = [this.generator.root, this.recordingDialog.root, dropOverlay];
    this.installDrop(dropOverlay);
  }

  /**
   * Reads and adds files (picked, dropped or demo). With `open`, the first trial the batch
   * stored is opened; a replaced open trial is always reopened. Answers the trials stored;
   * `quiet` leaves the status line to the caller (the generator counts its own batches).
   */
  async addFiles(files: readonly (File | TextFile)[], open = true, quiet = false): Promise<number> {
    const { errors, status } = this.deps;
    if (files.length === 0) return 0;
    const all: TextFile[] = [];
    const recordings: File[] = [];
    const tooBig: string[] = [];
    for (const f of files) {
      if (f instanceof File) {
        const lower = f.name.toLowerCase();
        const limit = lower.endsWith('.mat') ? MAX_MAT_BYTES : MAX_FILE_BYTES;
        if (f.size > limit) tooBig.push(f.name);
        else if (isRecordingFile(f.name, lower.endsWith('.csv') ? await f.slice(0, 4096).text() : '')) recordings.push(f);
        else all.push({ name: f.name, text: await f.text() });
      } else all.push(f);
    }
    errors.add(tooBig.map((file) => ({ file, line: null, message: `larger than ${(file.toLowerCase().endsWith('.mat') ? MAX_MAT_BYTES : MAX_FILE_BYTES) >> 20} MiB; not read` })));
    const imported = recordings.length ? await this.addRecordings(recordings, open) : 0;
    const texts = all.filter((f) => !isSetFile(f.name));
    const setFiles = all.filter((f) => isSetFile(f.name));
    if (setFiles.length) await this.deps.importSets(setFiles);
    if (texts.length === 0) return imported;
    if (!quiet) status.say(`reading ${texts.length} file${texts.length === 1 ? '' : 's'}…`, 0);
    const result = await ingest(texts, this.deps.store, this.readers(), (done, total) => {
      if (!quiet) status.say(`reading ${done} of ${total}…`, 0);
    });
    errors.add(result.errors);
    if (result.stored.length) this.deps.trialsChanged();
    await this.deps.refresh();
    const n = result.stored.length, a = result.annotated.length, bad = result.errors.length;
    if (!quiet) status.say(`added ${n} trial${n === 1 ? '' : 's'}${a ? `, ${a} annotation${a === 1 ? '' : 's'}` : ''}${bad ? `, ${bad} not read` : ''}`);
    const selected = this.deps.selectedId();
    const reopen = selected && result.stored.includes(selected) ? selected : null;
    const target = reopen ?? (open || !selected ? result.stored[0] ?? null : null);
    if (target) await this.deps.select(target);
    return imported + n;
  }

  /**
   * Imports MATLAB and CSV/TSV recordings: asks how to open each (the recording dialog; a
   * CSV header the core reads by itself needs no question, a mapping is remembered per
   * header), converts them in the worker and stores their trials with their own labels.
   */
  private async addRecordings(files: readonly File[], open: boolean): Promise<number> {
    const { client, store, errors, status } = this.deps;
    const names = files.map((f) => f.name);
    const companions = new Map<string, File>();
    for (const f of files) {
      const c = companionOf(f.name, names);
      const cf = c ? files.find((x) => x.name === c) : undefined;
      if (cf) companions.set(f.name, cf);
    }
    const asked = new Map<string, ImportOptions>();
    const total: IngestResult = { stored: [], annotated: [], errors: [] };
    for (const f of files) {
      try {
        status.say(`reading ${f.name}…`, 0);
        const bytes = new Uint8Array(await f.arrayBuffer());
        const info = await client.request('inspectRecording', { name: f.name, bytes });
        if (info.kind === 'mat' && !info.ninapro && !info.variables.some((v) => v.data) && [...companions.values()].some((c) => c.name === f.name)) continue; // a file of times only, read with its data file
        let options: ImportOptions | null = {};
        if (info.kind === 'table' && !info.automatic) {
          options = asked.get(info.signature) ?? await this.recordingDialog.ask(f.name, info, (await store.setting<RecordingMapping>(mappingKey(info.signature))) ?? null);
          if (options?.mapping) {
            asked.set(info.signature, options);
            await store.setSetting(mappingKey(info.signature), options.mapping);
          }
        } else if (info.kind === 'mat') {
          options = await this.recordingDialog.ask(f.name, info, null, info.calibration);
        }
        if (!options) {
          errors.add([{ file: f.name, line: null, message: 'not imported (the import was cancelled)' }]);
          continue;
        }
        const cf = companions.get(f.name);
        const companion = cf && cf.size <= MAX_MAT_BYTES ? { name: cf.name, bytes: new Uint8Array(await cf.arrayBuffer()) } : null;
        status.say(`importing ${f.name}…`, 0);
        const rec = await client.request('importRecording', { name: f.name, bytes, companion, options });
        const converted = rec.trials.map((t) => ({
          name: t.name, text: t.trialText, format: t.formatLabel,
          annotation: t.annotationText ? { name: `${t.name.replace(/\.(mat|csv|tsv)$/i, '')}_annot.txt`, text: t.annotationText } : null,
        }));
        const r = await ingestConverted(converted, store, this.readers(), (done, n) => status.say(`storing ${done} of ${n} trials of ${f.name}…`, 0));
        total.stored.push(...r.stored);
        total.annotated.push(...r.annotated);
        total.errors.push(...r.errors);
      } catch (e) {
        total.errors.push(toReaderError(f.name, e));
      }
    }
    errors.add(total.errors);
    if (total.stored.length) this.deps.trialsChanged();
    await this.deps.refresh();
    const n = total.stored.length;
    status.say(`imported ${n} trial${n === 1 ? '' : 's'}${total.errors.length ? `, ${total.errors.length} not read` : ''}`);
    const first = total.stored[0];
    if (first && (open || !this.deps.selectedId())) await this.deps.select(first);
    return n;
  }

  /** Adds the demo trials (`data/demo/`); `explicit`: the user asked (opens the first, says when there are none). */
  async loadDemo(explicit: boolean): Promise<void> {
    const files = await demoFiles();
    if (files.length === 0) {
      if (explicit) this.deps.notices.notify('No demo trials in this build (data/demo/ is empty).', { tone: 'warn' });
      return;
    }
    await this.addFiles(files, explicit);
    await this.deps.store.setSetting('demoSeeded', true);
  }

  /** The worker's readers, for ingest. */
  private readers(): Readers {
    const { client } = this.deps;
    return {
      summarizeTrial: (name, text) => client.request('summarizeTrial', { name, text }),
      parseAnnotation: (name, text, nFrames) => client.request('parseAnnotation', { name, text, nFrames }),
    };
  }

  /**
   * Generates a synthetic database into the library in chunks (so the page stays live and
   * Stop takes effect between chunks); answers how many trials were added.
   */
  private async generate(config: SynthPlanConfig, progress: (done: number, total: number) => void, stopped: () => boolean): Promise<number> {
    let total = Infinity;
    let added = 0;
    const status = this.deps.status;
    for (let start = 0; start < total && !stopped(); start += GENERATE_CHUNK) {
      const r = await this.deps.client.request('generateTrials', { plan: config, start, count: GENERATE_CHUNK });
      total = r.total;
      added += await this.addFiles(r.files, false, true);
      progress(Math.min(start + GENERATE_CHUNK, total), total);
      status.say(`generating: added ${added} of ${total} trials…`, 0);
    }
    status.say(`${stopped() && added < total ? 'generation stopped: ' : ''}added ${added} generated trial${added === 1 ? '' : 's'}`);
    return added;
  }

  /** Files dragged over the window show the overlay; dropped ones are added. */
  private installDrop(overlay: HTMLElement): void {
    let depth = 0;
    const hasFiles = (e: DragEvent) => e.dataTransfer?.types.includes('Files') ?? false;
    window.addEventListener('dragenter', (e) => { if (hasFiles(e)) { depth++; overlay.hidden = false; } });
    window.addEventListener('dragleave', (e) => { if (hasFiles(e) && --depth <= 0) { depth = 0; overlay.hidden = true; } });
    window.addEventListener('dragover', (e) => {
      if (!hasFiles(e)) return;
      e.preventDefault();
      if (e.dataTransfer) e.dataTransfer.dropEffect = 'copy';
    });
    window.addEventListener('drop', (e) => {
      e.preventDefault();
      depth = 0;
      overlay.hidden = true;
      void this.addFiles([...(e.dataTransfer?.files ?? [])]);
    });
  }
}
