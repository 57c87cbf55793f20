//! Reference solutions and data computed or read in code: Stoker's wet-bed dam break
//! ([`stoker`]) and Hysing et al.'s benchmark curves and quantities ([`hysing`]).

pub mod hysing;
pub mod stoker;
