//! Reading files: text within the size limit, a trial, and the one loader of "a trial plus
//! the annotation beside it" (`<stem>_annot.txt` in the same folder, docs/formats.md) that
//! every subcommand reading annotated trials goes through.
use handseg::io::graspdb14::{annotation_file_name, parse_annotation, parse_trial, Annotation, ParseError, Trial, MAX_TEXT_BYTES};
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
