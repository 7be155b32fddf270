// The import dialog for recordings other than GraspDB14 text (docs/formats.md, "Other
// recordings"): for a MATLAB file the variable, its times (a time variable or a rate), the
// cells and the column mapping; for a NinaPro session the split into repetitions and the
// calibration (gains and offsets, editable); for a CSV/TSV log with a header of its own which
// column is which sensor, the unit and the sign. It answers the core's import options, or
// null when the user cancels.
import {
  SENSOR_NAMES, type ColumnMap, type ImportOptions, type GloveCalibration, type RecordingInspection, type RecordingMapping, type RecordingUnits,
} from '../model/recording';
import { h } from './dom';

/** The sensor a header name means when it is a GraspDB14 name or `aN`, else −1. */
export function guessSensor(header: string): number {
  const byName = SENSOR_NAMES.findIndex((s) => s.toLowerCase() === header.trim().toLowerCase());
  if (byName >= 0) return byName;
  const m = /^a(\d{1,2})$/i.exec(header.trim());
  return m && Number(m[1]) < 23 ? Number(m[1]) : -1;
}

/** The mapping the rows of the dialog give (sensor −1 = not used); a message when a sensor is taken twice or none is. */
export function readMapping(rows: readonly { source: string; sensor: number; flip: boolean }[], units: RecordingUnits): RecordingMapping | string {
  const columns: ColumnMap[] = [];
  const seen = new Set<number>();
  for (const r of rows) {
    if (r.sensor < 0) continue;
    if (seen.has(r.sensor)) return `${SENSOR_NAMES[r.sensor]} is chosen for two columns`;
    seen.add(r.sensor);
    columns.push({ source: r.source, sensor: r.sensor, sign: r.flip ? -1 : 1 });
  }
  if (columns.length === 0) return 'choose the sensor of at least one column';
  return { units, columns };
}

interface MappingRow { source: string; label: string; select: HTMLSelectElement; flip: HTMLInputElement }

export class RecordingDialog {
  readonly root: HTMLDialogElement;
  private readonly title = h('h2', { id: 'rec-title' }, 'Import a recording');
  private readonly body = h('div', { class: 'rec-body' });
  private readonly message = h('p', { class: 'rec-message', role: 'alert' });
  private readonly ok = h('button', { type: 'button', class: 'primary' }, 'Import');
  private readonly cancel = h('button', { type: 'button' }, 'Cancel');
  private settle: ((o: ImportOptions | null) => void) | null = null;
  private read: () => ImportOptions | string = () => ({});

  constructor() {
    this.root = h('dialog', { class: 'recording', 'aria-labelledby': 'rec-title' },
      h('header', {}, this.title),
      this.body, this.message,
      h('div', { class: 'gen-buttons' }, this.ok, this.cancel));
    this.ok.addEventListener('click', () => {
      const o = this.read();
      if (typeof o === 'string') { this.message.textContent = o; return; }
      this.finish(o);
    });
    this.cancel.addEventListener('click', () => this.finish(null));
    this.root.addEventListener('cancel', (e) => { e.preventDefault(); this.finish(null); });
  }

  private finish(o: ImportOptions | null): void {
    const s = this.settle;
    this.settle = null;
    if (this.root.open) this.root.close();
    s?.(o);
  }

  /** Asks how to open `name`; `remembered` is the mapping last used for this CSV header. */
  ask(name: string, info: RecordingInspection, remembered: RecordingMapping | null = null, calibration: GloveCalibration | null = null): Promise<ImportOptions | null> {
    this.title.textContent = `Import ${name}`;
    this.message.textContent = '';
    if (info.kind === 'table') this.tableForm(info.header, info.time, remembered);
    else if (info.ninapro) this.ninaproForm(calibration);
    else this.matForm(info.variables);
    if (!this.root.open) this.root.showModal();
    return new Promise((resolve) => { this.settle = resolve; });
  }

  private mappingRows(sources: { source: string; label: string; sensor: number; flip: boolean }[]): { table: HTMLElement; rows: MappingRow[] } {
    const rows: MappingRow[] = sources.map((s) => {
      const select = h('select', { 'aria-label': `sensor of column ${s.label}` },
        h('option', { value: '-1' }, '— not used —'), ...SENSOR_NAMES.map((n, k) => h('option', { value: String(k) }, `${k} ${n}`)));
      select.value = String(s.sensor);
      const flip = h('input', { type: 'checkbox', 'aria-label': `flip the sign of column ${s.label}` });
      flip.checked = s.flip;
      return { source: s.source, label: s.label, select, flip };
    });
    const table = h('table', { class: 'rec-mapping' },
      h('thead', {}, h('tr', {}, h('th', {}, 'Column'), h('th', {}, 'Sensor'), h('th', {}, 'Flip sign'))),
      h('tbody', {}, ...rows.map((r) => h('tr', {}, h('td', {}, r.label), h('td', {}, r.select), h('td', {}, r.flip)))));
    return { table, rows };
  }

