//! Reading files: text within the size limit, a trial, and the one loader of "a trial plus
//! the annotation beside it" (`<stem>_annot.txt` in the same folder, docs/formats.md) that
//! every subcommand reading annotated trials goes through; for MATLAB and CSV/TSV
//! recordings ([`read_trials`]) the trials of the file with their own labels.
use handseg::glove::calibration::Calibration;
use handseg::glove::import::{import_recording_with, is_companion, source_format, ImportOptions};
use handseg::io::graspdb14::{annotation_file_name, parse_annotation, parse_trial, write_annotation, Annotation, ParseError, Trial, MAX_TEXT_BYTES};
use handseg::io::mat::{looks_like_mat, MAX_MAT_BYTES};
use handseg::io::recording::mat_layout::CellPick;
use handseg::io::recording::{Mapping, SourceFormat, Units};
use std::path::Path;

/// Reads a file as text within the size limit, as a [`ParseError`] on failure.
pub fn read_text(path: &str) -> Result<String, ParseError> {
    let fail = |message: String| ParseError { file: path.to_string(), line: None, message };
    let len = std::fs::metadata(path).map_err(|e| fail(format!("cannot read: {e}")))?.len();
    if len > MAX_TEXT_BYTES as u64 {
        return Err(fail(format!("file is {len} bytes; the limit is {MAX_TEXT_BYTES} bytes (64 MiB)")));
    }
    std::fs::read_to_string(path).map_err(|e| fail(format!("cannot read: {e}")))
}

/// The file name of `path` without its folder (a trial's name carries its metadata).
pub fn file_name(path: &str) -> String {
    Path::new(path).file_name().map_or(path.to_string(), |n| n.to_string_lossy().into_owned())
}

/// Reads and parses the trial file `path`, named `name` (its file name, or the path as
/// given where the output names trials by their path).
pub fn read_trial_as(path: &str, name: &str) -> Result<Trial, ParseError> {
    read_text(path).and_then(|text| parse_trial(name, &text))
}

/// Reads and parses the trial file `path`, named by its file name.
pub fn read_trial(path: &str) -> Result<Trial, ParseError> {
    read_trial_as(path, &file_name(path))
}

/// The annotation read beside a trial: its path, its text and what it says.
pub struct Sidecar {
    /// Path of the `_annot.txt` file.
    pub path: String,
    /// Its text (the generated database's carries the generator's truth in comments).
    pub text: String,
    /// The intervals, checked against the trial's frame count.
    pub annotation: Annotation,
}

/// Path of the annotation beside the trial file `trial_path`.
pub fn annotation_path(trial_path: &str) -> String {
    annotation_file_name(trial_path)
}

/// True when the trial file `trial_path` has an annotation beside it.
pub fn has_annotation(trial_path: &str) -> bool {
    Path::new(&annotation_path(trial_path)).is_file()
}

/// Reads the annotation beside the trial file `trial_path` of `trial`: `None` when there is
/// none; an error names the annotation file, the line and the problem.
pub fn read_annotation(trial_path: &str, trial: &Trial) -> Result<Option<Sidecar>, ParseError> {
    if !has_annotation(trial_path) {
        return Ok(None);
    }
    require_annotation(trial_path, trial).map(Some)
}

/// Reads the annotation beside the trial file `trial_path` of `trial`, which must exist.
pub fn require_annotation(trial_path: &str, trial: &Trial) -> Result<Sidecar, ParseError> {
    let path = annotation_path(trial_path);
    let text = read_text(&path).map_err(|e| ParseError { message: format!("{} (annotation of {trial_path})", e.message), ..e })?;
    let annotation = parse_annotation(&path, &text, Some(trial.n_frames()))?;
    Ok(Sidecar { path, text, annotation })
}

/// The import options (`--variable`, `--time-variable`, `--rate`, `--cell`, `--map`,
/// `--units`, `--split-repetitions`, `--rest-pad`, `--calibration`) for MATLAB and CSV/TSV
/// recordings (docs/cli.md, "Other recordings").
pub const IMPORT_HELP: &str = "  recordings other than GraspDB14 text (info, segment, evaluate; docs/formats.md):
      FILE.mat (MAT v5; NinaPro sessions, matrices or cells of them), FILE.csv / FILE.tsv (a header row)
      --variable NAME  --time-variable NAME  --rate HZ       the data and time variables, or a fixed rate
      --time-file FILE.mat                                  the times are in another file (default: the file of the same
                                                            name but its first word beside it, X_raw.mat → t_raw.mat)
      --cell all|K|R,C                                      one trial per cell (default), or one cell (1-based)
      --map COL=SENSOR,COL=-SENSOR…  --units rad|deg|counts  which column is which GraspDB14 sensor (a '-' flips the sign)
      --split-repetitions  --rest-pad S                     NinaPro: one trial per repetition with S s of rest (default 1)
      --calibration FILE.json                               the gains and offsets for raw counts (see info --json)";

