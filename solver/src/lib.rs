//! A compact 2D weakly compressible SPH solver for two-phase flow with the particle-scale
//! surface-tension model of Zhang et al. (2022), "A Particle-Scale Model of Surface Tension
//! for Two-Phase Flow: Model Description and Validation", Energies 15:7132,
//! doi:10.3390/en15197132.
//!
//! SI units throughout (m, s, kg, Pa); in 2D masses and forces are per unit depth.
//!
//! * [`case`]: case files (TOML), validation, overrides;
//! * [`kernel`]: the paper's kernel (Eq. 9) beside the cubic spline and Wendland C2;
//! * [`neighbours`]: cell-linked list with counting sort, parallel neighbour lists, the symmetric pair passes ([`neighbours::scatter`]);
//! * [`eos`]: the per-phase EOS of Eq. 8;
//! * [`setup`]: particles from a case's blocks, on the [`setup::lattice`] (square or hexagonal);
//! * [`scheme`]: the [`scheme::Simulation`], its step and the stages of the scheme (Eqs.
//!   4-6): search, pressure, strain rate, forces;
//! * [`boundary`]: walls (Adami et al. 2012); periodic sides in [`neighbours::periodic`];
//! * [`integrate`]: the Verlet and symplectic integrators;
//! * [`surface`]: surface-tension models, the paper's `zhang2022` (Eqs. 7, 11-16);
//! * [`timestep`]: the time-step limits; [`health`]: the checks that stop a run that blew up.
//!
//! ```
//! use solver::{case::Case, scheme::Simulation};
//! let text = r#"
//! version = 1
//! name = "tank"
//! domain = { min = [0.0, 0.0], max = [0.2, 0.2] }
//! walls = { sides = ["left", "right", "bottom"] }
//! [[phases]]
//! name = "water"
//! rho0 = 1000.0
//! mu = 1.0e-3
//! eos = { p_r = 1.0e4, gamma = 7.0 }
//! [[blocks]]
//! phase = "water"
//! shape = { kind = "rectangle", min = [0.0, 0.0], max = [0.2, 0.1] }
//! [initial.hydrostatic]
//! phase = "water"
//! surface = 0.1
//! [numerics]
//! dx = 0.01
//! kernel = "wendland_c2"
//! eta = 1.3
//! [time]
//! end = 0.01
//! output_interval = 0.01
//! step = { mode = "adaptive" }
//! [physics]
//! gravity = [0.0, -9.81]
//! "#;
//! let case = Case::from_toml_str(text, "tank.toml", &[]).unwrap();
//! let mut sim = Simulation::new(&case).unwrap();
//! sim.run_until(case.time.end).unwrap();
//! assert!(sim.time >= 0.01);
//! println!("kinetic energy {:.3e} J/m", sim.fluid.kinetic_energy());
//! ```
#![deny(missing_docs)]

pub mod boundary;
pub mod case;
pub mod checkpoint;
pub mod eos;
pub mod error;
pub mod health;
pub mod integrate;
pub mod kernel;
pub mod neighbours;
pub mod particles;
pub mod phases;
pub mod scheme;
pub mod setup;
pub mod surface;
pub mod timestep;
