//! The algorithms, as plain functions over a [`Model`](crate::Model) and a
//! [`Data`](crate::Data). Each checks its arguments' sizes at the door and
//! writes its results into the data.

mod aba;
mod center_of_mass;
mod crba;
mod energy;
mod frames;
mod kinematics;
mod point_kinematics;
mod rnea;
mod rnea_derivatives;
mod rnea_velocity_hessian;

pub use aba::{aba, aba_with_forces};
pub use center_of_mass::{center_of_mass, jacobian_center_of_mass};
pub use crba::crba;
pub use energy::{kinetic_energy, potential_energy};
pub use frames::{
    FrameKinematics, frame_jacobian, frame_kinematics, frame_placement, update_frame_placements,
};
pub use kinematics::{forward_kinematics, forward_kinematics_va};
pub use point_kinematics::{PointKinematics, point_jacobian, point_kinematics};
pub use rnea::{gravity_torques, nonlinear_effects, rnea, rnea_with_forces};
pub use rnea_derivatives::rnea_derivatives;
pub use rnea_velocity_hessian::rnea_velocity_hessian;
