//! Closed-form reference models: Jensen, Mansour & Olsen (2004) ship responses, their
//! time-domain sinusoids, a spherical pendulum with a moving pivot, Dormand–Prince 5(4), and
//! Fossen's 6-DOF equations for a free-floating hull. Pure functions, SI units.

pub mod dopri;
pub mod jensen;
pub mod pendulum;
pub mod sixdof;
pub mod timedomain;
