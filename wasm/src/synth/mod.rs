//! A synthetic GraspDB14: the paper's recording protocol (§3, Table 1) performed by
//! simulated people, recorded by a simulated CyberGlove, annotated by a simulated person,
//! written in the database's exact file layout — with the generator's exact phase
//! boundaries as ground truth.
//!
//! Pieces, in the order the data flows:
//! [`protocol`] (who does which trial) → [`person`] (anatomy, style) → [`postures`]
//! (hand shapes per Feix grasp type, learned rest) → [`motion`] (rest, reach with
//! pre-shaping, held grasp, retract, relaxation) plus [`drift`] (the hand is never still)
//! → [`sensor`] (grid, dead band, derived columns, coarse clock) → [`annotation`]
//! (reference annotation) → GraspDB14 text via
//! [`crate::io::graspdb14::write_trial`] / [`crate::io::graspdb14::write_annotation`].
//!
//! Deterministic: every trial draws from its own stream derived from the seed and the
//! trial's key ([`rng`]), using no transcendental functions, so a seed gives the same bytes
//! on every platform and trial `k` of a plan can be generated alone ([`generate_trial`]),
//! which is what a caller with a progress bar needs.
//!
//! [`stats`] and [`realism`] (a two-sample test: can a random forest tell generated
//! windows from real ones?) measure generated against real trials for `synth-stats`.
pub mod annotation;
pub mod drift;
pub mod motion;
pub mod person;
pub mod postures;
pub mod protocol;
pub mod realism;
pub mod rng;
pub mod sensor;
pub mod stats;

use crate::io::graspdb14::{self, Annotation, AngleUnits, RecordingStart, Trial};
use person::Person;
pub use protocol::{SetupChoice, SynthSetup, TrialSpec};
use rng::Rng;

/// What to generate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SynthConfig {
    /// Number of people (subjects 1…n); the paper has 10.
    pub subjects: u32,
    /// Set-ups to generate.
    pub setup: SetupChoice,
    /// Seed of everything.
    pub seed: u64,
}

impl Default for SynthConfig {
    /// The paper's database: 10 people, both set-ups, seed 1.
    fn default() -> SynthConfig {
        SynthConfig { subjects: 10, setup: SetupChoice::Both, seed: 1 }
    }
}

/// The trials to generate, in order (person by person, uncontrolled session first as in
/// the real su04 files of 15 Sep 2014, then controlled).
#[derive(Clone, Debug, PartialEq)]
pub struct DatabasePlan {
    /// Seed of everything.
    pub seed: u64,
    /// The trials.
    pub trials: Vec<TrialSpec>,
}

impl DatabasePlan {
    /// Number of trials.
    pub fn len(&self) -> usize {
        self.trials.len()
    }

    /// True when the plan has no trials.
    pub fn is_empty(&self) -> bool {
        self.trials.is_empty()
    }
}

fn session(seed: u64, subject: u32, setup: SynthSetup) -> Vec<TrialSpec> {
    let key = match setup {
        SynthSetup::Controlled => 3,
        SynthSetup::Uncontrolled => 1,
    };
    let mut rng = Rng::for_keys(seed, &[0x5345_5353, u64::from(subject), key]);
    match setup {
        SynthSetup::Controlled => protocol::controlled_session(subject, &mut rng),
        SynthSetup::Uncontrolled => protocol::uncontrolled_session(subject, &mut rng),
    }
}

/// The full protocol for `config`: 125 controlled and 75 uncontrolled trials per person
/// (10 people: 2 000 trials, the paper's "approximately 2000 grasp motions").
pub fn plan_database(config: &SynthConfig) -> DatabasePlan {
    let mut trials = Vec::new();
    for subject in 1..=config.subjects {
        if matches!(config.setup, SetupChoice::Uncontrolled | SetupChoice::Both) {
            trials.extend(session(config.seed, subject, SynthSetup::Uncontrolled));
        }
        if matches!(config.setup, SetupChoice::Controlled | SetupChoice::Both) {
            trials.extend(session(config.seed, subject, SynthSetup::Controlled));
        }
    }
    DatabasePlan { seed: config.seed, trials }
}

/// Uncontrolled transports per person in the demo subset.
pub const DEMO_UNCONTROLLED: usize = 2;

/// People in the demo subset.
pub const DEMO_SUBJECTS: u32 = 2;

/// Grasps (Feix ids) of the demo's controlled transports, one object each (paper Table 1):
/// large diameter (bottle 8 cm), power sphere (tennis ball), writing tripod (pen), palmar
/// pinch (business card), extension type (notebook) — a power, an intermediate-like and
/// precision grasps, so the classes are told apart.
pub const DEMO_GRASPS: [u32; 5] = [1, 11, 20, 9, 18];