  private unitsSelect(value: RecordingUnits): HTMLSelectElement {
    const s = h('select', { id: 'rec-units' }, h('option', { value: 'radians' }, 'radians'), h('option', { value: 'degrees' }, 'degrees'),
      h('option', { value: 'counts' }, 'raw counts'));
    s.value = value;
    return s;
  }

  private tableForm(header: string[], time: string | null, remembered: RecordingMapping | null): void {
    const sources = header.filter((c) => c !== time).map((c) => {
      const r = remembered?.columns.find((m) => m.source === c);
      return { source: c, label: c, sensor: r ? r.sensor : guessSensor(c), flip: r ? r.sign < 0 : false };
    });
    const { table, rows } = this.mappingRows(sources);
    const units = this.unitsSelect(remembered?.units ?? 'degrees');
    const rate = h('input', { type: 'number', min: 1, step: 'any', id: 'rec-rate', placeholder: 'Hz' });
    this.body.replaceChildren(
      h('p', { class: 'hint' }, `Say which column is which GraspDB14 sensor (flexion is stored negative: flip the sign of a glove that reports it positive). ${time ? `Times come from ${time}.` : 'The file has no time column: give its rate.'} The mapping is remembered for this header.`),
      h('label', { for: 'rec-units' }, 'Unit ', units),
      time ? h('span') : h('label', { for: 'rec-rate' }, ' Rate (Hz) ', rate),
      table);
    this.read = () => {
      const m = readMapping(rows.map((r) => ({ source: r.source, sensor: Number(r.select.value), flip: r.flip.checked })), units.value as RecordingUnits);
      if (typeof m === 'string') return m;
      const hz = Number(rate.value);
      if (!time && !(hz > 0)) return 'give the rate in Hz (the file has no time column)';
      return { mapping: m, rate_hz: time ? null : hz };
    };
  }

  private ninaproForm(cal: GloveCalibration | null): void {
    const split = h('input', { type: 'checkbox', id: 'rec-split' });
    const pad = h('input', { type: 'number', min: 0, step: 0.1, value: 1, id: 'rec-pad' });
    const inputs: { gain: HTMLInputElement; offset: HTMLInputElement; k: number }[] = [];
    const rows = cal ? SENSOR_NAMES.map((n, k) => {
      if (cal.gain_rad_per_count[k] === 0) return null;
      const gain = h('input', { type: 'number', step: 'any', value: String(cal.gain_rad_per_count[k]), 'aria-label': `gain of ${n}` });
      const offset = h('input', { type: 'number', step: 'any', value: String(Number(cal.offset_rad[k]?.toFixed(5))), 'aria-label': `offset of ${n}` });
      inputs.push({ gain, offset, k });
      return h('tr', {}, h('td', {}, n), h('td', {}, gain), h('td', {}, offset));
    }).filter((r): r is HTMLTableRowElement => r !== null) : [];
    this.body.replaceChildren(
      h('p', { class: 'hint' }, 'A NinaPro session: CyberGlove II counts at 100 Hz with its movement labels (restimulus), which become the trial’s annotation (.rest / move-<name>-r<repetition>). Counts become angles as gain · count + offset: the default CyberGlove II gains, and offsets that put the median of the labelled rest frames at a GraspDB14 rest pose.'),
      h('label', { for: 'rec-split' }, split, ' one trial per repetition, with '), h('label', { for: 'rec-pad' }, pad, ' s of rest around it'),
      h('details', { class: 'rec-calibration' }, h('summary', {}, 'Calibration (rad per count, rad)'),
        h('table', { class: 'rec-mapping' }, h('thead', {}, h('tr', {}, h('th', {}, 'Sensor'), h('th', {}, 'Gain'), h('th', {}, 'Offset'))), h('tbody', {}, ...rows))));
    this.read = () => {
      const o: ImportOptions = { split_repetitions: split.checked, rest_pad_s: Number(pad.value) || 0 };
      if (cal) {
        const c: GloveCalibration = { ...cal, gain_rad_per_count: [...cal.gain_rad_per_count], offset_rad: [...cal.offset_rad] };
        for (const { gain, offset, k } of inputs) {
          const g = Number(gain.value), f = Number(offset.value);
          if (!Number.isFinite(g) || g === 0 || !Number.isFinite(f)) return `${SENSOR_NAMES[k]}: gain and offset must be numbers (gain not 0)`;
          c.gain_rad_per_count[k] = g;
          c.offset_rad[k] = f;
        }
        const changed = inputs.some(({ k }) => c.gain_rad_per_count[k] !== cal.gain_rad_per_count[k] || Math.abs((c.offset_rad[k] ?? 0) - (cal.offset_rad[k] ?? 0)) > 1e-5);
        if (changed) o.calibration = c;
      }
      return o;
    };
  }

