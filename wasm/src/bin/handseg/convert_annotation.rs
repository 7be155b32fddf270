//! `handseg convert-annotation IN --to FORMAT`: annotation sets between the GraspDB14,
//! JSON, CSV and `.eaf` formats (docs/formats.md), a thin shell over
//! `handseg::io::annotation_io`.
use super::args::Args;
use super::help::ANNOTATIONS;
use super::load::read_text;
use handseg::io::annotation_io::{export, import, Format};

/// `handseg convert-annotation IN --to FORMAT [--from FORMAT] [--rate-hz 60] [--out FILE]`.
pub fn convert_annotation(raw: &[String]) -> Result<(), String> {
    let args = Args::parse(raw, &["to", "from", "rate-hz", "out"])?;
    args.only(&["to", "from", "rate-hz", "out"])?;
    let [input] = &args.positional[..] else {
        return Err(format!("convert-annotation takes one input file\nusage:\n{ANNOTATIONS}"));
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