/// The demo subset (a few MB), chosen so every page has something to show, clustering
/// (paper §5, Fig. 7) included: subjects 1 and 2 each perform the five [`DEMO_GRASPS`] with
/// all five repetitions (25 controlled transports a person, in the order of their session),
/// plus each one's first [`DEMO_UNCONTROLLED`] uncontrolled transports: 54 trials. Clustered
/// as the paper does (controlled transport, one set per person, objects as classes), each
/// set has five classes of five trials. The trials are byte for byte those of the full
/// database of the same seed.
pub fn demo_plan(seed: u64) -> DatabasePlan {
    let mut trials = Vec::new();
    for subject in 1..=DEMO_SUBJECTS {
        trials.extend(session(seed, subject, SynthSetup::Uncontrolled).into_iter().take(DEMO_UNCONTROLLED));
        trials.extend(session(seed, subject, SynthSetup::Controlled).into_iter().filter(|t| DEMO_GRASPS.contains(&t.grasp_id)));
    }
    DatabasePlan { seed, trials }
}

/// One generated trial with its annotation and ground truth.
#[derive(Clone, Debug, PartialEq)]
pub struct SynthTrial {
    /// What was performed.
    pub spec: TrialSpec,
    /// The recording, exactly as [`graspdb14::parse_trial`] reads [`SynthTrial::trial_text`].
    pub trial: Trial,
    /// The reference annotation (placed like a person would).
    pub annotation: Annotation,
    /// The generator's exact phase boundaries: first frame (0-based) of reach, grasp,
    /// retract and the final rest.
    pub truth_frames: [usize; 4],
    /// Grasps held, in order (two after a regrasp in uncontrolled transport).
    pub grasp_ids: Vec<u32>,
    /// The trial file's text.
    pub trial_text: String,
}

impl SynthTrial {
    /// The annotation file's name (`<trial>_annot.txt`).
    pub fn annotation_name(&self) -> String {
        graspdb14::annotation_file_name(&self.trial.name)
    }

    /// The annotation file's text: [`graspdb14::write_annotation`] plus one comment line
    /// with the generator's ground truth (readers skip `#` lines).
    pub fn annotation_text(&self) -> String {
        let text = graspdb14::write_annotation(&self.annotation);
        let grasps: Vec<String> = self.grasp_ids.iter().map(|g| g.to_string()).collect();
        let [a, b, c, d] = self.truth_frames.map(|f| f + 1);
        let comment = format!(
            "# synthetic (handseg generate): grasp {}; generator switches at frames {a} {b} {c} {d}\n",
            grasps.join(" then ")
        );
        match text.split_once('\n') {
            Some((head, rest)) => format!("{head}\n{comment}{rest}"),
            None => format!("{comment}{text}"),
        }
    }
}

/// The generator's boundaries from an annotation text written by
/// [`SynthTrial::annotation_text`]: first frames (0-based) of reach, grasp, retract and the
/// final rest; `None` for other annotations (real ones).
pub fn truth_from_annotation_text(text: &str) -> Option<[usize; 4]> {
    let line = text.lines().find(|l| l.starts_with("# synthetic"))?;
    let (_, tail) = line.split_once("generator switches at frames")?;
    let v: Vec<usize> = tail.split_whitespace().filter_map(|w| w.parse().ok()).collect();
    match v[..] {
        [a, b, c, d] if a >= 1 => Some([a - 1, b - 1, c - 1, d - 1]),
        _ => None,
    }
}

/// Seconds from one person's session start to trial `spec`'s start (deterministic from
/// the plan alone, so trials can be generated in any order).
fn trial_offset_s(spec: &TrialSpec, rng: &mut Rng) -> f64 {
    let session = match spec.setup {
        SynthSetup::Uncontrolled => 0.0,
        SynthSetup::Controlled => 75.0 * 30.0 + 300.0,
    };
    session + f64::from(spec.trial - 1) * 30.0 + rng.range(0.0, 8.0)
}

