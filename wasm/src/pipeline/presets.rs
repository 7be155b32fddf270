//! The method presets and parameter defaults as one JSON document, so the browser's
//! parameter panel reads them from the core instead of keeping copies (the one source of
//! truth is [`Method::preset`] and [`Params::default`]). Exported to the browser as
//! `method_presets_json()` (api/segmentation.rs).
//!
//! Shape ([`FORMAT`] `handseg-method-presets/1`):
//! ```text
//! {
//!   "format": "handseg-method-presets/1",
//!   "default_method": "handseg",
//!   "point_dim": 15,                      // values per frame's feature point (paper §4.1)
//!   "kd_tree_dims": [15, 30, …, 135],     // stacked dimensions the kd-tree search takes
//!   "nominal_rate_hz": 60,
//!   "defaults": Params,                   // what `{}` parses to: `null` fields take the
//!                                         // method's preset
//!   "methods": [                          // Method::ALL order: paper, paper-nr, handseg,
//!     {                                   // voegele, speed
//!       "method": "paper",
//!       "uses_contours": true,            // false for the baselines
//!       "offsets": [-6, -1, 0, 1, 6],     // time stacking, frames (paper §4.1, §6.2)
//!       "reprojection": true,             // paper §4.3
//!       "radius_const_mm": 4.25,          // R; search radius r = R·√N (paper §4.2); with
//!                                         // params.radius_adapt_gain > 0 (handseg) the
//!                                         // trial's R derives from it (docs/method.md §4)
//!       "stacked_dim": 75,                // N = point_dim × offsets
//!       "search_radius_mm": 36.80…,       // r for these offsets
//!       "ignoreband_frames": 4,           // B (paper §4.2)
//!       "reprojection_threshold": 0.95,   // paper §4.3
//!       "merge_neighbours_density": null, // neighbour merge threshold, null = off
//!       "resolved": Resolved,             // {max_gap, monotone, segment: SegmentParams}
//!       "params": Params                  // every preset field filled in (merge density
//!     }, …                                // 0 = off): sent back as is, it segments
//!   ]                                     // exactly as {"method": "paper"}
//! }
//! ```
//! `Params`, `Resolved` and `SegmentParams` are the serde forms of
//! [`super::Params`], [`super::Resolved`] and
//! [`crate::segmentation::segment::SegmentParams`] (docs/method.md lists every field).
use super::job::NOMINAL_RATE_HZ;
use super::method::Method;
use super::params::Params;
use crate::kinematics::features::POINT_DIM;
use crate::segmentation::neighbours::{search_radius_mm, KD_TREE_DIMS};
use serde_json::{json, Value};

/// The format name of the document; a change of shape changes it.
pub const FORMAT: &str = "handseg-method-presets/1";

/// The parameters of `method` with every field its preset decides given explicitly (the
/// neighbour merge as `Some(0.0)` when the preset has it off).
pub fn explicit_params(method: Method) -> Params {
    let preset = method.preset();
    Params {
        offsets: Some(preset.offsets.to_vec()),
        reprojection: Some(preset.reprojection),
        max_gap: Some(preset.max_gap),
        monotone: Some(preset.monotone),
        overlap_rule: Some(preset.overlap_rule),
        merge_neighbours_density: Some(preset.merge_neighbours_density.unwrap_or(0.0)),
        min_segment_frames: Some(preset.min_segment_frames),
        border_candidates: Some(preset.border_candidates),
        refine_frames: Some(preset.refine_frames),
        refine_radius: Some(preset.refine_radius),
        radius_adapt_gain: Some(preset.radius_adapt_gain),
        ..Params::for_method(method)
    }
}

