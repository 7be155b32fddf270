//! ELAN `.eaf` (XML `FORMAT="3.0"`) for one trial: `HEADER` with `TIME_UNITS="milliseconds"`
//! and properties `rate_hz`, `trial`, `n_frames`; one `TIME_SLOT` per distinct boundary
//! time in `TIME_ORDER`; one `TIER` per annotator (`TIER_ID` = annotator,
//! `LINGUISTIC_TYPE_REF="phase"`) of `ALIGNABLE_ANNOTATION`s. Frames are the truth:
//! export `ms = round(frame · 1000 / rate_hz)` of the interval's boundary frames
//! (0-based start, exclusive end), import `frame = round(ms · rate_hz / 1000)`, exact for
//! rate_hz ≤ 1000. Tiers without annotations are skipped on import.
use super::{error, AnnotationSet, TrialAnnotations};
use crate::io::graspdb14::{AnnotatedInterval, Annotation, ParseError};
use crate::io::xml::{self, escape, Element};
use std::collections::BTreeMap;

fn to_ms(frame: usize, rate_hz: f64) -> u64 {
    (frame as f64 * 1000.0 / rate_hz).round() as u64
}

/// Writes one trial as `.eaf`; fails for rate_hz > 1000 (milliseconds cannot hold frames).
pub fn write_eaf(t: &TrialAnnotations) -> Result<String, String> {
    if t.rate_hz > 1000.0 {
        return Err(format!("rate {} Hz is above 1000 Hz: milliseconds cannot hold its frames", t.rate_hz));
    }
    let mut slots: BTreeMap<u64, usize> = BTreeMap::new();
    for s in &t.sets {
        for iv in &s.annotation.intervals {
            slots.insert(to_ms(iv.start_frame, t.rate_hz), 0);
            slots.insert(to_ms(iv.end_frame, t.rate_hz), 0);
        }
    }
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    out.push_str("<ANNOTATION_DOCUMENT AUTHOR=\"\" DATE=\"1970-01-01T00:00:00+00:00\" FORMAT=\"3.0\" VERSION=\"3.0\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" xsi:noNamespaceSchemaLocation=\"http://www.mpi.nl/tools/elan/EAFv3.0.xsd\">\n");
    out.push_str("    <HEADER MEDIA_FILE=\"\" TIME_UNITS=\"milliseconds\">\n");
    out.push_str(&format!("        <PROPERTY NAME=\"rate_hz\">{}</PROPERTY>\n", t.rate_hz));
    out.push_str(&format!("        <PROPERTY NAME=\"trial\">{}</PROPERTY>\n", escape(&t.trial)));
    if let Some(n) = t.n_frames {
        out.push_str(&format!("        <PROPERTY NAME=\"n_frames\">{n}</PROPERTY>\n"));
    }
    out.push_str("    </HEADER>\n    <TIME_ORDER>\n");
    for (k, (ms, id)) in slots.iter_mut().enumerate() {
        *id = k + 1;
        out.push_str(&format!("        <TIME_SLOT TIME_SLOT_ID=\"ts{}\" TIME_VALUE=\"{ms}\"/>\n", k + 1));
    }
    out.push_str("    </TIME_ORDER>\n");
    let mut a = 0;
    for s in &t.sets {
        out.push_str(&format!("    <TIER TIER_ID=\"{}\" LINGUISTIC_TYPE_REF=\"phase\">\n", escape(&s.annotator)));
        for iv in &s.annotation.intervals {
            a += 1;
            let r1 = slots.get(&to_ms(iv.start_frame, t.rate_hz)).copied().unwrap_or(0);
            let r2 = slots.get(&to_ms(iv.end_frame, t.rate_hz)).copied().unwrap_or(0);
            out.push_str(&format!(
                "        <ANNOTATION>\n            <ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a{a}\" TIME_SLOT_REF1=\"ts{r1}\" TIME_SLOT_REF2=\"ts{r2}\">\n                <ANNOTATION_VALUE>{}</ANNOTATION_VALUE>\n            </ALIGNABLE_ANNOTATION>\n        </ANNOTATION>\n",
                escape(&iv.label)
            ));
        }
        out.push_str("    </TIER>\n");
    }
    out.push_str("    <LINGUISTIC_TYPE LINGUISTIC_TYPE_ID=\"phase\" TIME_ALIGNABLE=\"true\" GRAPHIC_REFERENCES=\"false\"/>\n");
    out.push_str("</ANNOTATION_DOCUMENT>\n");
    Ok(out)
}

fn need<'a>(file: &str, el: &'a Element, name: &str) -> Result<&'a str, ParseError> {
    el.attr(name).ok_or_else(|| error(file, Some(el.line), format!("<{}> lacks the attribute {name}", el.name)))
}

