//! The validation harness, a folder per stage of its pipeline: the registry of case files
//! ([`cases`]) → what each family of runs samples and judges ([`observers`]) → measures on
//! the particles ([`probes`]) and on series ([`metrics`]) → reference solutions and data
//! ([`mod@reference`]) → verdicts from checks, claims, studies and ensembles ([`judge`]) →
//! running a case ([`runner`]) → the results contract ([`results`]) → the report
//! ([`report`]). The `validation` binary is its command-line front end (`cli`).
#![deny(missing_docs)]

pub mod cases;
pub mod judge;
pub mod metrics;
pub mod observers;
pub mod probes;
pub mod reference;
pub mod report;
pub mod results;
pub mod runner;
