//! keel's integration tests: the ship model, the closed-form models and the command line,
//! against analytic answers, Vessel.js's recorded numbers and published cases.

mod accuracy;
mod bem;
mod common;
mod corpus;
mod engine;
mod hydrostatics;
mod library;
mod lift;
mod motion;
mod reliability;
mod ship_cli;
mod sweep;
mod weights;
