//! The generated database in the browser (web/src/wasm/core.ts `CoreSynthPlan`): the same
//! trials, byte for byte, as `handseg generate` writes (docs/formats.md).
use wasm_bindgen::prelude::*;

/// A plan of synthetic GraspDB14 trials (docs/synthetic.md; `handseg generate` in the
/// browser).
/// The worker generates it trial by trial, so the page can show progress and stop.
#[wasm_bindgen]
pub struct SynthPlan {
    plan: crate::synth::DatabasePlan,
}

#[wasm_bindgen]
impl SynthPlan {
    /// Plans `subjects` people (1…10) of set-up `setup` (`controlled`, `uncontrolled` or
    /// `both`) from `seed`; the same arguments give the same bytes as the command line.
    #[wasm_bindgen(constructor)]
    pub fn new(subjects: u32, setup: &str, seed: u64) -> Result<SynthPlan, JsError> {
        use crate::synth::{plan_database, SetupChoice, SynthConfig};
        let setup = match setup {
            "controlled" => SetupChoice::Controlled,
            "uncontrolled" => SetupChoice::Uncontrolled,
            "both" => SetupChoice::Both,
            other => return Err(JsError::new(&format!("unknown set-up '{other}' (controlled, uncontrolled or both)"))),
        };
        if !(1..=10).contains(&subjects) {
            return Err(JsError::new(&format!("{subjects} people: choose 1 to 10")));
        }
        Ok(SynthPlan { plan: plan_database(&SynthConfig { subjects, setup, seed }) })
    }

    /// Number of trials in the plan.
    pub fn len(&self) -> u32 {
        self.plan.len() as u32
    }

    /// Generates trial `index` of the plan: `[trial name, trial text, annotation name,
    /// annotation text]`, the two files exactly as `handseg generate` writes them.
    pub fn generate(&self, index: u32) -> Result<Vec<String>, JsError> {
        let t = crate::synth::generate_trial(&self.plan, index as usize)
            .ok_or_else(|| JsError::new(&format!("trial {index} is outside the plan of {}", self.plan.len())))?;
        Ok(vec![t.trial.name.clone(), t.trial_text.clone(), t.annotation_name(), t.annotation_text()])
    }
}
