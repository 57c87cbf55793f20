//! Building particles from a case: blocks filled on the global lattice, walls outside the box.
//!
//! The lattice is global ([`crate::setup::lattice`]: square, x = domain.min + (i + ½) Δx, or
//! hexagonal), so a block and a block cut out of another tile the plane without gaps or
//! doubled points; each particle's mass is ρ times its lattice cell's area. A lattice point
//! claimed by two blocks is an error (overlapping blocks). Wall particles sit on the square
//! lattice of Δx continued outside the domain box, `layers` deep on every side that has a
//! wall (corners included), each with the velocity of its side (`walls.velocity`).

//! * [`blocks`]: the fluid particles of each block, their mass and initial state;
//! * [`walls`]: the wall particles;
//! * [`lattice`]: the lattice blocks are filled on (`numerics.lattice`);
//! * [`projection`]: the initial pressure's projection (`[initial.projection]`) on its grid;
//!   `crate::scheme` runs its passes on a new simulation.

pub mod blocks;
pub mod lattice;
pub mod projection;
pub mod walls;

pub use blocks::build;
pub use walls::wall_layers;
