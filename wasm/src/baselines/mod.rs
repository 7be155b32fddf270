//! The baselines the paper's method is compared with.
pub mod speed;
pub mod voegele;
