// The method presets and parameter defaults of the core (`pipeline::presets`, the one source
// of truth): the typed document, its parsing with errors that name the field, and the one
// copy the main thread holds. The app asks the compute worker for them once at start-up and
// installs them before the Workbench is built (app/app.ts); everything that needs a preset
// value (the panel's defaults, a method's offsets and reprojection, the titles) reads it
// here, so the front end keeps no copy of the core's numbers. Pure; tested in
// web/src/model/presets.test.ts, and against the real core in web/src/wasm/presets-core.test.ts.

/** The format name of the document this parser reads (`presets::FORMAT`). */
export const PRESETS_FORMAT = 'handseg-method-presets/1';

/** One method's preset (`methods[k]` of the document): what `{"method": m}` segments with. */
export interface MethodPreset {
  /** The method's name (`pipeline::Method`), e.g. `paper`. */
  method: string;
  /** False for the baselines (no SSSM contours). */
  usesContours: boolean;
  /** Time-stacking offsets, frames (paper §4.1, §6.2). */
  offsets: number[];
  /** Reprojection test on/off (paper §4.3). */
  reprojection: boolean;
  /** R in mm; the search radius is r = R·√N (paper §4.2). */
  radiusConstMm: number;
  /** N = point dimension × number of offsets. */
  stackedDim: number;
  /** r for these offsets, mm. */
  searchRadiusMm: number;
  /** Ignoreband B, frames (paper §4.2). */
  ignorebandFrames: number;
  /** Reprojection threshold (paper §4.3). */
  reprojectionThreshold: number;
  /** Neighbour merge threshold, null when the preset has it off. */
  mergeNeighboursDensity: number | null;
  /** The contour choices after the preset (`pipeline::Resolved`; `segment` as the core's serde form). */
  resolved: { maxGap: number; monotone: string; segment: Readonly<Record<string, unknown>> };
  /** `pipeline::Params` with every preset field explicit (the core's serde form, sent back as is). */
  params: Readonly<Record<string, unknown>>;
  /** Gain of R adapted to the trial's still spread (`params.radius_adapt_gain`, docs/method.md §4); 0: R as given. */
  radiusAdaptGain: number;
}

/** What `pipeline::Params::default()` holds (the fields the panel shows); null: the method's preset decides. */
export interface PresetDefaults {
  method: string;
  radiusConstMm: number;
  ignorebandFrames: number;
  offsets: number[] | null;
  reprojection: boolean | null;
  reprojectionThreshold: number;
  wrist: string;
  search: string;
  /** The adapted R's floor and ceiling, multiples of R (null in documents without them). */
  radiusAdaptRange: [number, number] | null;
}

/** The document `method_presets_json()` returns (`handseg-method-presets/1`). */
export interface MethodPresets {
  format: typeof PRESETS_FORMAT;
  /** The method `{}` segments with. */
  defaultMethod: string;
  /** Values per frame's feature point (paper §4.1). */
  pointDim: number;
  /** Stacked dimensions the kd-tree search takes, ascending. */
  kdTreeDims: number[];
  /** The nominal sampling rate, Hz. */
  nominalRateHz: number;
  defaults: PresetDefaults;
  /** Every method, in the core's order (`Method::ALL`). */
  methods: MethodPreset[];
}

/** A document that is not a well-formed `handseg-method-presets/1`. */
export class PresetsError extends Error {
  constructor(message: string) {
    super(`method presets: ${message}`);
    this.name = 'PresetsError';
  }
}

type Obj = Record<string, unknown>;

function describe(v: unknown): string {
  if (v === undefined) return 'nothing';
  const s = JSON.stringify(v);
  return s.length > 40 ? `${s.slice(0, 40)}…` : s;
}

function object(v: unknown, where: string): Obj {
  if (typeof v !== 'object' || v === null || Array.isArray(v)) throw new PresetsError(`${where}: expected an object, got ${describe(v)}`);
  return v as Obj;
}

function num(o: Obj, key: string, where: string): number {
  const v = o[key];
  if (typeof v !== 'number' || !Number.isFinite(v)) throw new PresetsError(`${where}.${key}: expected a number, got ${describe(v)}`);
  return v;
}

function whole(o: Obj, key: string, where: string): number {
  const v = num(o, key, where);
  if (!Number.isInteger(v) || v < 0) throw new PresetsError(`${where}.${key}: expected a whole number ≥ 0, got ${describe(v)}`);
  return v;
}

function bool(o: Obj, key: string, where: string): boolean {
  const v = o[key];
  if (typeof v !== 'boolean') throw new PresetsError(`${where}.${key}: expected true or false, got ${describe(v)}`);
  return v;
}

function str(o: Obj, key: string, where: string): string {
  const v = o[key];
  if (typeof v !== 'string' || v === '') throw new PresetsError(`${where}.${key}: expected a name, got ${describe(v)}`);
  return v;
}

function ints(o: Obj, key: string, where: string): number[] {
  const v = o[key];
  if (!Array.isArray(v) || v.length === 0 || !v.every((x) => typeof x === 'number' && Number.isInteger(x))) {
    throw new PresetsError(`${where}.${key}: expected a non-empty list of whole numbers, got ${describe(v)}`);
  }
  return v as number[];
}

function nullable<T>(o: Obj, key: string, read: (o: Obj, key: string, where: string) => T, where: string): T | null {
  return o[key] === null || o[key] === undefined ? null : read(o, key, where);
}

