// File names of live recordings, following the database's naming (docs/formats.md; the core's
// reader, `parse_file_name`): `<obj>_<feix>_ex03-rad-<trial>-grasp-su<NN>.txt` (controlled),
// `<obj>_ex01-rad-<trial>-grasp-su<NN>.txt` (uncontrolled),
// `<obj>_<o|i|s|f>_<l|r>_ex02-rad-<trial>-grasp-su<NN>.txt` (single action),
// `00_calib-rad-su<NN>.txt` (calibration; a second one gets `-<trial>` before `.txt`).

/** The metadata a recording is started with. */
export interface RecordingMeta {
  setup: 'controlled' | 'uncontrolled' | 'single-action' | 'calibration';
  /** Subject (person) number, 1…99. */
  subject: number;
  /** Object id (GraspDB14 object list), 0…99. */
  objectId: number;
  /** Feix grasp id (controlled set-up), 1…33. */
  graspId: number;
  /** Single-action letter: open, interaction, close, close tightly (ex02). */
  action: 'o' | 'i' | 's' | 'f';
  hand: 'l' | 'r';
}

const pad = (n: number, w: number): string => String(Math.max(0, Math.floor(n))).padStart(w, '0');

/** The file name of trial number `trial` with `meta`. */
export function recordingName(meta: RecordingMeta, trial: number): string {
  const su = `su${pad(meta.subject, 2)}`, t = pad(trial, 3), o = pad(meta.objectId, 2);
  switch (meta.setup) {
    case 'controlled': return `${o}_${pad(meta.graspId, 2)}_ex03-rad-${t}-grasp-${su}.txt`;
    case 'uncontrolled': return `${o}_ex01-rad-${t}-grasp-${su}.txt`;
    case 'single-action': return `${o}_${meta.action}_${meta.hand}_ex02-rad-${t}-grasp-${su}.txt`;
    case 'calibration': return trial <= 1 ? `00_calib-rad-${su}.txt` : `00_calib-rad-${su}-${t}.txt`;
  }
}

/** The next free name for `meta`: trial numbers from 1 up, skipping names in `taken`. */
export function nextRecordingName(meta: RecordingMeta, taken: ReadonlySet<string>): string {
  for (let t = 1; t < 1000; t++) {
    const name = recordingName(meta, t);
    if (!taken.has(name)) return name;
  }
  return recordingName(meta, Date.now() % 1000);
}

/**
 * `name`, or when it is taken the same name with the next free trial number (the 3-digit
 * field `-rad-NNN`; a calibration stream gets `-NNN` before `.txt`).
 */
export function freeName(name: string, taken: ReadonlySet<string>): string {
  if (!taken.has(name)) return name;
  const m = /^(.*-rad-)(\d{3})(-.*)$/.exec(name);
  for (let t = 2; t < 1000; t++) {
    const next = m ? `${m[1]}${String(t).padStart(3, '0')}${m[3]}` : name.replace(/(-\d{3})?\.txt$/, `-${String(t).padStart(3, '0')}.txt`);
    if (!taken.has(next)) return next;
  }
  return name.replace(/\.txt$/, `-${Date.now()}.txt`);
}
