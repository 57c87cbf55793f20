//! What a run measures on its particles: the schema of the probes and checks a case file
//! declares ([`spec`]), the declared probes' sampling ([`declared`]), and the measures of a
//! phase's body the observers share ([`body`]).
//!
//! Probes observe the particles at output times and give time series; the checks on them are
//! judged from those series (`crate::judge`).

pub mod body;
pub mod declared;
pub mod spec;