/// Options that take a value, of [`import_options`].
const IMPORT_VALUE_OPTIONS: [&str; 9] = ["--variable", "--time-variable", "--time-file", "--rate", "--cell", "--map", "--units", "--rest-pad", "--calibration"];

/// The import options of the command line.
#[derive(Clone, Default)]
pub struct ImportArgs {
    /// What the core's importer takes.
    pub options: ImportOptions,
    /// `--time-file` MAT files with the times (else the companions beside the file).
    pub time_files: Vec<String>,
}

/// Takes the import options out of `args`: (the options, the other arguments).
pub fn import_options(args: &[String]) -> Result<(ImportArgs, Vec<String>), String> {
    let mut o = ImportOptions::default();
    let mut rest = Vec::new();
    let mut map: Option<String> = None;
    let mut units = Units::Radians;
    let mut cell: Option<String> = None;
    let mut time_files = Vec::new();
    let mut k = 0;
    while k < args.len() {
        let arg = &args[k];
        let (name, inline) = match arg.split_once('=') {
            Some((n, v)) if n.starts_with("--") => (n, Some(v.to_string())),
            _ => (arg.as_str(), None),
        };
        if name == "--split-repetitions" {
            o.split_repetitions = true;
            k += 1;
            continue;
        }
        if !IMPORT_VALUE_OPTIONS.contains(&name) {
            rest.push(arg.clone());
            k += 1;
            continue;
        }
        let value = match inline {
            Some(v) => v,
            None => {
                k += 1;
                args.get(k).cloned().ok_or_else(|| format!("{name} needs a value"))?
            }
        };
        let number = |v: &str| v.parse::<f64>().ok().filter(|x| x.is_finite() && *x >= 0.0).ok_or_else(|| format!("{name}: '{v}' is not a number ≥ 0"));
        match name {
            "--variable" => o.layout.variable = Some(value),
            "--time-variable" => o.layout.time_variable = Some(value),
            "--time-file" => time_files.push(value),
            "--rate" => o.rate_hz = Some(number(&value)?),
            "--cell" => cell = Some(value),
            "--map" => map = Some(value),
            "--units" => units = Units::parse(&value).ok_or_else(|| format!("--units: '{value}' is not rad, deg or counts"))?,
            "--rest-pad" => o.rest_pad_s = number(&value)?,
            "--calibration" => {
                let text = read_text(&value).map_err(|e| e.to_string())?;
                o.calibration = Some(Calibration::from_json(&value, &text).map_err(|e| e.to_string())?);
            }
            _ => unreachable!("listed in IMPORT_VALUE_OPTIONS"),
        }
        k += 1;
    }
    if let Some(m) = map {
        o.mapping = Some(Mapping::parse_pairs(&m, units).map_err(|e| format!("--map: {e}"))?);
    } else if units != Units::Radians {
        return Err("--units needs --map (a header or matrix of GraspDB14's 23 columns is read in radians)".into());
    }
    o.layout.mapping = o.mapping.clone();
    if let Some(c) = cell {
        o.layout.cell = parse_cell(&c)?;
    }
    Ok((ImportArgs { options: o, time_files }, rest))
}

/// `all`, `K` (1-based, column-major) or `R,C` (1-based row and column).
fn parse_cell(text: &str) -> Result<CellPick, String> {
    if text == "all" {
        return Ok(CellPick::All);
    }
    let bad = || format!("--cell: '{text}' is not all, a cell number K or R,C (1-based)");
    let one_based = |t: &str| t.trim().parse::<usize>().ok().filter(|&k| k >= 1).map(|k| k - 1).ok_or_else(bad);
    match text.split_once(',') {
        None => Ok(CellPick::Index(one_based(text)?)),
        Some((r, c)) => Ok(CellPick::At(one_based(r)?, one_based(c)?)),
    }
}

/// Reads a file as bytes within the MAT reader's limit.
pub fn read_bytes(path: &str) -> Result<Vec<u8>, ParseError> {
    let fail = |message: String| ParseError { file: path.to_string(), line: None, message };
    let len = std::fs::metadata(path).map_err(|e| fail(format!("cannot read: {e}")))?.len();
    if len > MAX_MAT_BYTES as u64 {
        return Err(fail(format!("file is {len} bytes; the limit is {MAX_MAT_BYTES} bytes (256 MiB)")));
    }
    std::fs::read(path).map_err(|e| fail(format!("cannot read: {e}")))
}

