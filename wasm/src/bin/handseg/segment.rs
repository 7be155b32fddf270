//! `handseg segment TRIAL.txt [options]`: segments (rests, grasps) and cuts of one trial
//! (paper §4), a thin shell over `handseg::pipeline`.
use super::help::SEGMENTATION_OPTIONS;
use super::load;
use super::options::parse_options;
use handseg::base::interval::Interval;
use handseg::kinematics::hand_model::HandModel;
use handseg::pipeline::segment_trial;
use serde_json::json;

pub fn one_based(segments: &[Interval]) -> Vec<[usize; 2]> {
    segments.iter().map(|s| {
        let (a, b) = s.to_one_based_inclusive();
        [a, b]
    }).collect()
}

/// Cut positions as 1-based frame numbers: the last frame before each cut (the `end`
/// column of an annotation file).
pub fn one_based_cuts(cuts: &[usize]) -> Vec<usize> {
    cuts.to_vec()
}

/// `handseg segment FILE [options]` (a GraspDB14 trial, or one trial of a MATLAB or CSV/TSV
/// recording).
pub fn segment(args: &[String]) -> Result<(), String> {
    let (import, args) = load::import_options(args)?;
    let o = parse_options(&args)?;
    let [path] = o.files.as_slice() else {
        return Err(format!("segment takes one trial file\nusage: handseg segment FILE [options]\n{SEGMENTATION_OPTIONS}\n{}", load::IMPORT_HELP));
    };
    let trial = load::read_one(path, &import)?.trial;
    let model = HandModel::graspdb14_default();
    let seg = segment_trial(&trial, &model, &o.params).map_err(|e| format!("{path}: {e}"))?;
    let cuts = seg.cuts();
    if o.json {
        let v = json!({"frames": seg.n_frames(), "segments": one_based(seg.segments()), "cuts": one_based_cuts(&cuts)});
        println!("{v}");
        return Ok(());
    }
    println!("{}: {} frames, method {}, N = {}, r = {:.2} mm", trial.name, seg.n_frames(), o.params.method.name(), seg.dim, seg.radius_mm);
    match seg.populated_fraction() {
        Some(f) => println!("SSSM populated: {:.1} %", 100.0 * f),
        None => println!("SSSM banded (populated fraction: use --search kd-tree)"),
    }
    println!("segments (1-based inclusive frames):");
    for [a, b] in one_based(seg.segments()) {
        println!("  {a:>6} {b:>6}  ({} frames)", b + 1 - a);
    }
    println!("cuts (last frame before each cut, 1-based): {:?}", one_based_cuts(&cuts));
    Ok(())
}
