//! The recording protocol of the paper's database (paper §3, Table 1, Fig. 1): which
//! trials a person performs, in which order, with which object and grasp, and the
//! database's file names.
//!
//! - *Controlled transport* (`ex03`): the 25 grasp types of Table 1, each executed five
//!   consecutive times on its object. The order of the grasp types is shuffled per person
//!   (the paper does not give it).
//! - *Uncontrolled transport* (`ex01`): the 15 objects (ids 1–15) are presented in random
//!   order, never the same object twice in a row, each moved five times (75 transports);
//!   the person picks a grasp plausible for the object ([`plausible_grasps`]).
//! - Trial numbers (`-rad-NNN-`) count the trials of one person's session from 1, as the
//!   real names suggest (`04_ex01-rad-045-…`: the 45th transport of subject 3).
//!
//! Decision: Table 1 names a "cylinder 25mm" and a "cylinder 10mm" while the object list
//! has a small (12) and a large cylinder (13); we take 12 = 10 mm and 13 = 25 mm. The
//! "lid of jar" is the oval jar (9), "bottle at cap" the bottle cap (16).
use super::rng::Rng;

/// Recording set-up of a generated trial.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SynthSetup {
    /// `ex03`: controlled transport with a prescribed grasp (Table 1).
    Controlled,
    /// `ex01`: uncontrolled transport, the person's own grasp.
    Uncontrolled,
}

/// Which set-ups to generate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SetupChoice {
    /// Controlled transport only.
    Controlled,
    /// Uncontrolled transport only.
    Uncontrolled,
    /// Both, controlled first for each person.
    Both,
}

/// A grasp of paper Table 1: Feix taxonomy number and the object it is applied to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TableGrasp {
    /// Feix et al. grasp number (the `<grasp>` field of ex03 names).
    pub feix_id: u32,
    /// GraspDB14 object id (the `<obj>` field).
    pub object_id: u32,
}

/// Paper Table 1, in the table's reading order (left column, then right column).
pub const CONTROLLED_GRASPS: [TableGrasp; 25] = [
    TableGrasp { feix_id: 1, object_id: 3 },   // large diameter — bottle 8 cm
    TableGrasp { feix_id: 2, object_id: 13 },  // small diameter — cylinder 25 mm
    TableGrasp { feix_id: 3, object_id: 10 },  // medium wrap — bottle crate
    TableGrasp { feix_id: 10, object_id: 9 },  // power disk — lid of jar 7 cm
    TableGrasp { feix_id: 11, object_id: 1 },  // power sphere — tennis ball
    TableGrasp { feix_id: 31, object_id: 5 },  // ring — glass 6 cm
    TableGrasp { feix_id: 28, object_id: 1 },  // sphere 3 finger — tennis ball
    TableGrasp { feix_id: 18, object_id: 11 }, // extension type — notebook
    TableGrasp { feix_id: 26, object_id: 1 },  // sphere 4 finger — tennis ball
    TableGrasp { feix_id: 9, object_id: 8 },   // palmar pinch — business card
    TableGrasp { feix_id: 33, object_id: 1 },  // inferior pincer — tennis ball
    TableGrasp { feix_id: 8, object_id: 12 },  // prismatic 2 finger — cylinder 10 mm
    TableGrasp { feix_id: 14, object_id: 16 }, // tripod — bottle at cap 3 cm
    TableGrasp { feix_id: 7, object_id: 12 },  // prismatic 3 finger — cylinder 10 mm
    TableGrasp { feix_id: 27, object_id: 1 },  // quadpod — tennis ball
    TableGrasp { feix_id: 6, object_id: 12 },  // prismatic 4 finger — cylinder 10 mm
    TableGrasp { feix_id: 13, object_id: 1 },  // precision sphere — tennis ball
    TableGrasp { feix_id: 20, object_id: 2 },  // writing tripod — pen
    TableGrasp { feix_id: 17, object_id: 13 }, // index finger extension — cylinder 25 mm
    TableGrasp { feix_id: 4, object_id: 13 },  // abducted thumb — cylinder 25 mm
    TableGrasp { feix_id: 15, object_id: 10 }, // fixed hook — bottle crate
    TableGrasp { feix_id: 30, object_id: 11 }, // palmar — notebook
    TableGrasp { feix_id: 16, object_id: 8 },  // lateral — business card
    TableGrasp { feix_id: 32, object_id: 13 }, // ventral — cylinder 25 mm
    TableGrasp { feix_id: 22, object_id: 11 }, // parallel extension — notebook
];

