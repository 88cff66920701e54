//! # keel
//!
//! Virtual prototyping and simulation of marine operations, after Fonseca, de Oliveira & Gaspar
//! (OMAE2019-96051) and the Vessel.js library, with the errors of Vessel.js corrected (see the
//! model book cited in each module).
//!
//! Pipeline: a Vessel.js ship specification (JSON) is parsed ([`spec`]) and checked into a
//! [`ship::Ship`]; its hull ([`hull`]) gives the offsets grid and a closed triangle mesh; a
//! [`loading::LoadingCondition`] gives the [`weights`]; [`hydrostatics`] gives even-keel
//! hydrostatics, the floating condition at any heel and trim, and the GZ curve.
//!
//! Frames: ship frame S has x forward from the aft end of the offset table, y to port and z up
//! from the baseline. The world has z up with still water at z = 0. Units are SI throughout
//! (kg, m, s, rad); degrees and knots appear only at the JSON and CLI boundary.

pub mod analysis;
pub mod bem;
pub mod channel;
pub mod convert;
pub mod engine;
pub mod error;
pub mod force_model;
pub mod forces;
pub mod hook_load;
pub mod hull;
pub mod hydrostatics;
mod lanes;
pub mod loading;
pub mod motion;
pub mod polygon;
pub mod record;
pub mod report;
pub mod runner;
pub mod scaling;
pub mod scene;
pub mod ship;
pub mod ship_model;
pub mod sim;
pub mod spec;
pub mod sweep;
pub mod units;
pub mod vessel;
#[cfg(feature = "viewer")]
pub mod viewer;
pub mod waves;
pub mod weights;

pub use error::{Error, Result};
