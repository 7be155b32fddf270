//! `handseg sweep` (issue 5 point 5) and `handseg convert-annotation` (issue 5 point 2):
//! thin shells over `handseg::evaluation::sweep` and `handseg::io::annotation_io`.
use super::segment_cli::{parse_options, read_trial, OPTIONS_HELP};
use super::{read_text, Args};
use handseg::io::annotation_io::{export, import, Format};
use handseg::io::graspdb14::{annotation_file_name, parse_annotation};
use handseg::kinematics::hand_model::HandModel;
use handseg::evaluation::sweep::{sweep_cell, SweepGrid};
use serde_json::json;
use std::path::Path;

/// Help for the two commands.
pub const HELP: &str = "  sweep DIR [--json] [--radii 3.5,3.75,…] [--ignorebands 2,3,…] [segmentation options]
                             mean measures over DIR's annotated trials on R × B (default
                             R 3.5…5.5 step 0.25, B 2…6), reprojection off and on (paper Fig. 3)
  convert-annotation IN --to json|csv|eaf|graspdb14 [--from FORMAT] [--rate-hz 60] [--out FILE]
                             annotation sets between formats (input format from the extension)
";

fn list<T: std::str::FromStr>(text: &str, name: &str) -> Result<Vec<T>, String> {
    text.split(',').map(|v| v.trim().parse().map_err(|_| format!("{name}: '{v}' is not a valid number"))).collect()
}

/// `handseg sweep DIR [--json] [--radii …] [--ignorebands …] [options]`.
pub fn sweep(raw: &[String]) -> Result<(), String> {
    let mut grid = SweepGrid::default();
    let mut rest = Vec::new();
    let mut it = raw.iter();
    while let Some(a) = it.next() {
        let (name, inline) = match a.split_once('=') {
            Some((n, v)) => (n, Some(v.to_string())),
            None => (a.as_str(), None),
        };
        if name == "--radii" || name == "--ignorebands" {
            let v = match inline {
                Some(v) => v,
                None => it.next().cloned().ok_or(format!("{name} needs a value"))?,
            };
            if name == "--radii" {
                grid.radii_mm = list(&v, name)?;
            } else {
                grid.ignorebands_frames = list(&v, name)?;
            }
        } else {
            rest.push(a.clone());
        }
    }
    let o = parse_options(&rest)?;
    let [dir] = &o.files[..] else {
        return Err(format!("sweep takes one directory\nusage:\n{HELP}\n{OPTIONS_HELP}"));
    };
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map_err(|e| format!("{dir}: {e}"))?
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".txt") && !n.ends_with("_annot.txt") && !n.starts_with("00_calib"))
        .collect();
    names.sort();
    let mut trials = Vec::new();
    for n in names {
        let annot = Path::new(dir).join(annotation_file_name(&n));
        if !annot.is_file() {
            continue;
        }
        let trial = read_trial(&Path::new(dir).join(&n).to_string_lossy())?;
        let annot_path = annot.to_string_lossy().into_owned();
        let text = read_text(&annot_path).map_err(|e| e.to_string())?;
        let annotation = parse_annotation(&annot_path, &text, Some(trial.n_frames())).map_err(|e| e.to_string())?;
        trials.push((trial, annotation));
    }
    if trials.is_empty() {
        return Err(format!("{dir}: no trial with an _annot.txt beside it"));
    }
    let model = HandModel::graspdb14_default();
    let cells_todo = grid.cells();
    let mut cells = Vec::new();
    for (k, (r, b, rp)) in cells_todo.iter().enumerate() {
        eprint!("\rsweep: cell {}/{} over {} trials", k + 1, cells_todo.len(), trials.len());
        cells.push(sweep_cell(&trials, &model, &o.params, *r, *b, *rp).map_err(|e| e.to_string())?);
    }
    eprintln!();
    if o.json {
        println!("{}", json!({ "method": o.params.method.name(), "trials": trials.len(), "cells": cells }));
        return Ok(());
    }
    println!("method {}, {} trials (means)", o.params.method.name(), trials.len());
    println!("{:>7} {:>4} {:>10} {:>8} {:>9} {:>6}", "R (mm)", "B", "reproject", "overlap", "cut loc", "cuts");
    for c in &cells {
        println!("{:>7.2} {:>4} {:>10} {:>8.3} {:>9.2} {:>6.2}", c.radius, c.ignoreband, if c.reproject { "on" } else { "off" }, c.overlap_union, c.cut_localisation, c.number_of_cuts);
    }
    Ok(())
}

/// `handseg convert-annotation IN --to FORMAT [--from FORMAT] [--rate-hz 60] [--out FILE]`.
pub fn convert_annotation(raw: &[String]) -> Result<(), String> {
    let args = Args::parse(raw, &["to", "from", "rate-hz", "out"])?;
    args.only(&["to", "from", "rate-hz", "out"])?;
    let [input] = &args.positional[..] else {
        return Err(format!("convert-annotation takes one input file\nusage:\n{HELP}"));
    };
    let format = |key: &str| -> Result<Option<Format>, String> {
        args.options.get(key).map(|v| Format::parse(v).ok_or(format!("--{key}: '{v}' is not json, csv, eaf or graspdb14"))).transpose()
    };
    let to = format("to")?.ok_or("convert-annotation needs --to json|csv|eaf|graspdb14")?;
    let from = match format("from")? {
        Some(f) => f,
        None => Format::from_file_name(input).ok_or(format!("{input}: cannot tell the format from the name; give --from"))?,
    };
    let rate_hz: f64 = match args.options.get("rate-hz") {
        Some(v) => v.parse().map_err(|_| format!("--rate-hz: '{v}' is not a number"))?,
        None => 60.0,
    };
    let text = read_text(input).map_err(|e| e.to_string())?;
    let trials = import(input, &text, from, rate_hz).map_err(|e| e.to_string())?;
    let out = export(&trials, to)?;
    match args.options.get("out") {
        Some(path) => std::fs::write(path, out).map_err(|e| format!("{path}: {e}")),
        None => {
            print!("{out}");
            Ok(())
        }
    }
}