/// Objects of uncontrolled transport: ids 1–15 (paper §3: "15 different objects").
pub const UNCONTROLLED_OBJECTS: [u32; 15] = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15];

/// Repetitions per grasp (controlled) and transports per object (uncontrolled), paper §3.
pub const REPETITIONS: u32 = 5;

/// Grasps (Feix ids) a person plausibly chooses for an object in uncontrolled transport,
/// with relative weights (most likely first). Our judgement from object size and shape
/// and Feix et al.'s examples; every id has a posture in [`super::postures`].
pub fn plausible_grasps(object_id: u32) -> &'static [(u32, f64)] {
    match object_id {
        1 => &[(11, 4.0), (13, 2.0), (26, 1.0), (28, 1.0), (27, 1.0), (33, 0.5)], // ball
        2 => &[(8, 3.0), (9, 2.0), (14, 1.0), (20, 1.0), (7, 1.0)],               // pen
        3 => &[(1, 4.0), (3, 1.0), (4, 1.0)],                                     // bottle
        4 => &[(3, 2.0), (1, 2.0), (15, 1.0), (31, 1.0)],                         // mug
        5 => &[(31, 2.0), (1, 2.0), (3, 1.0), (13, 0.5)],                         // glass
        6 => &[(18, 2.0), (22, 2.0), (10, 1.0), (13, 1.0)],                       // bowl
        7 => &[(27, 2.0), (13, 2.0), (11, 1.0), (26, 1.0), (14, 1.0)],            // cube
        8 => &[(9, 3.0), (16, 2.0)],                                              // business card
        9 => &[(10, 2.0), (1, 2.0), (13, 1.0)],                                   // oval jar
        10 => &[(15, 3.0), (3, 2.0)],                                             // bottle crate
        11 => &[(18, 2.0), (22, 2.0), (30, 1.0)],                                 // notebook
        12 => &[(8, 2.0), (7, 2.0), (6, 1.0), (9, 1.0)],                          // small cylinder
        13 => &[(2, 3.0), (4, 1.0), (17, 1.0), (3, 1.0)],                         // large cylinder
        14 => &[(18, 2.0), (22, 2.0), (30, 1.0)],                                 // carton lying
        15 => &[(22, 2.0), (18, 1.0), (1, 1.0)],                                  // carton standing
        16 => &[(14, 2.0), (27, 1.0)],                                            // bottle cap
        _ => &[(11, 1.0)],
    }
}

/// One trial of the plan: who does what, in which position of the session.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TrialSpec {
    /// Set-up.
    pub setup: SynthSetup,
    /// Subject (person) number, 1-based (`suNN`).
    pub subject: u32,
    /// Trial number within the person's session of this set-up, 1-based (`-rad-NNN-`).
    pub trial: u32,
    /// GraspDB14 object id.
    pub object_id: u32,
    /// Feix grasp actually performed (prescribed in ex03, chosen in ex01).
    pub grasp_id: u32,
    /// Repetition of this grasp (ex03) or transport of this object (ex01), 1…5.
    pub repetition: u32,
}

