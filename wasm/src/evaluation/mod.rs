//! Scoring, above the pipeline it calls (paper §6.1–6.2; docs/method.md §5): the measures
//! — overlap union ratio, cut localisation, number of cuts — and their pooling into paper
//! Table 2 ([`measures`]), a trial segmented and scored against its annotation
//! ([`evaluate`]), the one scorer of the method comparison ([`scoreboard`]), the parameter
//! sweep of paper §6.1 / Fig. 3 ([`sweep`]) and what the browser's SSSM view shows of a
//! segmentation ([`view`]).
pub mod evaluate;
pub mod measures;
pub mod scoreboard;
pub mod sweep;
pub mod view;
