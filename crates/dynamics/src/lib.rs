//! Rigid-body dynamics of URDF robots.
