//! Which trials form which sets (paper §6.3: "divided into ten sets based on the test
//! person", each class an object), the one selection both the command line
//! (`handseg cluster`) and the browser's clustering page use.
//!
//! [`choose_sets`] filters the trials (set-up, person, object), leaves out those without a
//! person or a class, keeps the paper's excerpt if asked ([`excerpt`]: per person and
//! object the trials of one grasp) and groups the rest by person ([`sets_by_subject`]) or
//! into one set. Trials keep the order given (the command line reads a directory sorted
//! by name; pass them sorted the same way).
use crate::io::graspdb14::{Setup, TrialMeta};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// What a trial's class is (paper §6.3: "each class in this section represents an object").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ClassKey {
    /// The GraspDB14 object id (the paper's classes).
    #[default]
    Object,
    /// The Feix grasp id (controlled transport only).
    Grasp,
}

impl ClassKey {
    /// The class of a trial, `None` when its name does not carry one.
    pub fn class_of(self, meta: &TrialMeta) -> Option<u32> {
        match self {
            ClassKey::Object => meta.object_id,
            ClassKey::Grasp => meta.grasp_id,
        }
    }
}

/// Which set-ups a selection takes (`all` or one set-up, named as the browser names them).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SetupFilter {
    /// Every set-up.
    #[default]
    All,
    /// Controlled transport (ex03).
    Controlled,
    /// Uncontrolled transport (ex01).
    Uncontrolled,
    /// Single actions (ex02).
    SingleAction,
    /// Calibration streams.
    Calibration,
    /// Names that follow none of the database's patterns.
    Unknown,
}

impl SetupFilter {
    /// True when a trial of `setup` passes.
    pub fn admits(self, setup: Setup) -> bool {
        match self {
            SetupFilter::All => true,
            SetupFilter::Controlled => setup == Setup::Controlled,
            SetupFilter::Uncontrolled => setup == Setup::Uncontrolled,
            SetupFilter::SingleAction => setup == Setup::SingleAction,
            SetupFilter::Calibration => setup == Setup::Calibration,
            SetupFilter::Unknown => setup == Setup::Unknown,
        }
    }
}

/// How the chosen trials are grouped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Grouping {
    /// One set per person (the paper's).
    #[default]
    Person,
    /// All chosen trials as one set.
    One,
}

/// Which trials to cluster and how to group them (serde: every field defaulted).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct SetChoice {
    /// Set-ups taken (default all).
    pub setup: SetupFilter,
    /// Only this person (`None`: all).
    pub subject: Option<u32>,
    /// Only this object (`None`: all).
    pub object: Option<u32>,
    /// Per person and object only the trials of the smallest grasp id ([`excerpt`]).
    pub excerpt: bool,
    /// One set per person or one set.
    pub grouping: Grouping,
    /// What a trial's class is.
    pub class: ClassKey,
}

/// One chosen set.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ChosenSet {
    /// The person of the set; `None` for [`Grouping::One`].
    pub subject: Option<u32>,
    /// The set's trials: indices into the trials given, in the order given.
    pub members: Vec<usize>,
    /// The class of each member ([`ClassKey::class_of`]).
    pub classes: Vec<u32>,
}

/// The sets of a selection.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ChosenSets {
    /// The sets, by person ascending.
    pub sets: Vec<ChosenSet>,
    /// Trials that passed the filters but were left out for want of a person or a class.
    pub left: usize,
}

/// The sets of `choice` over the trials `metas` (module docs).
pub fn choose_sets(metas: &[&TrialMeta], choice: &SetChoice) -> ChosenSets {
    let mut left = 0;
    let mut picked: Vec<usize> = Vec::new();
    for (t, m) in metas.iter().enumerate() {
        if !choice.setup.admits(m.setup)
            || choice.subject.is_some_and(|s| m.subject != Some(s))
            || choice.object.is_some_and(|o| m.object_id != Some(o))
        {
            continue;
        }
        if m.subject.is_none() || choice.class.class_of(m).is_none() {
            left += 1;
            continue;
        }
        picked.push(t);
    }
    if choice.excerpt {
        let chosen: Vec<&TrialMeta> = picked.iter().map(|&t| metas[t]).collect();
        picked = excerpt(&chosen).into_iter().map(|k| picked[k]).collect();
    }
    let class = |t: usize| choice.class.class_of(metas[t]).unwrap_or(0);
    let sets = match choice.grouping {
        Grouping::Person => {
            let chosen: Vec<&TrialMeta> = picked.iter().map(|&t| metas[t]).collect();
            sets_by_subject(&chosen)
                .into_iter()
                .map(|(subject, ks)| {
                    let members: Vec<usize> = ks.into_iter().map(|k| picked[k]).collect();
                    ChosenSet { subject: Some(subject), classes: members.iter().map(|&t| class(t)).collect(), members }
                })
                .collect()
        }
        Grouping::One if picked.is_empty() => Vec::new(),
        Grouping::One => vec![ChosenSet { subject: None, classes: picked.iter().map(|&t| class(t)).collect(), members: picked }],
    };
    ChosenSets { sets, left }
}