  private matForm(variables: { name: string; describe: string; data: boolean; time: boolean; cells: number; columns: number }[]): void {
    const data = variables.filter((v) => v.data);
    const times = variables.filter((v) => v.time);
    const variable = h('select', { id: 'rec-variable' }, ...data.map((v) => h('option', { value: v.name }, `${v.name} (${v.describe})`)));
    const preferred = data.find((v) => v.columns === 23) ?? data.find((v) => v.columns >= 22) ?? data[0];
    if (preferred) variable.value = preferred.name;
    const time = h('select', { id: 'rec-time' }, h('option', { value: '' }, '— none: give the rate —'), h('option', { value: '*' }, 'guess (this file or its companion)'),
      ...times.map((v) => h('option', { value: v.name }, `${v.name} (${v.describe})`)));
    time.value = '*';
    const rate = h('input', { type: 'number', min: 1, step: 'any', id: 'rec-rate', placeholder: 'Hz' });
    const cell = h('select', { id: 'rec-cell' });
    const mapBox = h('div', { class: 'rec-columns' });
    let rows: MappingRow[] = [];
    let units = this.unitsSelect('radians');
    const refresh = () => {
      const v = data.find((d) => d.name === variable.value);
      cell.replaceChildren(h('option', { value: 'all' }, 'all cells, each a trial'), ...Array.from({ length: v?.cells ?? 0 }, (_, k) => h('option', { value: String(k) }, `cell ${k + 1}`)));
      cell.disabled = !v?.cells;
      if (v && v.columns !== 23) {
        const m = this.mappingRows(Array.from({ length: v.columns }, (_, k) => ({ source: String(k), label: `column ${k + 1}`, sensor: v.columns === 22 ? (k < 7 ? k : k + 1) : k < 23 ? k : -1, flip: false })));
        rows = m.rows;
        units = this.unitsSelect(v.columns === 22 ? 'counts' : 'radians');
        mapBox.replaceChildren(h('p', { class: 'hint' }, `${v.name} has ${v.columns} columns, not GraspDB14's 23: say which is which sensor.`), h('label', { for: 'rec-units' }, 'Unit ', units), m.table);
      } else {
        rows = [];
        mapBox.replaceChildren();
      }
    };
    variable.addEventListener('change', refresh);
    refresh();
    this.body.replaceChildren(
      h('p', { class: 'hint' }, data.length ? 'Pick the variable that holds the recording (n × 23 joint angles, GraspDB14 order, radians), its times and the cells to open.' : 'No variable of this file looks like a recording.'),
      h('p', {}, h('label', { for: 'rec-variable' }, 'Variable ', variable)),
      h('p', {}, h('label', { for: 'rec-time' }, 'Times ', time), ' ', h('label', { for: 'rec-rate' }, 'or rate (Hz) ', rate)),
      h('p', {}, h('label', { for: 'rec-cell' }, 'Cells ', cell)),
      mapBox);
    this.read = () => {
      if (!variable.value) return 'the file has no variable to import';
      const hz = Number(rate.value);
      if (time.value === '' && !(hz > 0)) return 'give the rate in Hz, or pick the time variable';
      let mapping: RecordingMapping | null = null;
      if (rows.length) {
        const m = readMapping(rows.map((r) => ({ source: r.source, sensor: Number(r.select.value), flip: r.flip.checked })), units.value as RecordingUnits);
        if (typeof m === 'string') return m;
        mapping = m;
      }
      return {
        layout: {
          variable: variable.value,
          time_variable: time.value && time.value !== '*' ? time.value : null,
          rate_hz: hz > 0 ? hz : null,
          cell: cell.value === 'all' || cell.disabled ? 'all' : { index: Number(cell.value) },
          mapping,
        },
      };
    };
  }
}
