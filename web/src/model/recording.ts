// Recordings other than GraspDB14 text (docs/formats.md, "Other recordings"): MATLAB files
// and CSV/TSV logs. The core reads them (glove::import); this holds the types that cross from
// the worker, which dropped files are recordings, and the import options the dialogs build.

/** One trial of an imported recording, converted by the core to GraspDB14 text. */
export interface ImportedTrial {
  name: string;
  /** `ninapro`, `mat`, `csv`, `tsv`. */
  format: string;
  /** How the library shows it: `NinaPro MAT`, `MAT`, `CSV`, `TSV`. */
  formatLabel: string;
  /** What in the file it is (variable, cell, columns). */
  detail: string;
  nFrames: number;
  rateHz: number;
  clockRestarts: number;
  /** The trial as GraspDB14 text (what the library stores). */
  trialText: string;
  /** The file's own labels as a GraspDB14 annotation (NinaPro), or null. */
  annotationText: string | null;
}

/** A CyberGlove calibration as the core writes it (glove::calibration::Calibration). */
export interface GloveCalibration {
  glove: string;
  person: string;
  protocol: unknown;
  gain_rad_per_count: number[];
  offset_rad: number[];
  estimate_dip: boolean;
  derive_index_abduction: boolean;
  missing_rad: number[];
}

/** What the core made of a recording file. */
export interface ImportedRecording {
  trials: ImportedTrial[];
  /** The calibration raw counts went through (NinaPro), or null. */
  calibration: GloveCalibration | null;
}

/** One column of a mapping: source column (header name or 0-based number) → GraspDB14 sensor 0…22, sign ±1. */
export interface ColumnMap {
  source: string;
  sensor: number;
  sign: 1 | -1;
}

export type RecordingUnits = 'radians' | 'degrees' | 'counts';

/** Which column is which sensor (io::recording::Mapping). */
export interface RecordingMapping {
  units: RecordingUnits;
  columns: ColumnMap[];
}

/** The core's import options (glove::import::ImportOptions); every field optional. */
export interface ImportOptions {
  layout?: { variable?: string | null; time_variable?: string | null; rate_hz?: number | null; cell?: 'all' | { index: number }; mapping?: RecordingMapping | null };
  mapping?: RecordingMapping | null;
  rate_hz?: number | null;
  split_repetitions?: boolean;
  rest_pad_s?: number;
  calibration?: GloveCalibration | null;
}

/** A MATLAB variable as the picker lists it. */
export interface MatVariable {
  name: string;
  describe: string;
  data: boolean;
  time: boolean;
  cells: number;
  columns: number;
}

/** What the core tells of a recording before opening it. */
export type RecordingInspection =
  | { kind: 'mat'; ninapro: boolean; variables: MatVariable[]; calibration: GloveCalibration | null }
  | { kind: 'table'; header: string[]; signature: string; automatic: boolean; tsv: boolean; time: string | null };

/** The 23 GraspDB14 sensor names in column order. */
export const SENSOR_NAMES: readonly string[] = [
  'T-TMCJ', 'T-MCPJ', 'T-IPJ', 'TI-AA', 'I-MCPJ', 'I-PIPJ', 'I-DIPJ', 'I-AA', 'M-MCPJ', 'M-PIPJ',
  'M-DIPJ', 'MI-AA', 'R-MCPJ', 'R-PIPJ', 'R-DIPJ', 'RM-AA', 'L-MCPJ', 'L-PIPJ', 'L-DIPJ',
  'LR-AA', 'P-Arch', 'W-FE', 'W-AA',
];

/** True when a dropped file is a recording to import: `.mat`, `.tsv`, or a `.csv` that is not a handseg annotation CSV. */
export function isRecordingFile(name: string, head: string): boolean {
  const lower = name.toLowerCase();
  if (lower.endsWith('.mat') || lower.endsWith('.tsv')) return true;
  if (!lower.endsWith('.csv')) return false;
  return !isAnnotationCsv(head);
}

/** True when CSV text is a handseg segments CSV (annotations), not a recording. */
export function isAnnotationCsv(head: string): boolean {
  if (head.startsWith('# handseg-annotations')) return true;
  const first = head.split('\n').find((l) => l.trim() !== '' && !l.trimStart().startsWith('#')) ?? '';
  return /(^|,)\s*"?trial_id"?\s*,/.test(first) && first.includes('start_frame');
}

/** The MAT file in `names` that may hold the times of `name` (the same name but for its first `_` word: `X_raw.mat` ↔ `t_raw.mat`), or null. */
export function companionOf(name: string, names: readonly string[]): string | null {
  const rest = (n: string) => { const i = n.indexOf('_'); return i < 0 ? null : n.slice(i + 1).toLowerCase(); };
  const r = rest(name);
  if (r === null || !name.toLowerCase().endsWith('.mat')) return null;
  return names.find((n) => n !== name && n.toLowerCase().endsWith('.mat') && rest(n) === r) ?? null;
}

/** The settings key a mapping is remembered under, per header. */
export function mappingKey(signature: string): string {
  return `recordingMapping:${signature}`;
}