/// Paper §6.3's excerpt: per person and object, the trials of one grasp (the smallest Feix
/// id recorded for that object by that person; a trial without a grasp id counts as the
/// smallest). Returns the indices into `metas` kept, in order.
pub fn excerpt(metas: &[&TrialMeta]) -> Vec<usize> {
    let mut first: BTreeMap<(Option<u32>, Option<u32>), Option<u32>> = BTreeMap::new();
    for m in metas {
        let g = first.entry((m.subject, m.object_id)).or_insert(m.grasp_id);
        *g = (*g).min(m.grasp_id);
    }
    (0..metas.len()).filter(|&t| first.get(&(metas[t].subject, metas[t].object_id)) == Some(&metas[t].grasp_id)).collect()
}

/// The trials (indices into `metas`) of each set, keyed by subject (paper §6.3: "divided
/// into ten sets based on the test person"); trials without a subject are left out.
pub fn sets_by_subject(metas: &[&TrialMeta]) -> BTreeMap<u32, Vec<usize>> {
    let mut sets: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
    for (t, m) in metas.iter().enumerate() {
        if let Some(s) = m.subject {
            sets.entry(s).or_default().push(t);
        }
    }
    sets
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::graspdb14::parse_file_name;

    #[test]
    fn classes_and_sets_from_file_names() {
        let names = [
            "01_11_ex03-rad-004-grasp-su04.txt",
            "03_01_ex03-rad-001-grasp-su02.txt",
            "01_28_ex03-rad-002-grasp-su04.txt",
            "00_calib-rad-su01.txt",
        ];
        let metas: Vec<TrialMeta> = names.iter().map(|n| parse_file_name(n)).collect();
        assert_eq!(ClassKey::Object.class_of(&metas[0]), Some(1));
        assert_eq!(ClassKey::Grasp.class_of(&metas[0]), Some(11));
        assert_eq!(ClassKey::Object.class_of(&metas[3]), None);
        let refs: Vec<&TrialMeta> = metas.iter().collect();
        let sets = sets_by_subject(&refs);
        assert_eq!(sets.into_iter().collect::<Vec<_>>(), vec![(1, vec![3]), (2, vec![1]), (4, vec![0, 2])]);
    }

    #[test]
    fn choose_sets_filters_excerpts_and_groups() {
        let names = [
            "01_11_ex03-rad-004-grasp-su04.txt",
            "03_01_ex03-rad-001-grasp-su02.txt",
            "01_28_ex03-rad-002-grasp-su04.txt",
            "00_calib-rad-su01.txt",
            "01_05_ex03-rad-001-grasp-su04.txt",
            "01_ex01-rad-002-grasp-su01.txt",
            "x.txt",
        ];
        let metas: Vec<TrialMeta> = names.iter().map(|n| parse_file_name(n)).collect();
        let refs: Vec<&TrialMeta> = metas.iter().collect();
        let set = |subject: Option<u32>, members: Vec<usize>, classes: Vec<u32>| ChosenSet { subject, members, classes };
        // Everything: the calibration stream and the unnamed trial have no class.
        let all = choose_sets(&refs, &SetChoice::default());
        assert_eq!(all.left, 2);
        assert_eq!(all.sets, vec![set(Some(1), vec![5], vec![1]), set(Some(2), vec![1], vec![3]), set(Some(4), vec![0, 2, 4], vec![1, 1, 1])]);
        // Controlled only, the excerpt: su04 keeps grasp 5 of object 1.
        let c = SetChoice { setup: SetupFilter::Controlled, excerpt: true, ..SetChoice::default() };
        let chosen = choose_sets(&refs, &c);
        assert_eq!(chosen.left, 0);
        assert_eq!(chosen.sets, vec![set(Some(2), vec![1], vec![3]), set(Some(4), vec![4], vec![1])]);
        assert_eq!(excerpt(&refs[..3]), vec![0, 1]);
        // One set, by grasp, person 4 only.
        let c = SetChoice { subject: Some(4), grouping: Grouping::One, class: ClassKey::Grasp, ..SetChoice::default() };
        assert_eq!(choose_sets(&refs, &c).sets, vec![set(None, vec![0, 2, 4], vec![11, 28, 5])]);
        // Object filter; the ex01 trial has no grasp id, so by grasp it is left out.
        let c = SetChoice { object: Some(1), class: ClassKey::Grasp, ..SetChoice::default() };
        let chosen = choose_sets(&refs, &c);
        assert_eq!((chosen.left, chosen.sets.len()), (1, 1));
        // Serde: every field defaulted, kebab-case values.
        let c: SetChoice = serde_json::from_str(r#"{"setup": "single-action", "grouping": "one", "class": "grasp", "subject": 3}"#).unwrap();
        assert_eq!((c.setup, c.grouping, c.class, c.subject, c.excerpt), (SetupFilter::SingleAction, Grouping::One, ClassKey::Grasp, Some(3), false));
    }
}
