//! The segmentation options shared by `segment`, `evaluate`, `bench`, `sweep` and
//! `predict`: every field of `handseg::pipeline::Params` (docs/cli.md).
use handseg::baselines::voegele::Growth;
use handseg::pipeline::{Method, Params, Search, Wrist};
use handseg::segmentation::segment::OverlapRule;
use handseg::segmentation::sssm::Monotone;
use handseg::segmentation::still::SpeedFrame;

/// Parsed segmentation options (shared with `predict`).
pub struct Options {
    /// The segmentation parameters.
    pub params: Params,
    /// `--json` given.
    pub json: bool,
    /// Positional arguments.
    pub files: Vec<String>,
}

pub fn value<'a>(args: &'a [String], k: &mut usize, name: &str) -> Result<&'a str, String> {
    *k += 1;
    args.get(*k).map(String::as_str).ok_or_else(|| format!("{name} needs a value"))
}

pub fn number<T: std::str::FromStr>(text: &str, name: &str) -> Result<T, String> {
    text.parse().map_err(|_| format!("{name}: '{text}' is not a valid number"))
}

/// `on` or `off`, for the switches.
fn on_off(text: &str, name: &str) -> Result<bool, String> {
    match text {
        "on" => Ok(true),
        "off" => Ok(false),
        _ => Err(format!("{name}: '{text}' is not on or off")),
    }
}

/// Parses the segmentation options of [`OPTIONS_HELP`]; other arguments are files.
pub fn parse_options(args: &[String]) -> Result<Options, String> {
    let mut p = Params::default();
    let mut json = false;
    let mut files = Vec::new();
    let mut k = 0;
    while k < args.len() {
        let arg = args[k].as_str();
        let (name, inline) = match arg.split_once('=') {
            Some((n, v)) if n.starts_with("--") => (n, Some(v)),
            _ => (arg, None),
        };
        let val = |k: &mut usize| -> Result<String, String> {
            match inline {
                Some(v) => Ok(v.to_string()),
                None => value(args, k, name).map(str::to_string),
            }
        };
        match name {
            "--json" => json = true,
            "--method" => {
                let v = val(&mut k)?;
                p.method = Method::parse(&v).ok_or(format!("--method: unknown method '{v}' (paper, paper-nr, handseg, voegele, speed)"))?;
            }
            "--radius" => p.radius_const_mm = number(&val(&mut k)?, name)?,
            "--ignoreband" => p.ignoreband_frames = number(&val(&mut k)?, name)?,
            "--ignoreband-span" => p.ignoreband_span_frames = number(&val(&mut k)?, name)?,
            "--gap-spread" => p.gap_spread_ratio = number(&val(&mut k)?, name)?,
            "--gap-offsets" => p.gap_offsets = Some(handseg::kinematics::features::parse_offsets(&val(&mut k)?).map_err(|e| format!("--gap-offsets: {e}"))?),
            "--offsets" => p.offsets = Some(handseg::kinematics::features::parse_offsets(&val(&mut k)?).map_err(|e| format!("--offsets: {e}"))?),
            "--wrist" => {
                let v = val(&mut k)?;
                p.wrist = Wrist::parse(&v).ok_or(format!("--wrist: '{v}' is not full, fixed-root or a weight between 0 and 1"))?;
            }
            "--search" => {
                let v = val(&mut k)?;
                p.search = match v.as_str() {
                    "kd-tree" => Search::KdTree,
                    "brute-force" => Search::BruteForce,
                    "band" => Search::Band,
                    _ => return Err(format!("--search: '{v}' is not band, kd-tree or brute-force")),
                };
            }
            "--reprojection" => p.reprojection = Some(on_off(&val(&mut k)?, name)?),
            "--reprojection-threshold" => p.reprojection_threshold = number(&val(&mut k)?, name)?,
            "--max-gap" => p.max_gap = Some(number(&val(&mut k)?, name)?),
            "--monotone" => {
                let v = val(&mut k)?;
                p.monotone = Some(match v.as_str() {
                    "running-max" => Monotone::RunningMax,
                    "outer" => Monotone::Outer,
                    "inner" => Monotone::Inner,
                    _ => return Err(format!("--monotone: '{v}' is not running-max, outer or inner")),
                });
            }
            "--overlap-rule" => {
                let v = val(&mut k)?;
                p.overlap_rule = Some(match v.as_str() {
                    "each" => OverlapRule::Each,
                    "smaller" => OverlapRule::Smaller,
                    _ => return Err(format!("--overlap-rule: '{v}' is not each or smaller")),
                });
            }
            "--merge-density" => p.merge_neighbours_density = Some(number(&val(&mut k)?, name)?),
            "--min-length" => p.min_segment_frames = Some(number(&val(&mut k)?, name)?),
            "--border-candidates" => p.border_candidates = Some(on_off(&val(&mut k)?, name)?),
            "--refine" => p.refine_frames = Some(number(&val(&mut k)?, name)?),
            "--keep-agreed" => p.keep_agreed_frames = Some(number(&val(&mut k)?, name)?),
            "--short-agreed" => p.short_agreed_frames = Some(number(&val(&mut k)?, name)?),
            "--short-agreed-spread" => p.short_agreed_spread = number(&val(&mut k)?, name)?,
            "--refine-radius" => p.refine_radius = Some(number(&val(&mut k)?, name)?),
            "--still-merge" => p.still_merge_mm_s = Some(number(&val(&mut k)?, name)?),
            "--still-frame" => {
                let v = val(&mut k)?;
                p.still_merge_frame = Some(SpeedFrame::parse(&v).ok_or(format!("--still-frame: '{v}' is not forearm or hand"))?);
            }
            "--still-window" => p.still_merge_window_frames = Some(number(&val(&mut k)?, name)?),
            "--smooth" => p.smooth_frames = number(&val(&mut k)?, name)?,
            "--radius-adapt" => p.radius_adapt_gain = Some(number(&val(&mut k)?, name)?),
            "--radius-adapt-min" => p.radius_adapt_min = number(&val(&mut k)?, name)?,
            "--radius-adapt-max" => p.radius_adapt_max = number(&val(&mut k)?, name)?,
            "--radius-adapt-quantile" => p.radius_adapt_quantile = number(&val(&mut k)?, name)?,
            "--voegele-growth" => {
                let v = val(&mut k)?;
                p.voegele.growth = match v.as_str() {
                    "square" => Growth::Square,
                    "triangle" => Growth::Triangle,
                    _ => return Err(format!("--voegele-growth: '{v}' is not square or triangle")),
                };
            }
            "--voegele-band" => p.voegele.band_frames = Some(number(&val(&mut k)?, name)?),
            "--voegele-stall" => p.voegele.stall_frames = Some(number(&val(&mut k)?, name)?),
            "--voegele-min-mass" => p.voegele.min_mass = Some(number(&val(&mut k)?, name)?),
            "--voegele-primitives" => p.voegele.primitives = on_off(&val(&mut k)?, name)?,
            "--speed-threshold" => p.speed.threshold_mm_s = number(&val(&mut k)?, name)?,
            "--speed-smooth" => p.speed.smooth_frames = number(&val(&mut k)?, name)?,
            "--speed-min-still" => p.speed.min_still_frames = number(&val(&mut k)?, name)?,
            "--speed-min-moving" => p.speed.min_moving_frames = number(&val(&mut k)?, name)?,
            s if s.starts_with("--") => return Err(format!("unknown option '{s}'")),
            file => files.push(file.to_string()),
        }
        k += 1;
    }
    Ok(Options { params: p, json, files })
}