impl TrialSpec {
    /// The database's file name, e.g. `01_11_ex03-rad-004-grasp-su04.txt` or
    /// `04_ex01-rad-045-grasp-su03.txt` (zero-padded like the real names).
    pub fn file_name(&self) -> String {
        match self.setup {
            SynthSetup::Controlled => format!(
                "{:02}_{:02}_ex03-rad-{:03}-grasp-su{:02}.txt",
                self.object_id, self.grasp_id, self.trial, self.subject
            ),
            SynthSetup::Uncontrolled => format!(
                "{:02}_ex01-rad-{:03}-grasp-su{:02}.txt",
                self.object_id, self.trial, self.subject
            ),
        }
    }
}

/// The controlled session of one person: the 25 Table 1 grasps in a shuffled order,
/// each five consecutive times (125 trials).
pub fn controlled_session(subject: u32, rng: &mut Rng) -> Vec<TrialSpec> {
    let mut order: Vec<TableGrasp> = CONTROLLED_GRASPS.to_vec();
    rng.shuffle(&mut order);
    let mut out = Vec::with_capacity(order.len() * REPETITIONS as usize);
    for g in order {
        for rep in 1..=REPETITIONS {
            out.push(TrialSpec {
                setup: SynthSetup::Controlled,
                subject,
                trial: out.len() as u32 + 1,
                object_id: g.object_id,
                grasp_id: g.feix_id,
                repetition: rep,
            });
        }
    }
    out
}

/// An order of `counts[i]` presentations of object `i` with no object twice in a row:
/// each step draws among the allowed objects in proportion to their remaining count and
/// takes the last remaining object first when it would otherwise be stranded (it must
/// then alternate with the rest). Always succeeds when no count exceeds the others' sum
/// plus one, as for 15 × 5.
fn no_repeat_order(counts: &[u32], rng: &mut Rng) -> Vec<usize> {
    let mut left: Vec<u32> = counts.to_vec();
    let total: u32 = left.iter().sum();
    let mut out: Vec<usize> = Vec::with_capacity(total as usize);
    for _ in 0..total {
        let remaining: u32 = left.iter().sum();
        let prev = out.last().copied();
        // An object holding more than half of what remains must be taken now if allowed.
        let forced = left
            .iter()
            .enumerate()
            .find(|&(i, &c)| Some(i) != prev && 2 * c > remaining)
            .map(|(i, _)| i);
        let pick = match forced {
            Some(i) => i,
            None => {
                let weights: Vec<f64> = left
                    .iter()
                    .enumerate()
                    .map(|(i, &c)| if Some(i) == prev { 0.0 } else { f64::from(c) })
                    .collect();
                if weights.iter().all(|&w| w == 0.0) {
                    break; // only the previous object is left: impossible counts
                }
                rng.weighted(&weights)
            }
        };
        left[pick] -= 1;
        out.push(pick);
    }
    out
}

