//! The `handseg-annotations/1` JSON shape. One trial:
//! `{"format":"handseg-annotations/1","trial":…,"rate_hz":…,"n_frames":…|null,
//! "sets":[{"annotator":…,"intervals":[{"start_frame":1,"end_frame":24,"label":".rest"}]}]}`;
//! a library: `{"format":"handseg-annotations/1","trials":[{"trial":…,"rate_hz":…,…}, …]}`.
//! Frames are 1-based inclusive, like the GraspDB14 file edge.
use super::{error, AnnotationSet, TrialAnnotations};
use crate::io::graspdb14::{AnnotatedInterval, Annotation, ParseError};
use serde::{Deserialize, Serialize};

/// The `format` value of the JSON shape.
pub const FORMAT: &str = "handseg-annotations/1";

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct JInterval {
    start_frame: usize,
    end_frame: usize,
    label: String,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct JSet {
    annotator: String,
    intervals: Vec<JInterval>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct JTrial {
    trial: String,
    rate_hz: f64,
    n_frames: Option<usize>,
    sets: Vec<JSet>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JDoc {
    format: String,
    trial: Option<String>,
    rate_hz: Option<f64>,
    #[serde(default)]
    n_frames: Option<usize>,
    sets: Option<Vec<JSet>>,
    trials: Option<Vec<JTrial>>,
}

fn to_j(t: &TrialAnnotations) -> JTrial {
    JTrial {
        trial: t.trial.clone(),
        rate_hz: t.rate_hz,
        n_frames: t.n_frames,
        sets: t
            .sets
            .iter()
            .map(|s| JSet {
                annotator: s.annotator.clone(),
                intervals: s
                    .annotation
                    .intervals
                    .iter()
                    .map(|iv| JInterval { start_frame: iv.start_frame + 1, end_frame: iv.end_frame, label: iv.label.clone() })
                    .collect(),
            })
            .collect(),
    }
}

/// Writes the JSON: the one-trial shape for exactly one trial, the library shape otherwise.
pub fn write_json(trials: &[TrialAnnotations]) -> String {
    let value = match trials {
        [t] => {
            let mut v = serde_json::to_value(to_j(t)).unwrap_or_default();
            if let Some(o) = v.as_object_mut() {
                o.insert("format".into(), FORMAT.into());
            }
            v
        }
        _ => serde_json::json!({ "format": FORMAT, "trials": trials.iter().map(to_j).collect::<Vec<_>>() }),
    };
    let mut text = serde_json::to_string_pretty(&value).unwrap_or_default();
    text.push('\n');
    text
}

fn from_j(file: &str, t: JTrial) -> Result<TrialAnnotations, ParseError> {
    let mut sets = Vec::new();
    for s in t.sets {
        let mut intervals = Vec::new();
        for iv in s.intervals {
            if iv.start_frame == 0 {
                return Err(error(file, None, format!("trial '{}', annotator '{}': start_frame 0 (frames are 1-based)", t.trial, s.annotator)));
            }
            intervals.push(AnnotatedInterval { start_frame: iv.start_frame - 1, end_frame: iv.end_frame, label: iv.label });
        }
        sets.push(AnnotationSet { annotator: s.annotator, annotation: Annotation { intervals } });
    }
    Ok(TrialAnnotations { trial: t.trial, rate_hz: t.rate_hz, n_frames: t.n_frames, sets })
}

/// Reads either JSON shape; syntax errors name line and column.
pub fn read_json(file: &str, text: &str) -> Result<Vec<TrialAnnotations>, ParseError> {
    let doc: JDoc = serde_json::from_str(text)
        .map_err(|e| error(file, Some(e.line()), format!("invalid annotation JSON: {e}")))?;
    if doc.format != FORMAT {
        return Err(error(file, None, format!("format '{}' is not '{FORMAT}'", doc.format)));
    }
    let trials = match (doc.trials, doc.trial, doc.rate_hz, doc.sets) {
        (Some(list), None, None, None) => list,
        (None, Some(trial), Some(rate_hz), Some(sets)) => vec![JTrial { trial, rate_hz, n_frames: doc.n_frames, sets }],
        _ => return Err(error(file, None, "expected either \"trials\" or \"trial\", \"rate_hz\" and \"sets\"")),
    };
    let out = trials.into_iter().map(|t| from_j(file, t)).collect::<Result<Vec<_>, _>>()?;
    super::validate(file, &out, &|_, _, _| None)?;
    Ok(out)
}