/// One trial of a file with its annotation and where it came from.
pub struct Loaded {
    /// The trial (angles in radians).
    pub trial: Trial,
    /// Its annotation: the file's own labels (NinaPro) or the `_annot.txt` beside it.
    pub annotation: Option<Sidecar>,
    /// The file's kind.
    pub format: SourceFormat,
    /// What in the file it is.
    pub detail: String,
    /// Clock restarts joined.
    pub clock_restarts: usize,
}

/// The trials of a recording file and the calibration raw counts went through.
pub struct LoadedFile {
    pub trials: Vec<Loaded>,
    pub calibration: Option<Calibration>,
}

/// The `_annot.txt` beside a CSV/TSV recording: its stem with `_annot.txt`.
fn table_annotation_path(path: &str) -> String {
    let lower = path.to_ascii_lowercase();
    let stem = if lower.ends_with(".csv") || lower.ends_with(".tsv") { &path[..path.len() - 4] } else { path };
    format!("{stem}_annot.txt")
}

/// THE loader of "a trial plus its annotation" for every kind of file: a GraspDB14 `.txt`
/// with the `_annot.txt` beside it; a MAT or CSV/TSV recording (one or more trials, named
/// by `name` and, for several, their cell or repetition) with its own labels or, for a
/// single trial, the `<stem>_annot.txt` beside it.
pub fn read_trials_as(path: &str, name: &str, options: &ImportArgs) -> Result<LoadedFile, ParseError> {
    let format = source_format(path, &[]);
    if format == SourceFormat::Graspdb14 && !path.to_ascii_lowercase().ends_with(".mat") {
        let bytes = read_bytes(path)?;
        if !looks_like_mat(&bytes) {
            let text = String::from_utf8(bytes).map_err(|e| ParseError {
                file: path.to_string(),
                line: None,
                message: format!("not text (byte {} is not UTF-8) and not a MAT file", e.utf8_error().valid_up_to()),
            })?;
            let trial = parse_trial(name, &text)?;
            let annotation = read_annotation(path, &trial)?;
            return Ok(LoadedFile { trials: vec![Loaded { trial, annotation, format, detail: "GraspDB14 text".into(), clock_restarts: 0 }], calibration: None });
        }
        return import_file(path, name, &bytes, options);
    }
    let bytes = read_bytes(path)?;
    import_file(path, name, &bytes, options)
}

fn import_file(path: &str, name: &str, bytes: &[u8], options: &ImportArgs) -> Result<LoadedFile, ParseError> {
    let mut companions: Vec<(String, Vec<u8>)> = Vec::new();
    if looks_like_mat(bytes) {
        let paths: Vec<String> = if options.time_files.is_empty() {
            let dir = Path::new(path).parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
            std::fs::read_dir(dir)
                .map(|entries| entries.flatten().map(|e| e.path().to_string_lossy().into_owned()).filter(|p| is_companion(path, p)).collect())
                .unwrap_or_default()
        } else {
            options.time_files.clone()
        };
        for p in paths {
            companions.push((p.clone(), read_bytes(&p)?));
        }
    }
    let with: Vec<(&str, &[u8])> = companions.iter().map(|(n, b)| (n.as_str(), b.as_slice())).collect();
    let import = import_recording_with(name, bytes, &with, &options.options)?;
    let single = import.trials.len() == 1;
    let mut trials = Vec::with_capacity(import.trials.len());
    for t in import.trials {
        let annotation = match t.annotation {
            Some(a) => {
                let text = write_annotation(&a);
                Some(Sidecar { path: format!("{name} (labels)"), text, annotation: a })
            }
            None if single && t.format != SourceFormat::Mat => {
                let side = table_annotation_path(path);
                if Path::new(&side).is_file() {
                    let text = read_text(&side)?;
                    let annotation = parse_annotation(&side, &text, Some(t.trial.n_frames()))?;
                    Some(Sidecar { path: side, text, annotation })
                } else {
                    None
                }
            }
            None => None,
        };
        trials.push(Loaded { trial: t.trial, annotation, format: t.format, detail: t.detail, clock_restarts: t.clock_restarts });
    }
    Ok(LoadedFile { trials, calibration: import.calibration })
}

/// [`read_trials_as`] named by the file name.
pub fn read_trials(path: &str, options: &ImportArgs) -> Result<LoadedFile, ParseError> {
    read_trials_as(path, &file_name(path), options)
}

/// The one trial of `path` (with its annotation), or an error saying how to pick one when
/// the file holds several.
pub fn read_one(path: &str, options: &ImportArgs) -> Result<Loaded, String> {
    let mut file = read_trials(path, options).map_err(|e| e.to_string())?;
    match file.trials.len() {
        1 => Ok(file.trials.remove(0)),
        n => Err(format!("{path}: holds {n} trials ({}…); pick one with --cell K (or --cell R,C)", file.trials.iter().take(3).map(|t| t.trial.name.as_str()).collect::<Vec<_>>().join(", "))),
    }
}
