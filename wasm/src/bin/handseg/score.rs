//! `handseg score PREDICTIONS.jsonl…`: the one scorer every method goes through
//! (`handseg::evaluation::scoreboard`, paper §6.2 and the field's measures).
use super::help::PEERS;
use handseg::evaluation::scoreboard::{markdown, score_jsonl};

/// `handseg score PREDICTIONS.jsonl… [--json OUT [--per-trial]] [--markdown OUT]`: prints
/// the markdown table and saves the JSON (summaries; with `--per-trial` every trial's
/// measures too) and markdown where asked.
pub fn score(args: &[String]) -> Result<(), String> {
    let (mut json_out, mut md_out, mut files, mut per_trial) = (None::<String>, None::<String>, Vec::new(), false);
    let mut k = 0;
    while k < args.len() {
        match args[k].as_str() {
            "--json" | "--markdown" => {
                let v = args.get(k + 1).cloned().ok_or(format!("{} needs a file name", args[k]))?;
                if args[k] == "--json" {
                    json_out = Some(v);
                } else {
                    md_out = Some(v);
                }
                k += 1;
            }
            "--per-trial" => per_trial = true,
            s if s.starts_with("--") => return Err(format!("unknown option '{s}'\nusage:\n{PEERS}")),
            f => files.push(f.to_string()),
        }
        k += 1;
    }
    if files.is_empty() {
        return Err(format!("score takes prediction files\nusage:\n{PEERS}"));
    }
    let mut text = String::new();
    for f in &files {
        text.push_str(&std::fs::read_to_string(f).map_err(|e| format!("{f}: {e}"))?);
        text.push('\n');
    }
    let where_ = if files.len() == 1 { files[0].clone() } else { "the concatenated predictions".to_string() };
    let scores = score_jsonl(&text).map_err(|e| format!("{where_}: {e}"))?;
    let md = markdown(&scores);
    print!("{md}");
    if let Some(p) = json_out {
        let scores = if per_trial { scores } else { scores.without_per_trial() };
        let body = serde_json::to_string(&scores).map_err(|e| e.to_string())?;
        std::fs::write(&p, body + "\n").map_err(|e| format!("{p}: {e}"))?;
    }
    if let Some(p) = md_out {
        std::fs::write(&p, md).map_err(|e| format!("{p}: {e}"))?;
    }
    Ok(())
}
