// Calibration of the live glove (docs/gloves.md): per-sensor gain and offset
// (angle = gain·raw + offset, rad, flexion negative as in GraspDB14), the two-pose wizard
// (flat hand on the table, then a fist; one second of raw values each), import of a
// two-point table (`sensor,raw_a,angle_a_rad,raw_b,angle_b_rad`), saved per glove and person.
// The numbers come from and go to the core's `Calibration` JSON; this view only edits them.
import { SENSOR_NAMES, type GloveCalibration as CalibrationJson } from '../model/recording';
import { h } from './dom';

/** What the panel asks its owner to do. */
export interface CalibrationActions {
  /** Captures one pose: resolves with the mean raw counts (23, NaN where not measured) of the next second. */
  capturePose(pose: 'flat' | 'fist'): Promise<Float64Array>;
  /** The two-pose fit of `json` from both poses: the new calibration JSON and warnings. */
  fit(json: string, flat: Float64Array, fist: Float64Array): Promise<{ json: string; warnings: string[] }>;
  /** Applies a two-point table to `json`. */
  table(json: string, name: string, csv: string): Promise<string>;
  /** Saves `json` for the current glove and person. */
  save(json: string): Promise<void>;
  /** Resets to the protocol's default calibration. */
  reset(): Promise<void>;
  /** The calibration in use changed (edit, fit, import). */
  changed(json: string): void;
}

export class CalibrationPanel {
  readonly root: HTMLElement;
  private cal: CalibrationJson | null = null;
  private measured = new Set<number>();
  private readonly body: HTMLTableSectionElement;
  private readonly message: HTMLElement;
  private readonly title: HTMLElement;
  private flat: Float64Array | null = null;
  private fist: Float64Array | null = null;
  private readonly flatButton: HTMLButtonElement;
  private readonly fistButton: HTMLButtonElement;
  private readonly fitButton: HTMLButtonElement;
  private readonly fileInput: HTMLInputElement;
  private capturing = false;
  private canCapture = false;

