//! From joint angles to the points the method compares (paper §4.1, Fig. 4; docs/method.md
//! §2): the GraspDB14 hand model and its forward kinematics ([`hand_model`]), the 15-D
//! feature points of the thumb tip and the four DIP joints, and their time stacking
//! ([`features`]).
pub mod features;
pub mod hand_model;
