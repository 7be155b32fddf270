//! Bytes ↔ records: GraspDB14 trials and annotations, annotation formats, one XML reader.
pub mod annotation_io;
pub mod graspdb14;
pub(crate) mod xml;
