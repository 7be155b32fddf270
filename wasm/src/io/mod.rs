//! Bytes ↔ records (paper §3; docs/formats.md): GraspDB14 file names, trials and
//! `_annot.txt` annotations ([`graspdb14`]), named annotation sets in the GraspDB14, JSON,
//! CSV and ELAN `.eaf` formats ([`annotation_io`]), and the one XML reader that `.eaf` and
//! the `.xmlskel` skeleton share (`xml`), MATLAB MAT v5 files ([`mat`]) and the recordings
//! read from them and from CSV/TSV logs ([`recording`]). Every reader refuses bad input with
//! an error naming file, line (or variable) and problem, never a panic.
pub mod annotation_io;
pub mod graspdb14;
pub mod mat;
pub mod recording;
pub(crate) mod xml;
