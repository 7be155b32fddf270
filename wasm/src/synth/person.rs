//! A recorded person: anatomy and glove fit (rest-posture offsets, amplitudes) and motion
//! style (speed, pre-shaping, hesitation, pauses), drawn once per subject from the seed.
//!
//! The spread of the rest offsets is learned from the real trials
//! ([`REST_PERSON_SD_RAD`]); the style ranges are our judgement, chosen so that phase
//! durations cover the real trials' (reach 0.7–1.1 s, grasp 1.2–1.4 s, retract
//! 1.1–1.5 s at 60 Hz in `01_11_ex03` and `04_ex01`) with room on both sides.
use super::postures::{self, is_free, Posture, REST_MEAN_RAD, REST_PERSON_SD_RAD};
use super::rng::Rng;
use crate::io::graspdb14::N_SENSORS;

/// One synthetic subject.
#[derive(Clone, Debug, PartialEq)]
pub struct Person {
    /// Subject number (1-based).
    pub subject: u32,
    /// This person's flat hand on the table (rad, derived columns completed).
    pub rest_rad: Posture,
    /// Scale of the grasp deltas (hand size, glove gain): thumb, fingers, spread.
    pub amplitude: [f64; 3],
    /// Speed factor: phase durations are divided by it (0.8 slow … 1.25 fast).
    pub speed: f64,
    /// How much this person over-opens the hand while reaching (0.4 … 1.5).
    pub overopen: f64,
    /// Probability of a hesitation before the hand closes on the object.
    pub hesitation_p: f64,
    /// Typical duration of holding and transporting the object (s).
    pub hold_s: f64,
    /// Typical rest before the reach starts (s).
    pub rest_before_s: f64,
    /// Typical rest after the retract ends (s).
    pub rest_after_s: f64,
    /// Recording day of the person's sessions: (year, month, day).
    pub date: (i32, u32, u32),
    /// Session start, seconds after midnight.
    pub session_start_s: f64,
    /// Scale of this person's small random motion ([`super::drift`]): 0.5 steady … 1.3.
    pub steadiness: f64,
}

impl Person {
    /// Person `subject` of the database generated from `seed`.
    pub fn new(seed: u64, subject: u32) -> Person {
        let mut rng = Rng::for_keys(seed, &[0x5045_5253, u64::from(subject)]);
        let mut rest = REST_MEAN_RAD;
        for c in 0..N_SENSORS {
            if is_free(c) {
                rest[c] += rng.gauss(0.0, REST_PERSON_SD_RAD[c]);
            }
        }
        postures::complete(&mut rest);
        let amplitude = [
            rng.gauss(1.0, 0.08).clamp(0.8, 1.2),
            rng.gauss(1.0, 0.08).clamp(0.8, 1.2),
            rng.gauss(1.0, 0.15).clamp(0.6, 1.4),
        ];
        // Recording days of the real files: 12 and 15 Sep, 28 Nov 2014.
        let month = 9 + rng.below(3) as u32;
        let day = 1 + rng.below(28) as u32;
        Person {
            subject,
            rest_rad: rest,
            amplitude,
            speed: rng.range(0.8, 1.25),
            overopen: rng.range(0.4, 1.5),
            hesitation_p: rng.range(0.05, 0.3),
            hold_s: rng.range(0.8, 1.28),
            rest_before_s: rng.range(0.15, 0.45),
            rest_after_s: rng.range(0.5, 1.0),
            date: (2014, month, day),
            session_start_s: rng.range(7.5 * 3600.0, 13.0 * 3600.0),
            steadiness: rng.range(0.5, 1.3),
        }
    }

    /// This person's rest offset for column `c` from the mean rest (rad).
    pub fn rest_offset(&self, c: usize) -> f64 {
        self.rest_rad[c] - REST_MEAN_RAD[c]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn persons_differ_and_repeat() {
        let a = Person::new(1, 1);
        assert_eq!(a, Person::new(1, 1));
        let b = Person::new(1, 2);
        assert_ne!(a.rest_rad, b.rest_rad);
        assert_ne!(a, Person::new(2, 1));
    }

    #[test]
    fn rest_offsets_have_the_learned_spread() {
        // T-MCPJ varies most between real subjects (sd 0.24 rad), T-IPJ least.
        let people: Vec<Person> = (1..=400).map(|s| Person::new(9, s)).collect();
        let sd = |c: usize| {
            let v: Vec<f64> = people.iter().map(|p| p.rest_offset(c)).collect();
            let m = v.iter().sum::<f64>() / v.len() as f64;
            (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / v.len() as f64).sqrt()
        };
        assert!((sd(1) - 0.24).abs() < 0.03, "{}", sd(1));
        assert!((sd(2) - 0.02).abs() < 0.005, "{}", sd(2));
    }
}