/// Generates trial `index` of `plan` (`None` past the end). Independent of the other
/// trials: the same index gives the same trial whatever was generated before.
pub fn generate_trial(plan: &DatabasePlan, index: usize) -> Option<SynthTrial> {
    let spec = plan.trials.get(index)?.clone();
    let setup_key = match spec.setup {
        SynthSetup::Controlled => 3,
        SynthSetup::Uncontrolled => 1,
    };
    let mut rng = Rng::for_keys(plan.seed, &[0x5452_4941, setup_key, u64::from(spec.subject), u64::from(spec.trial)]);
    let person = Person::new(plan.seed, spec.subject);
    let motion = motion::plan_motion(&spec, &person, plan.seed, &mut rng);

    let start_s = person.session_start_s + trial_offset_s(&spec, &mut rng);
    let clock = sensor::clock(motion.truth.end_s, start_s * 1000.0, &mut rng);
    let postures: Vec<postures::Posture> = clock.sample_s.iter().map(|&t| motion.posture_at(t)).collect();
    let angles_rad = sensor::record(&postures, &mut rng);
    // The annotator and the ground truth see the movements, which run on the warped time.
    let movement_s: Vec<f64> = clock.sample_s.iter().map(|&t| motion.movement_time(t)).collect();
    let annotation = annotation::annotate(&motion, &movement_s, &mut rng);
    let truth_frames = annotation::truth_frames(&motion, &movement_s);

    let first_ms = clock.stamp_ms.first().copied().unwrap_or(0);
    let (year, month, day) = person.date;
    let recorded_at = RecordingStart {
        year,
        month,
        day,
        hour: (first_ms / 3_600_000) as u32,
        minute: (first_ms / 60_000 % 60) as u32,
        second: (first_ms % 60_000) as f64 / 1000.0,
    };
    let name = spec.file_name();
    let mut meta = graspdb14::parse_file_name(&name);
    meta.recorded_at = Some(recorded_at);
    let draft = Trial {
        name: name.clone(),
        meta,
        units: AngleUnits::Radians,
        angles_rad,
        switch: vec![1; clock.stamp_ms.len()],
        time_s: clock.stamp_ms.iter().map(|&ms| (ms - first_ms) as f64 / 1000.0).collect(),
        rate_hz: 0.0,
        dropped_samples: 0,
    };
    let trial_text = graspdb14::write_trial(&draft);
    // Read back with the database reader so rate and dropped samples are estimated the
    // same way as for real files; the text is ours, so this cannot fail.
    let trial = graspdb14::parse_trial(&name, &trial_text).ok()?;
    Some(SynthTrial { spec, trial, annotation, truth_frames, grasp_ids: motion.grasp_ids, trial_text })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_papers_protocol_gives_2000_trials() {
        let plan = plan_database(&SynthConfig::default());
        assert_eq!(plan.len(), 2000);
        let controlled = plan.trials.iter().filter(|t| t.setup == SynthSetup::Controlled).count();
        assert_eq!(controlled, 1250);
        let mut names: Vec<String> = plan.trials.iter().map(|t| t.file_name()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), 2000, "file names are unique");
        let only_c = plan_database(&SynthConfig { subjects: 2, setup: SetupChoice::Controlled, seed: 1 });
        assert_eq!(only_c.len(), 250);
    }

    #[test]
    fn demo_is_a_subset_of_the_database() {
        let demo = demo_plan(1);
        let per_person = DEMO_GRASPS.len() * protocol::REPETITIONS as usize + DEMO_UNCONTROLLED;
        assert_eq!(demo.len(), DEMO_SUBJECTS as usize * per_person);
        assert_eq!(demo.len(), 54);
        let full = plan_database(&SynthConfig { subjects: DEMO_SUBJECTS, setup: SetupChoice::Both, seed: 1 });
        for t in &demo.trials {
            assert!(full.trials.contains(t));
        }
        // Every person: each demo grasp with all its repetitions, on distinct objects (the
        // paper's classes), so the default clustering has classes of five trials.
        for subject in 1..=DEMO_SUBJECTS {
            let mine: Vec<&TrialSpec> = demo.trials.iter().filter(|t| t.subject == subject && t.setup == SynthSetup::Controlled).collect();
            assert_eq!(mine.len(), DEMO_GRASPS.len() * protocol::REPETITIONS as usize);
            for g in DEMO_GRASPS {
                let mut reps: Vec<u32> = mine.iter().filter(|t| t.grasp_id == g).map(|t| t.repetition).collect();
                reps.sort_unstable();
                assert_eq!(reps, (1..=protocol::REPETITIONS).collect::<Vec<_>>(), "subject {subject} grasp {g}");
            }
            let mut objects: Vec<u32> = mine.iter().map(|t| t.object_id).collect();
            objects.sort_unstable();
            objects.dedup();
            assert_eq!(objects.len(), DEMO_GRASPS.len(), "one object per grasp");
            assert_eq!(demo.trials.iter().filter(|t| t.subject == subject && t.setup == SynthSetup::Uncontrolled).count(), DEMO_UNCONTROLLED);
        }
    }

    #[test]
    fn same_seed_same_bytes_other_seed_other_bytes() {
        let plan = plan_database(&SynthConfig { subjects: 1, setup: SetupChoice::Both, seed: 42 });
        let a = generate_trial(&plan, 80).unwrap();
        let b = generate_trial(&plan, 80).unwrap();
        assert_eq!(a.trial_text, b.trial_text);
        assert_eq!(a.annotation_text(), b.annotation_text());
        let other = plan_database(&SynthConfig { subjects: 1, setup: SetupChoice::Both, seed: 43 });
        let c = generate_trial(&other, 80).unwrap();
        assert_ne!(a.trial_text, c.trial_text);
        assert!(generate_trial(&plan, plan.len()).is_none());
    }

    #[test]
    fn annotation_tiles_the_trial_with_five_phases() {
        let plan = plan_database(&SynthConfig { subjects: 1, setup: SetupChoice::Both, seed: 7 });
        for k in (0..plan.len()).step_by(7) {
            let t = generate_trial(&plan, k).unwrap();
            let iv = &t.annotation.intervals;
            assert_eq!(iv.len(), 5);
            assert_eq!(iv[0].start_frame, 0);
            assert_eq!(iv[4].end_frame, t.trial.n_frames());
            for w in iv.windows(2) {
                assert_eq!(w[0].end_frame, w[1].start_frame);
            }
            assert!(iv.iter().all(|i| i.end_frame >= i.start_frame + 2));
            let labels: Vec<&str> = iv.iter().map(|i| i.label.as_str()).collect();
            assert_eq!(labels[0], ".rest");
            assert!(labels[1].starts_with("reach-"));
            assert_eq!(&labels[2..], &[".grasp", "retract-opening", ".rest"]);
            let back = graspdb14::parse_annotation(&t.annotation_name(), &t.annotation_text(), Some(t.trial.n_frames())).unwrap();
            assert_eq!(back, t.annotation);
            assert_eq!(truth_from_annotation_text(&t.annotation_text()), Some(t.truth_frames));
        }
    }

    /// Summed |frame step| over the columns a person moves (derived columns left out), per
    /// frame of `trial` from `a` to `b` (mean over the steps inside; 0 when none).
    fn mean_speed(trial: &Trial, a: usize, b: usize) -> f64 {
        let n = graspdb14::N_SENSORS;
        let steps: Vec<f64> = (a + 1..b)
            .map(|f| (0..n).filter(|&c| postures::is_free(c)).map(|c| (trial.angles_rad[f * n + c] - trial.angles_rad[(f - 1) * n + c]).abs()).sum())
            .collect();
        if steps.is_empty() {
            0.0
        } else {
            steps.iter().sum::<f64>() / steps.len() as f64
        }
    }

    #[test]
    fn annotation_matches_the_generated_phases() {
        // Every trial of one person, both set-ups. The annotator (annotation.rs) marks a
        // phase begun a little after the generator's switch (the motion must be visible)
        // and done a little before it (the hand looks closed before the squeeze), ± 1.5
        // frames of cursor error: each annotated boundary lies between the neighbouring
        // switches, reach and retract starts up to 0.4 s after theirs, grasp and final-rest
        // starts up to 0.8 s before theirs. And the recording shows the phases: though the
        // hand drifts in every phase (drift.rs), it moves faster in reach or retract than
        // at rest.
        let plan = plan_database(&SynthConfig { subjects: 1, setup: SetupChoice::Both, seed: 11 });
        for k in 0..plan.len() {
            let t = generate_trial(&plan, k).unwrap();
            let n = t.trial.n_frames();
            let iv = &t.annotation.intervals;
            let annotated = [iv[1].start_frame, iv[2].start_frame, iv[3].start_frame, iv[4].start_frame];
            let truth = t.truth_frames;
            assert!(truth.windows(2).all(|w| w[0] < w[1]) && truth[3] < n, "trial {k}: switches {truth:?}");
            for i in 0..4 {
                let lo = if i == 0 { 0 } else { truth[i - 1] };
                let hi = if i == 3 { n } else { truth[i + 1] };
                assert!(lo < annotated[i] && annotated[i] < hi, "trial {k}: boundary {i} at {} outside ({lo}, {hi})", annotated[i]);
                let d = annotated[i] as i64 - truth[i] as i64;
                let (min, max) = if i % 2 == 0 { (-5, 24) } else { (-48, 5) };
                assert!((min..=max).contains(&d), "trial {k}: boundary {i} {d} frames from the switch");
            }
            let moving = mean_speed(&t.trial, truth[0], truth[1]).max(mean_speed(&t.trial, truth[2], truth[3]));
            let rest = mean_speed(&t.trial, 0, truth[0]).max(mean_speed(&t.trial, truth[3], n));
            assert!(moving > 2.0 * rest, "trial {k}: moving {moving:.4} vs rest {rest:.4} rad per frame");
        }
    }
}
