//! `handseg decode-glove BYTES --protocol P`: a recorded glove byte stream decoded into a
//! GraspDB14 trial (`handseg::glove`, docs/gloves.md).
use super::args::Args;
use super::glove_options::{calibration, protocol, with};
use super::help::GLOVES;
use handseg::glove::simulate::{raw_sidecar_csv, records_to_trial};
use handseg::io::graspdb14::write_trial;
use serde_json::json;

/// `handseg decode-glove FILE --protocol P [--out TRIAL.txt] [--raw-out RAW.csv] …`.
pub fn decode_glove(raw: &[String]) -> Result<(), String> {
    let opts = with(&["out", "raw-out", "rate-hz", "chunk"]);
    let args = Args::parse(raw, &opts)?;
    args.only(&with(&["out", "raw-out", "rate-hz", "chunk", "status", "json"]))?;
    let [path] = args.positional.as_slice() else {
        return Err(format!("decode-glove takes one byte-stream file\n{GLOVES}"));
    };
    let p = protocol(&args)?;
    let cal = calibration(&args, p)?;
    let rate_hz: f64 = args.options.get("rate-hz").map_or(Ok(60.0), |v| v.parse().map_err(|_| format!("--rate-hz: '{v}' is not a number")))?;
    let chunk: usize = args.options.get("chunk").map_or(Ok(64), |v| v.parse().map_err(|_| format!("--chunk: '{v}' is not a whole number")))?;
    let bytes = std::fs::read(path).map_err(|e| format!("{path}: cannot read: {e}"))?;
    // Fed in chunks as a serial port delivers them.
    let mut decoder = p.decoder().map_err(|e| e.to_string())?;
    let mut records = Vec::new();
    for c in bytes.chunks(chunk.max(1)) {
        decoder.feed(c, &mut records);
    }
    decoder.finish();
    let counters = decoder.counters();
    let mut written = None;
    if let Some(out) = args.options.get("out") {
        let name = std::path::Path::new(out).file_name().map_or(out.clone(), |n| n.to_string_lossy().into_owned());
        let trial = records_to_trial(&name, &records, &p, &cal, rate_hz).map_err(|e| e.to_string())?;
        std::fs::write(out, write_trial(&trial)).map_err(|e| format!("{out}: cannot write: {e}"))?;
        written = Some((out.clone(), trial.n_frames(), trial.rate_hz));
    }
    if let Some(out) = args.options.get("raw-out") {
        std::fs::write(out, raw_sidecar_csv(&records, &p)).map_err(|e| format!("{out}: cannot write: {e}"))?;
    }
    if args.flag("json") {
        let v = json!({
            "file": path,
            "protocol": p,
            "bytes": bytes.len(),
            "counters": counters,
            "trial": written.as_ref().map(|(f, n, r)| json!({"file": f, "frames": n, "rate_hz": r})),
        });
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        println!("{path}: {} bytes of {p:?}", bytes.len());
        println!("  good records:    {}", counters.good);
        println!("  bad records:     {}", counters.bad);
        println!("  dropped records: {}", counters.dropped);
        println!("  discarded bytes: {}", counters.discarded_bytes);
        if let Some((f, n, r)) = written {
            println!("  trial:           {f} ({n} frames, {r:.2} Hz)");
        }
    }
    Ok(())
}
