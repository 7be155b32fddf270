//! The base layer: the small shared types every other layer may use.
pub mod interval;
pub mod cuts;
pub mod heap;