function preset(v: unknown, pointDim: number, where: string): MethodPreset {
  const o = object(v, where);
  const resolved = object(o.resolved, `${where}.resolved`);
  const p: MethodPreset = {
    method: str(o, 'method', where),
    usesContours: bool(o, 'uses_contours', where),
    offsets: ints(o, 'offsets', where),
    reprojection: bool(o, 'reprojection', where),
    radiusConstMm: num(o, 'radius_const_mm', where),
    stackedDim: whole(o, 'stacked_dim', where),
    searchRadiusMm: num(o, 'search_radius_mm', where),
    ignorebandFrames: whole(o, 'ignoreband_frames', where),
    reprojectionThreshold: num(o, 'reprojection_threshold', where),
    mergeNeighboursDensity: nullable(o, 'merge_neighbours_density', num, where),
    resolved: {
      maxGap: whole(resolved, 'max_gap', `${where}.resolved`),
      monotone: str(resolved, 'monotone', `${where}.resolved`),
      segment: object(resolved.segment, `${where}.resolved.segment`),
    },
    params: object(o.params, `${where}.params`),
    radiusAdaptGain: 0,
  };
  const gain = p.params.radius_adapt_gain;
  if (gain !== undefined && gain !== null) {
    if (typeof gain !== 'number' || !(gain >= 0)) throw new PresetsError(`${where}.params.radius_adapt_gain: expected a number ≥ 0, got ${describe(gain)}`);
    p.radiusAdaptGain = gain;
  }
  if (p.stackedDim !== pointDim * p.offsets.length) {
    throw new PresetsError(`${where}.stacked_dim: ${p.stackedDim} is not point_dim ${pointDim} × ${p.offsets.length} offsets`);
  }
  return p;
}

/** Parses and checks the core's `method_presets_json()` text; throws a {@link PresetsError} naming the field. */
export function parseMethodPresets(text: string): MethodPresets {
  let raw: unknown;
  try {
    raw = JSON.parse(text);
  } catch (e) {
    throw new PresetsError(`not JSON (${e instanceof Error ? e.message : String(e)})`);
  }
  const o = object(raw, 'document');
  if (o.format !== PRESETS_FORMAT) throw new PresetsError(`format ${describe(o.format)} is not ${PRESETS_FORMAT} (the core and the front end are of different builds)`);
  const pointDim = whole(o, 'point_dim', 'document');
  const d = object(o.defaults, 'defaults');
  const methodsRaw = o.methods;
  if (!Array.isArray(methodsRaw) || methodsRaw.length === 0) throw new PresetsError(`methods: expected a non-empty list, got ${describe(methodsRaw)}`);
  const methods = methodsRaw.map((m, k) => preset(m, pointDim, `methods[${k}]`));
  const doc: MethodPresets = {
    format: PRESETS_FORMAT,
    defaultMethod: str(o, 'default_method', 'document'),
    pointDim,
    kdTreeDims: ints(o, 'kd_tree_dims', 'document'),
    nominalRateHz: num(o, 'nominal_rate_hz', 'document'),
    defaults: {
      method: str(d, 'method', 'defaults'),
      radiusConstMm: num(d, 'radius_const_mm', 'defaults'),
      ignorebandFrames: whole(d, 'ignoreband_frames', 'defaults'),
      offsets: nullable(d, 'offsets', ints, 'defaults'),
      reprojection: nullable(d, 'reprojection', bool, 'defaults'),
      reprojectionThreshold: num(d, 'reprojection_threshold', 'defaults'),
      wrist: str(d, 'wrist', 'defaults'),
      search: str(d, 'search', 'defaults'),
      radiusAdaptRange: d.radius_adapt_min === undefined ? null : [num(d, 'radius_adapt_min', 'defaults'), num(d, 'radius_adapt_max', 'defaults')],
    },
    methods,
  };
  const names = methods.map((m) => m.method);
  const twice = names.find((n, k) => names.indexOf(n) !== k);
  if (twice) throw new PresetsError(`methods: “${twice}” appears twice`);
  for (const [field, name] of [['default_method', doc.defaultMethod], ['defaults.method', doc.defaults.method]] as const) {
    if (!names.includes(name)) throw new PresetsError(`${field}: “${name}” is none of the methods (${names.join(', ')})`);
  }
  return doc;
}

function deepFreeze<T>(v: T): T {
  if (typeof v === 'object' && v !== null && !Object.isFrozen(v)) {
    Object.freeze(v);
    for (const x of Object.values(v)) deepFreeze(x);
  }
  return v;
}

/** The presets installed at start-up (null before). */
let installed: MethodPresets | null = null;

/** Installs the core's presets (the app at start-up, a test in its setup); they are frozen. */
export function installPresets(p: MethodPresets): void {
  installed = deepFreeze(p);
}

/** The installed presets; throws when read before the core sent them. */
export function presets(): MethodPresets {
  if (!installed) {
    throw new Error('the method presets were read before the core sent them: the app installs them at start-up (App.create → installPresets), a test must install them first');
  }
  return installed;
}

/** The preset of `method`; throws for a method the core does not have. */
export function methodPreset(method: string): MethodPreset {
  const p = presets().methods.find((m) => m.method === method);
  if (!p) throw new Error(`the core has no preset for the method “${method}” (it has ${presets().methods.map((m) => m.method).join(', ')})`);
  return p;
}
