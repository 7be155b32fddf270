//! Clustering (paper §5, §6.3) on generated sets with known classes: two generated people,
//! the paper's excerpt of controlled transport (11 objects × 5 trials each, one grasp per
//! object), segmented by the pipeline's default method, clustered per person.
use handseg::cluster::input::{prepare_trial, PreparedTrial, SegmentSource};
use handseg::cluster::measures::{class_cluster_matrix, score_set};
use handseg::cluster::sets::ClassKey;
use handseg::cluster::{cluster_set, ClusterParams, CrossSearch, Criterion, SegmentedTrial};
use handseg::kinematics::hand_model::HandModel;
use handseg::pipeline::Params;
use handseg::synth::{generate_trial, plan_database, SetupChoice, SynthConfig};
use std::collections::BTreeMap;

/// Per subject: the prepared trials and their object classes.
fn generated_sets() -> BTreeMap<u32, (Vec<PreparedTrial>, Vec<u32>)> {
    let plan = plan_database(&SynthConfig { subjects: 2, setup: SetupChoice::Controlled, seed: 1 });
    // The excerpt: per person and object the trials of the smallest Feix id.
    let mut grasp_of: BTreeMap<(u32, u32), u32> = BTreeMap::new();
    for t in &plan.trials {
        let g = grasp_of.entry((t.subject, t.object_id)).or_insert(t.grasp_id);
        *g = (*g).min(t.grasp_id);
    }
    let model = HandModel::graspdb14_default();
    let params = Params::default();
    let mut sets: BTreeMap<u32, (Vec<PreparedTrial>, Vec<u32>)> = BTreeMap::new();
    for (k, spec) in plan.trials.iter().enumerate() {
        if grasp_of[&(spec.subject, spec.object_id)] != spec.grasp_id {
            continue;
        }
        let g = generate_trial(&plan, k).unwrap();
        let prepared = prepare_trial(&g.trial, Some(&g.annotation), &model, &params, SegmentSource::Computed).unwrap();
        let set = sets.entry(spec.subject).or_default();
        set.0.push(prepared);
        set.1.push(ClassKey::Object.class_of(&g.trial.meta).unwrap());
    }
    sets
}

#[test]
fn generated_people_cluster_by_object() {
    let sets = generated_sets();
    assert_eq!(sets.len(), 2);
    let offsets = Params::default().offsets().to_vec();
    for (subject, (trials, classes)) in &sets {
        assert_eq!(trials.len(), 55, "11 objects × 5 trials");
        let views: Vec<SegmentedTrial> = trials.iter().map(|t| t.view()).collect();
        for criterion in [Criterion::Area, Criterion::Path] {
            let params = ClusterParams { criterion, ..ClusterParams::default() };
            let r = cluster_set(&views, &offsets, &params).unwrap();
            let s = score_set(&r.trial_cluster, classes).unwrap();
            eprintln!("su{subject:02} {criterion:?}: {s:?}");
            // Known classes: the trials that are grouped are grouped by object.
            assert_eq!(s.classes, 11);
            assert!(s.purity >= 0.9 && s.precision >= 0.85, "su{subject:02} {criterion:?}: {s:?}");
            assert!(s.found >= 25 && s.f1 >= 0.75 && s.ari > 0.3, "su{subject:02} {criterion:?}: {s:?}");
            assert!((8..=16).contains(&s.clusters), "su{subject:02} {criterion:?}: {s:?}");
            // Every cluster of the Fig. 7 matrix holds mostly its majority class.
            let m = class_cluster_matrix(&r.trial_cluster, classes).unwrap();
            let n_cols = m.clusters.len();
            for (col, &major) in m.majority.iter().enumerate() {
                let row = m.classes.iter().position(|&c| c == major).unwrap();
                assert!(2 * m.counts[row * n_cols + col] > m.cluster_trials[col] || m.cluster_trials[col] < 2);
            }
            // All rests of all trials are one segment cluster: the first id of every sequence.
            let rest = r.sequences[0][0];
            let with_rest = r.sequences.iter().filter(|q| q.first() == Some(&rest)).count();
            assert!(with_rest >= 50, "su{subject:02} {criterion:?}: {with_rest} of 55 start in the rest cluster");
        }
    }
    // The paper's kd-tree search finds exactly the same cells on a generated person.
    let (trials, _) = &sets[&1];
    let views: Vec<SegmentedTrial> = trials.iter().map(|t| t.view()).collect();
    let p = ClusterParams { criterion: Criterion::Area, ..ClusterParams::default() };
    let blocks = cluster_set(&views, &offsets, &p).unwrap();
    let kd = cluster_set(&views, &offsets, &ClusterParams { search: CrossSearch::KdTree, ..p }).unwrap();
    assert_eq!(kd, blocks);
}