  constructor(private readonly actions: CalibrationActions) {
    this.title = h('p', { class: 'cal-title' }, 'No calibration loaded.');
    this.message = h('p', { class: 'cal-message', role: 'status', 'aria-live': 'polite' });
    this.flatButton = h('button', { type: 'button', title: 'Lay the hand flat on the table, fingers together, then press: one second is averaged' }, '1. Flat hand');
    this.fistButton = h('button', { type: 'button', title: 'Make a tight fist, then press: one second is averaged' }, '2. Fist');
    this.fitButton = h('button', { type: 'button', class: 'primary' }, '3. Fit');
    this.flatButton.addEventListener('click', () => void this.capture('flat'));
    this.fistButton.addEventListener('click', () => void this.capture('fist'));
    this.fitButton.addEventListener('click', () => void this.runFit());
    this.fileInput = h('input', { type: 'file', accept: '.csv,.txt,text/csv,text/plain', class: 'visually-hidden', 'aria-label': 'Two-point calibration table', tabindex: -1 });
    this.fileInput.addEventListener('change', () => void this.importTable());
    const importButton = h('button', { type: 'button' }, 'Import two-point table…');
    importButton.addEventListener('click', () => this.fileInput.click());
    const save = h('button', { type: 'button' }, 'Save for this glove and person');
    save.addEventListener('click', () => void this.guard(async () => {
      if (!this.cal) return;
      await this.actions.save(JSON.stringify(this.cal));
      this.say(`saved for glove “${this.cal.glove}”, person “${this.cal.person}”`);
    }));
    const reset = h('button', { type: 'button' }, 'Defaults');
    reset.addEventListener('click', () => void this.guard(async () => { await this.actions.reset(); this.say('default calibration of the protocol'); }));
    this.body = h('tbody');
    const table = h('table', { class: 'cal-table' },
      h('caption', { class: 'visually-hidden' }, 'Gain and offset per sensor'),
      h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'sensor'), h('th', { scope: 'col' }, 'gain (rad/count)'), h('th', { scope: 'col' }, 'offset (rad)'))),
      this.body);
    this.root = h('details', { class: 'calibration' },
      h('summary', {}, 'Calibration'),
      this.title,
      h('div', { class: 'cal-wizard', role: 'group', 'aria-label': 'Two-pose calibration' }, this.flatButton, this.fistButton, this.fitButton),
      h('div', { class: 'cal-tools' }, importButton, this.fileInput, save, reset),
      this.message,
      h('div', { class: 'cal-scroll' }, table));
    this.updateButtons();
  }

  /** Shows calibration `json` (the core's format); `measured`: the columns the device measures. */
  set(json: string, measured: readonly number[]): void {
    this.cal = JSON.parse(json) as CalibrationJson;
    this.measured = new Set(measured);
    this.title.textContent = `Glove “${this.cal.glove || '—'}”, person “${this.cal.person || '—'}”: angle = gain · raw + offset (rad, flexion negative)`;
    this.render();
  }

  /** Whether a pose can be captured (a stream is running). */
  setCanCapture(on: boolean): void {
    this.canCapture = on;
    this.updateButtons();
  }

  private updateButtons(): void {
    this.flatButton.disabled = !this.canCapture || this.capturing;
    this.fistButton.disabled = !this.canCapture || this.capturing;
    this.fitButton.disabled = !this.flat || !this.fist || this.capturing;
  }

  private render(): void {
    const cal = this.cal;
    if (!cal) return;
    const rows: HTMLTableRowElement[] = [];
    SENSOR_NAMES.forEach((name, c) => {
      const on = this.measured.has(c);
      const input = (value: number, field: 'gain_rad_per_count' | 'offset_rad') => {
        const el = h('input', { type: 'number', step: 'any', value: String(value), disabled: !on, 'aria-label': `${name} ${field === 'gain_rad_per_count' ? 'gain' : 'offset'}` });
        el.addEventListener('change', () => {
          const v = Number(el.value);
          if (!Number.isFinite(v) || (field === 'gain_rad_per_count' && v === 0)) { el.value = String(cal[field][c]); this.say(`${name}: not a usable number`); return; }
          cal[field][c] = v;
          this.actions.changed(JSON.stringify(cal));
        });
        return el;
      };
      rows.push(h('tr', { class: on ? '' : 'not-measured' }, h('th', { scope: 'row' }, name),
        h('td', {}, input(cal.gain_rad_per_count[c] ?? 0, 'gain_rad_per_count')), h('td', {}, input(cal.offset_rad[c] ?? 0, 'offset_rad'))));
    });
    this.body.replaceChildren(...rows);
  }

  private say(text: string): void {
    this.message.textContent = text;
  }

  private async guard(run: () => Promise<void>): Promise<void> {
    try { await run(); } catch (e) { this.say(e instanceof Error ? e.message : String(e)); }
  }

  private async capture(pose: 'flat' | 'fist'): Promise<void> {
    this.capturing = true;
    this.updateButtons();
    this.say(pose === 'flat' ? 'hold the hand flat on the table…' : 'hold the fist…');
    await this.guard(async () => {
      const means = await this.actions.capturePose(pose);
      if (pose === 'flat') this.flat = means; else this.fist = means;
      this.say(`${pose === 'flat' ? 'flat hand' : 'fist'} captured${this.flat && this.fist ? '; press Fit' : ''}`);
    });
    this.capturing = false;
    this.updateButtons();
  }

  private async runFit(): Promise<void> {
    if (!this.cal || !this.flat || !this.fist) return;
    await this.guard(async () => {
      const r = await this.actions.fit(JSON.stringify(this.cal), this.flat as Float64Array, this.fist as Float64Array);
      this.set(r.json, [...this.measured]);
      this.actions.changed(r.json);
      this.say(r.warnings.length ? `fitted, with warnings: ${r.warnings.join('; ')}` : 'fitted from the two poses (not saved yet)');
    });
  }

  private async importTable(): Promise<void> {
    const file = this.fileInput.files?.[0];
    this.fileInput.value = '';
    if (!file || !this.cal) return;
    const text = await file.text();
    await this.guard(async () => {
      const json = await this.actions.table(JSON.stringify(this.cal), file.name, text);
      this.set(json, [...this.measured]);
      this.actions.changed(json);
      this.say(`table ${file.name} applied (not saved yet)`);
    });
  }
}
