//! The hand model (forward kinematics) and the feature points (paper §4.1).
pub mod features;
pub mod hand_model;
