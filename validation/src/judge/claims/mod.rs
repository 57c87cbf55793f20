//! The paper's claims: the data (`validation/claims.toml`, [`data`]), the checks an observer
//! makes from it ([`checks`]), and each claim judged across its ladder's rungs from the
//! results ([`mod@table`]).

pub mod checks;
pub mod data;
pub mod table;

pub use data::claims;
pub use table::{table, ClaimRow, MeasureRow, Reading};
