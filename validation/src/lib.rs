//! The validation harness: case registry, probes and metrics, checks against
//! `reference-data/`, the results contract and the report. The `validation` binary is its
//! command-line front end.
#![deny(missing_docs)]

pub mod cases;
pub mod claims;
pub mod compare;
pub mod convergence;
pub mod ensemble;
pub mod metrics;
pub mod plots;
pub mod probes;
pub mod report;
pub mod results;
pub mod runner;
pub mod stoker;
pub mod vtk;