/// The document (module docs).
pub fn method_presets() -> Value {
    let methods: Vec<Value> = Method::ALL
        .iter()
        .map(|&m| {
            let p = Params::for_method(m);
            let preset = m.preset();
            let dim = POINT_DIM * preset.offsets.len();
            json!({
                "method": m.name(),
                "uses_contours": m.uses_contours(),
                "offsets": preset.offsets,
                "reprojection": preset.reprojection,
                "radius_const_mm": p.radius_const_mm,
                "stacked_dim": dim,
                "search_radius_mm": search_radius_mm(p.radius_const_mm, dim),
                "ignoreband_frames": p.ignoreband_frames,
                "reprojection_threshold": p.reprojection_threshold,
                "merge_neighbours_density": preset.merge_neighbours_density,
                "resolved": p.resolved(),
                "params": explicit_params(m),
            })
        })
        .collect();
    json!({
        "format": FORMAT,
        "default_method": Method::default().name(),
        "point_dim": POINT_DIM,
        "kd_tree_dims": KD_TREE_DIMS,
        "nominal_rate_hz": NOMINAL_RATE_HZ,
        "defaults": Params::default(),
        "methods": methods,
    })
}

/// [`method_presets`] as JSON text.
pub fn method_presets_json() -> String {
    method_presets().to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::features::DEFAULT_OFFSETS;
    use crate::pipeline::HANDSEG_OFFSETS;

    #[test]
    fn the_document_holds_the_presets() {
        let doc: Value = serde_json::from_str(&method_presets_json()).unwrap();
        assert_eq!(doc["format"], FORMAT);
        assert_eq!(doc["default_method"], "handseg");
        assert_eq!(doc["point_dim"], 15);
        assert_eq!(doc["kd_tree_dims"][8], 135);
        let defaults: Params = serde_json::from_value(doc["defaults"].clone()).unwrap();
        assert_eq!(defaults, Params::default());
        assert_eq!((defaults.radius_const_mm, defaults.ignoreband_frames, defaults.reprojection_threshold), (4.25, 4, 0.95));
        let methods = doc["methods"].as_array().unwrap();
        let names: Vec<&str> = methods.iter().map(|m| m["method"].as_str().unwrap()).collect();
        assert_eq!(names, ["paper", "paper-nr", "handseg", "voegele", "speed"]);
        let by = |name: &str| methods.iter().find(|m| m["method"] == name).unwrap();
        let offsets = |name: &str| -> Vec<i32> { serde_json::from_value(by(name)["offsets"].clone()).unwrap() };
        assert_eq!(offsets("paper"), DEFAULT_OFFSETS);
        assert_eq!(offsets("paper-nr"), DEFAULT_OFFSETS);
        assert_eq!(offsets("handseg"), HANDSEG_OFFSETS);
        assert_eq!(offsets("handseg"), [-8, -1, 0, 1, 8]);
        assert_eq!((by("paper")["reprojection"].as_bool(), by("paper-nr")["reprojection"].as_bool()), (Some(true), Some(false)));
        assert_eq!(by("handseg")["merge_neighbours_density"], 0.8);
        assert!(by("paper")["merge_neighbours_density"].is_null());
        assert_eq!(by("handseg")["resolved"]["monotone"], "inner");
        assert_eq!(by("paper")["resolved"]["monotone"], "running-max");
        assert_eq!(by("paper")["stacked_dim"], 75);
        assert!((by("paper")["search_radius_mm"].as_f64().unwrap() - 4.25 * 75f64.sqrt()).abs() < 1e-12);
        assert_eq!((by("voegele")["uses_contours"].as_bool(), by("handseg")["uses_contours"].as_bool()), (Some(false), Some(true)));
        // Every method's explicit parameters resolve as its preset does.
        for m in Method::ALL {
            let explicit: Params = serde_json::from_value(by(m.name())["params"].clone()).unwrap();
            let preset = Params::for_method(m);
            assert_eq!(explicit.resolved(), preset.resolved(), "{m:?}");
            assert_eq!(explicit.offsets(), preset.offsets(), "{m:?}");
            let resolved: crate::pipeline::Resolved = serde_json::from_value(by(m.name())["resolved"].clone()).unwrap();
            assert_eq!(resolved, preset.resolved(), "{m:?}");
        }
    }
}
