//! `handseg sweep DIR [options]`: the parameter sweep of paper §6.1 / Fig. 3 over the
//! annotated trials of a directory, a thin shell over `handseg::evaluation::sweep`.
use super::help::{ANNOTATIONS, SEGMENTATION_OPTIONS};
use super::load;
use super::options::parse_options;
use handseg::evaluation::sweep::{sweep_cell, SweepGrid};
use handseg::kinematics::hand_model::HandModel;
use serde_json::json;
use std::path::Path;

pub fn list<T: std::str::FromStr>(text: &str, name: &str) -> Result<Vec<T>, String> {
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
        return Err(format!("sweep takes one directory\nusage:\n{ANNOTATIONS}\n{SEGMENTATION_OPTIONS}"));
    };
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map_err(|e| format!("{dir}: {e}"))?
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".txt") && !n.ends_with("_annot.txt") && !n.starts_with("00_calib"))
        .collect();
    names.sort();
    let mut trials = Vec::new();
    for n in names {
        let path = Path::new(dir).join(&n).to_string_lossy().into_owned();
        if !load::has_annotation(&path) {
            continue;
        }
        let trial = load::read_trial(&path).map_err(|e| e.to_string())?;
        let annotation = load::require_annotation(&path, &trial).map_err(|e| e.to_string())?.annotation;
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