/// Reads an `.eaf` file. Without a `rate_hz` property the rate is `default_rate_hz`;
/// without a `trial` property the trial is the file name without `.eaf`.
pub fn read_eaf(file: &str, text: &str, default_rate_hz: f64) -> Result<TrialAnnotations, ParseError> {
    let root = xml::parse(file, text)?;
    let at = |el: &Element, m: String| error(file, Some(el.line), m);
    if root.name != "ANNOTATION_DOCUMENT" {
        return Err(at(&root, format!("root element is <{}>, not <ANNOTATION_DOCUMENT>", root.name)));
    }
    let base = file.rsplit(['/', '\\']).next().unwrap_or(file);
    let mut trial = base.strip_suffix(".eaf").unwrap_or(base).to_string();
    let (mut rate_hz, mut n_frames) = (default_rate_hz, None);
    for h in root.children_named("HEADER") {
        if let Some(u) = h.attr("TIME_UNITS").filter(|u| *u != "milliseconds") {
            return Err(at(h, format!("TIME_UNITS '{u}' is not milliseconds")));
        }
        for p in h.children_named("PROPERTY") {
            let v = p.text.trim();
            match p.attr("NAME") {
                Some("rate_hz") => rate_hz = v.parse().map_err(|_| at(p, format!("rate_hz '{v}' is not a number")))?,
                Some("n_frames") => n_frames = Some(v.parse().map_err(|_| at(p, format!("n_frames '{v}' is not a whole number")))?),
                Some("trial") => trial = p.text.clone(),
                _ => {}
            }
        }
    }
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(error(file, None, format!("rate_hz {rate_hz} is not a positive number")));
    }
    let mut slots: BTreeMap<&str, Option<u64>> = BTreeMap::new();
    for order in root.children_named("TIME_ORDER") {
        for s in order.children_named("TIME_SLOT") {
            let id = need(file, s, "TIME_SLOT_ID")?;
            let ms = match s.attr("TIME_VALUE") {
                None => None,
                Some(v) => Some(v.trim().parse::<u64>().map_err(|_| at(s, format!("TIME_VALUE '{v}' is not whole milliseconds")))?),
            };
            if slots.insert(id, ms).is_some() {
                return Err(at(s, format!("TIME_SLOT_ID '{id}' given twice")));
            }
        }
    }
    let frame_of = |el: &Element, attr: &str| -> Result<usize, ParseError> {
        let id = need(file, el, attr)?;
        match slots.get(id) {
            None => Err(at(el, format!("{attr} '{id}' names no TIME_SLOT"))),
            Some(None) => Err(at(el, format!("TIME_SLOT '{id}' has no TIME_VALUE (unaligned slots are not supported)"))),
            Some(Some(ms)) => {
                let f = (*ms as f64 * rate_hz / 1000.0).round();
                if f > u32::MAX as f64 {
                    return Err(at(el, format!("TIME_SLOT '{id}' at {ms} ms is beyond any trial")));
                }
                Ok(f as usize)
            }
        }
    };
    let mut sets = Vec::new();
    for tier in root.children_named("TIER") {
        let annotator = need(file, tier, "TIER_ID")?.to_string();
        let mut intervals = Vec::new();
        for ann in tier.children_named("ANNOTATION") {
            for inner in &ann.children {
                if inner.name != "ALIGNABLE_ANNOTATION" {
                    return Err(at(inner, format!("<{}> is not supported (only ALIGNABLE_ANNOTATION)", inner.name)));
                }
                let (start_frame, end_frame) = (frame_of(inner, "TIME_SLOT_REF1")?, frame_of(inner, "TIME_SLOT_REF2")?);
                let label = inner.children_named("ANNOTATION_VALUE").next().map(|v| v.text.clone()).unwrap_or_default();
                intervals.push((inner.line, AnnotatedInterval { start_frame, end_frame, label }));
            }
        }
        if intervals.is_empty() {
            continue; // ELAN files often carry empty tiers; we never write one.
        }
        intervals.sort_by_key(|(_, iv)| (iv.start_frame, iv.end_frame));
        let lines: Vec<usize> = intervals.iter().map(|(l, _)| *l).collect();
        let set = AnnotationSet { annotator, annotation: Annotation { intervals: intervals.into_iter().map(|(_, iv)| iv).collect() } };
        let t = [TrialAnnotations { trial: trial.clone(), rate_hz, n_frames, sets: vec![set.clone()] }];
        super::validate(file, &t, &|_, _, k| lines.get(k).copied())?;
        sets.push(set);
    }
    let t = TrialAnnotations { trial, rate_hz, n_frames, sets };
    super::validate(file, std::slice::from_ref(&t), &|_, _, _| None)?;
    Ok(t)
}
