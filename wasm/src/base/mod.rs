//! The base layer: the small shared things every other layer may use, depending on
//! nothing in the crate — frame intervals and their one convention ([`interval`]), cuts and
//! the overlap reading by which segmentations are compared (paper §6.2, [`cuts`]), a centred
//! moving average ([`smooth`]), and the counting allocator the two faces install for the
//! benchmarks ([`heap`]).
pub mod cuts;
pub mod heap;
pub mod interval;
pub mod smooth;
