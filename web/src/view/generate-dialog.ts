// The "Generate database" dialog: people, set-ups and seed of a
// synthetic GraspDB14 database, a progress bar while the app generates it, and Stop.
import type { SynthPlanConfig } from '../model/synth';
import { h, trapFocus } from './dom';

/** What the dialog asks of the app. */
export interface GenerateActions {
  /** Generates `config`; calls `progress(done, total)`; stops early when `stopped()`. */
  generate(config: SynthPlanConfig, progress: (done: number, total: number) => void, stopped: () => boolean): Promise<number>;
}

/** Reads and checks the form's values; a message names what is wrong. */
export function readConfig(subjects: string, setup: string, seed: string): SynthPlanConfig | string {
  const n = Number(subjects);
  if (!Number.isInteger(n) || n < 1 || n > 10) return `people: ${subjects || '(empty)'} is not a whole number from 1 to 10`;
  if (setup !== 'controlled' && setup !== 'uncontrolled' && setup !== 'both') return `set-up: unknown '${setup}'`;
  const s = Number(seed);
  if (!Number.isSafeInteger(s) || s < 0) return `seed: ${seed || '(empty)'} is not a whole number ≥ 0`;
  return { subjects: n, setup, seed: s };
}

/** Trials per person and set-up (paper §3: 25 grasps × 5; 15 objects × 5). */
export function plannedTrials(c: SynthPlanConfig): number {
  const perPerson = c.setup === 'controlled' ? 125 : c.setup === 'uncontrolled' ? 75 : 200;
  return perPerson * c.subjects;
}

export class GenerateDialog {
  readonly root: HTMLDialogElement;
  private readonly subjects = h('input', { type: 'number', min: 1, max: 10, step: 1, value: 2, id: 'gen-subjects' });
  private readonly setup = h('select', { id: 'gen-setup' },
    h('option', { value: 'both' }, 'both'), h('option', { value: 'controlled' }, 'controlled transport'),
    h('option', { value: 'uncontrolled' }, 'uncontrolled transport'));
  private readonly seed = h('input', { type: 'number', min: 0, step: 1, value: 1, id: 'gen-seed' });
  private readonly progress = h('progress', { max: 1, value: 0, 'aria-label': 'generation progress' });
  private readonly message = h('p', { class: 'gen-message', 'aria-live': 'polite' });
  private readonly start = h('button', { type: 'button', class: 'primary' }, 'Generate');
  private readonly stop = h('button', { type: 'button', disabled: true }, 'Stop');
  private running = false;
  private stopRequested = false;

  constructor(private readonly actions: GenerateActions) {
    const close = h('button', { type: 'button', class: 'icon', 'aria-label': 'Close' }, '✕');
    close.addEventListener('click', () => this.root.close());
    const field = (label: string, input: HTMLElement, id: string) => h('label', { for: id }, label, input);
    this.root = h('dialog', { class: 'generate', 'aria-labelledby': 'gen-title' },
      h('header', {}, h('h2', { id: 'gen-title' }, 'Generate a synthetic database'), close),
      h('p', { class: 'hint' }, 'GraspDB14 trials with reference annotations, made by the core’s generator (the paper’s protocol: 25 grasp types × 5 repetitions in controlled transport, 15 objects × 5 in uncontrolled). The same settings give the same files as handseg generate.'),
      h('div', { class: 'gen-fields' }, field('People (1–10)', this.subjects, 'gen-subjects'),
        field('Set-up', this.setup, 'gen-setup'), field('Seed', this.seed, 'gen-seed')),
      this.progress, this.message,
      h('div', { class: 'gen-buttons' }, this.start, this.stop));
    this.start.addEventListener('click', () => void this.run());
    this.stop.addEventListener('click', () => { this.stopRequested = true; });
    for (const el of [this.subjects, this.setup]) el.addEventListener('input', () => this.describe());
    // Esc closes it from any control, also while it generates (the header's status line follows the run).
    trapFocus(this.root);
  }

  open(): void {
    if (!this.root.open) this.root.showModal();
    this.describe();
  }

  private describe(): void {
    if (this.running) return;
    const c = readConfig(this.subjects.value, this.setup.value, this.seed.value);
    this.message.textContent = typeof c === 'string' ? c : `${plannedTrials(c)} trials will be added to the library.`;
  }

  private async run(): Promise<void> {
    const c = readConfig(this.subjects.value, this.setup.value, this.seed.value);
    if (typeof c === 'string') { this.message.textContent = c; return; }
    this.running = true;
    this.stopRequested = false;
    this.start.disabled = true;
    this.stop.disabled = false;
    this.progress.value = 0;
    const t0 = performance.now();
    try {
      const n = await this.actions.generate(c, (done, total) => {
        this.progress.max = total;
        this.progress.value = done;
        this.message.textContent = `generated ${done} of ${total} trials…`;
      }, () => this.stopRequested);
      const s = ((performance.now() - t0) / 1000).toFixed(1);
      this.message.textContent = `${this.stopRequested ? 'stopped: ' : ''}added ${n} trials in ${s} s.`;
    } catch (e) {
      this.message.textContent = `generation failed: ${e instanceof Error ? e.message : String(e)}`;
    } finally {
      this.running = false;
      this.start.disabled = false;
      this.stop.disabled = true;
    }
  }
}
