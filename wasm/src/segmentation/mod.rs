//! The paper's method (paper §4.2–4.3): neighbours, SSSM, contours and segments, SSSM image.
pub mod neighbours;
pub mod raster;
pub mod segment;
pub mod sssm;
pub mod method;
