//! The baselines the paper's method is compared with (paper Table 2; docs/baselines.md),
//! one file each behind the interface of [`crate::segmentation::method`]: Vögele et al.'s
//! region growing on the same neighbour sets ([`voegele`]) and a fingertip speed threshold
//! on the same feature points ([`speed`]). A new method is a new file here plus its arm in
//! the pipeline's dispatch.
pub mod speed;
pub mod voegele;
