//! The paper's method (paper §4.2–4.3; docs/method.md §4): fixed-radius neighbour sets
//! ([`neighbours`], the only kiddo user), the SSSM from full lists or banded with its
//! monotone contours ([`sssm`]), candidates, merges and reprojection from the contours to
//! the segments ([`segment`]) with the border refinement, the still merge and the stillness of a
//! stretch of frames beyond the paper ([`refine`], [`still`], [`spread`]), the
//! SSSM as an image (paper Fig. 2, [`raster`]), and the one
//! interface every segmentation method implements ([`method`]).
pub mod method;
pub mod neighbours;
pub mod raster;
pub mod refine;
pub mod segment;
pub mod spread;
pub mod sssm;
pub mod still;