/// The uncontrolled session of one person: 15 objects × 5 transports in random order,
/// never the same object twice in a row, each with a plausible grasp (75 trials).
pub fn uncontrolled_session(subject: u32, rng: &mut Rng) -> Vec<TrialSpec> {
    let counts = [REPETITIONS; UNCONTROLLED_OBJECTS.len()];
    let order = no_repeat_order(&counts, rng);
    let mut seen = [0u32; UNCONTROLLED_OBJECTS.len()];
    let mut out = Vec::with_capacity(order.len());
    for (k, &i) in order.iter().enumerate() {
        let object_id = UNCONTROLLED_OBJECTS[i];
        seen[i] += 1;
        let options = plausible_grasps(object_id);
        let weights: Vec<f64> = options.iter().map(|&(_, w)| w).collect();
        let grasp_id = options[rng.weighted(&weights)].0;
        out.push(TrialSpec {
            setup: SynthSetup::Uncontrolled,
            subject,
            trial: k as u32 + 1,
            object_id,
            grasp_id,
            repetition: seen[i],
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::postures::grasp_posture_delta;

    #[test]
    fn table_one_has_25_distinct_grasps_on_11_objects() {
        let mut ids: Vec<u32> = CONTROLLED_GRASPS.iter().map(|g| g.feix_id).collect();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), 25);
        let mut objects: Vec<u32> = CONTROLLED_GRASPS.iter().map(|g| g.object_id).collect();
        objects.sort_unstable();
        objects.dedup();
        // paper §6.3: the controlled excerpt covers 11 objects (classes).
        assert_eq!(objects, vec![1, 2, 3, 5, 8, 9, 10, 11, 12, 13, 16]);
        // The real trial 01_11_ex03: ball with power sphere.
        assert!(CONTROLLED_GRASPS.contains(&TableGrasp { feix_id: 11, object_id: 1 }));
    }

    #[test]
    fn every_plausible_grasp_has_a_posture() {
        for obj in 1..=16 {
            for &(g, w) in plausible_grasps(obj) {
                assert!(w > 0.0);
                assert!(grasp_posture_delta(g).is_some(), "object {obj} grasp {g}");
            }
        }
    }

    #[test]
    fn controlled_session_is_25_grasps_times_5_consecutive() {
        let mut rng = Rng::new(11);
        let s = controlled_session(3, &mut rng);
        assert_eq!(s.len(), 125);
        for (k, block) in s.chunks(5).enumerate() {
            assert!(block.iter().all(|t| t.grasp_id == block[0].grasp_id));
            assert_eq!(block.iter().map(|t| t.repetition).collect::<Vec<_>>(), vec![1, 2, 3, 4, 5]);
            assert_eq!(block[0].trial, 5 * k as u32 + 1);
        }
        let mut ids: Vec<u32> = s.iter().map(|t| t.grasp_id).collect();
        ids.dedup();
        assert_eq!(ids.len(), 25, "each grasp type in one block of five");
    }

    #[test]
    fn uncontrolled_session_never_repeats_an_object_and_moves_each_five_times() {
        for seed in 0..200 {
            let mut rng = Rng::new(seed);
            let s = uncontrolled_session(1, &mut rng);
            assert_eq!(s.len(), 75, "seed {seed}");
            for w in s.windows(2) {
                assert_ne!(w[0].object_id, w[1].object_id, "seed {seed}");
            }
            for obj in UNCONTROLLED_OBJECTS {
                let reps: Vec<u32> = s.iter().filter(|t| t.object_id == obj).map(|t| t.repetition).collect();
                assert_eq!(reps, vec![1, 2, 3, 4, 5], "seed {seed} object {obj}");
            }
            for t in &s {
                assert!(plausible_grasps(t.object_id).iter().any(|&(g, _)| g == t.grasp_id));
            }
        }
    }

    #[test]
    fn no_repeat_order_handles_a_dominant_object() {
        let mut rng = Rng::new(5);
        let o = no_repeat_order(&[3, 1, 1], &mut rng);
        assert_eq!(o.len(), 5);
        assert_eq!(o.iter().filter(|&&i| i == 0).count(), 3);
        for w in o.windows(2) {
            assert_ne!(w[0], w[1]);
        }
    }

    #[test]
    fn file_names_match_the_database() {
        let c = TrialSpec { setup: SynthSetup::Controlled, subject: 4, trial: 4, object_id: 1, grasp_id: 11, repetition: 4 };
        assert_eq!(c.file_name(), "01_11_ex03-rad-004-grasp-su04.txt");
        let u = TrialSpec { setup: SynthSetup::Uncontrolled, subject: 3, trial: 45, object_id: 4, grasp_id: 3, repetition: 2 };
        assert_eq!(u.file_name(), "04_ex01-rad-045-grasp-su03.txt");
        let meta = crate::io::graspdb14::parse_file_name(&c.file_name());
        assert_eq!((meta.object_id, meta.grasp_id, meta.subject, meta.trial), (Some(1), Some(11), Some(4), Some(4)));
    }
}
