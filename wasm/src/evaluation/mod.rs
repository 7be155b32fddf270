//! Scoring: the paper §6.2 measures, the scoreboard, the sweep, the SSSM view.
pub mod evaluate;
pub mod measures;
pub mod scoreboard;
pub mod sweep;
pub mod view;
