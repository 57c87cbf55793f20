//! What a run measures: the schema of the probes and checks a case file declares ([`spec`]).
//!
//! Probes observe the particles at output times and give time series; the checks on them are
//! judged from those series.

pub mod spec;
