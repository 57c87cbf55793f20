//! Particle storage: structure of arrays, all fluid phases in one store tagged by phase,
//! wall particles in a store of their own.
//!
//! Units: positions m, velocities m/s, density kg/m³, mass kg, pressure Pa, h m.

use nalgebra::Vector2;

/// 2D vector of f64.
pub type V2 = Vector2<f64>;

/// Symmetric 2x2 tensor stored as [xx, xy, yy].
pub type Sym2 = [f64; 3];

/// Fluid particles of every phase. Columns are kept in cell order: [`Fluid::permute`]
/// reorders the state columns together (the derived ones are recomputed after it), and `id`
/// keeps each particle's identity.
#[derive(Debug, Clone, Default)]
pub struct Fluid {
    /// Stable identity: index in the initial set-up.
    pub id: Vec<u32>,
    /// Phase index into the case's phases.
    pub phase: Vec<u8>,
    /// Block index the particle started in (for labels such as 'lb' and 'ub').
    pub block: Vec<u16>,
    /// Position, m.
    pub pos: Vec<V2>,
    /// Velocity, m/s.
    pub vel: Vec<V2>,
    /// Density, kg/m³.
    pub rho: Vec<f64>,
    /// Mass, kg (per unit depth in 2D: kg/m).
    pub mass: Vec<f64>,
    /// Pressure from the EOS, Pa.
    pub p: Vec<f64>,
    /// Smoothing length, m.
    pub h: Vec<f64>,
    /// Acceleration, m/s².
    pub acc: Vec<V2>,
    /// Density rate dρ/dt, kg/(m³ s).
    pub drho: Vec<f64>,
    /// Strain-rate tensor of Eq. 5, 1/s (only with the zhang2022 viscosity).
    pub strain: Vec<Sym2>,
    /// Integrator state: velocity one step back (Verlet) or at the start of the step
    /// (symplectic), m/s.
    pub vel_prev: Vec<V2>,
    /// Integrator state: density one step back (Verlet) or at the start of the step
    /// (symplectic), kg/m³.
    pub rho_prev: Vec<f64>,
}

impl Fluid {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Whether the store is empty.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Reorders the state columns so that new index k holds old index `perm[k]`.
    ///
    /// The derived columns `p`, `acc`, `drho` and `strain` are not moved: the sort happens at
    /// the start of every evaluation, and each of them is recomputed for every particle
    /// after it (EOS, strain rate, forces), so their old order is never read.
    pub fn permute(&mut self, perm: &[u32], scratch: &mut PermuteScratch) {
        // One task per column in a single parallel section (ten sections would each wake
        // the pool).
        let s = scratch;
        rayon::scope(|sc| {
            sc.spawn(|_| permute_col(&mut self.id, perm, &mut s.id));
            sc.spawn(|_| permute_col(&mut self.phase, perm, &mut s.phase));
            sc.spawn(|_| permute_col(&mut self.block, perm, &mut s.block));
            sc.spawn(|_| permute_col(&mut self.pos, perm, &mut s.pos));
            sc.spawn(|_| permute_col(&mut self.vel, perm, &mut s.vel));
            sc.spawn(|_| permute_col(&mut self.rho, perm, &mut s.rho));
            sc.spawn(|_| permute_col(&mut self.mass, perm, &mut s.mass));
            sc.spawn(|_| permute_col(&mut self.h, perm, &mut s.h));
            sc.spawn(|_| permute_col(&mut self.vel_prev, perm, &mut s.vel_prev));
            sc.spawn(|_| permute_col(&mut self.rho_prev, perm, &mut s.rho_prev));
        });
    }

    /// Total linear momentum Σ m v, kg m/s.
    pub fn momentum(&self) -> V2 {
        self.mass
            .iter()
            .zip(&self.vel)
            .fold(V2::zeros(), |acc, (m, v)| acc + *m * v)
    }

    /// Total kinetic energy ½ Σ m |v|², J.
    pub fn kinetic_energy(&self) -> f64 {
        self.mass
            .iter()
            .zip(&self.vel)
            .map(|(m, v)| 0.5 * m * v.norm_squared())
            .sum()
    }
}

/// Reused buffers for [`Fluid::permute`], so a step allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct PermuteScratch {
    id: Vec<u32>,
    phase: Vec<u8>,
    block: Vec<u16>,
    pos: Vec<V2>,
    vel: Vec<V2>,
    rho: Vec<f64>,
    mass: Vec<f64>,
    h: Vec<f64>,
    vel_prev: Vec<V2>,
    rho_prev: Vec<f64>,
}

/// Gathers `col` into `tmp` in the new order, then swaps the two buffers (no copy back).
fn permute_col<T: Copy + Send + Sync + Default>(col: &mut Vec<T>, perm: &[u32], tmp: &mut Vec<T>) {
    if col.is_empty() {
        return;
    }
    tmp.clear();
    let src: &[T] = col;
    tmp.extend(perm.iter().map(|&k| src[k as usize]));
    std::mem::swap(col, tmp);
}

/// Wall (dummy) particles of Adami, Hu & Adams 2012. Positions are fixed; pressure and ghost
/// velocity are extrapolated from the fluid every step.
#[derive(Debug, Clone, Default)]
pub struct Walls {
    /// Position, m.
    pub pos: Vec<V2>,
    /// Volume (area in 2D) of the wall particle, m².
    pub volume: Vec<f64>,
    /// Prescribed wall velocity, m/s (zero for fixed walls).
    pub vel: Vec<V2>,
    /// Whether the wall particle belongs to a no-slip side.
    pub no_slip: Vec<bool>,
    /// Extrapolated pressure, Pa (Adami et al. 2012 Eq. 27).
    pub p: Vec<f64>,
    /// Ghost velocity for the viscous terms, m/s (Adami et al. 2012 Eq. 23).
    pub ghost_vel: Vec<V2>,
    /// Wall density per phase from the phase's inverse EOS at p: `rho[phase * n + w]`.
    pub rho: Vec<f64>,
}

impl Walls {
    /// Number of wall particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Whether there are no walls.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }
}
