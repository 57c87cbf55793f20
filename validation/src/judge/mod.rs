//! Judging: the checks a case file declares ([`declared`]), the paper's claims from the checks of the runs that measure them ([`claims`]),
//! convergence studies over resolutions ([`convergence`]), one verdict from an ensemble's
//! members ([`ensemble`]), and checks a run cannot resolve ([`resolved`]).

pub mod claims;
pub mod convergence;
pub mod declared;
pub mod ensemble;
pub mod resolved;
