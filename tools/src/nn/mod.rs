//! The learned outer controller's training and evaluation (`cyb-nn`, docs/nn.md): randomised
//! missions, demonstrations flown in the SITL, the fit, the policy file, and the comparison with
//! MPCTC and geometric on the reference missions.

pub mod dataset;
pub mod evaluation;
pub mod fit;
pub mod missions;
