//! Particle storage: structure of arrays, all fluid phases in one store tagged by phase,
//! wall particles in a store of their own.
//!
//! Units: positions m, velocities m/s, density kg/m³, mass kg, pressure Pa, h m.

use nalgebra::Vector2;

/// 2D vector of f64.
pub type V2 = Vector2<f64>;

/// Symmetric 2x2 tensor stored as [xx, xy, yy].
pub type Sym2 = [f64; 3];

/// L g for a symmetric L = [xx, xy, yy] (the kernel gradient correction applied to a
/// gradient).
#[inline(always)]
pub fn sym2_times(l: &Sym2, g: V2) -> V2 {
    V2::new(l[0].mul_add(g.x, l[1] * g.y), l[1].mul_add(g.x, l[2] * g.y))
}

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
        // Four groups of columns (about 22 bytes per particle each) in one parallel section:
        // ten parallel loops would each wake the pool; `join` does not allocate.
        let Fluid {
            id,
            phase,
            block,
            pos,
            vel,
            rho,
            mass,
            h,
            vel_prev,
            rho_prev,
            ..
        } = self;
        let PermuteScratch {
            id: sid,
            phase: sphase,
            block: sblock,
            pos: spos,
            vel: svel,
            rho: srho,
            mass: smass,
            h: sh,
            vel_prev: svp,
            rho_prev: srp,
        } = scratch;
        rayon::join(
            || {
                rayon::join(
                    || {
                        permute_col(pos, perm, spos);
                        permute_col(id, perm, sid);
                        permute_col(phase, perm, sphase);
                        permute_col(block, perm, sblock);
                    },
                    || {
                        permute_col(vel, perm, svel);
                        permute_col(rho, perm, srho);
                    },
                )
            },
            || {
                rayon::join(
                    || {
                        permute_col(vel_prev, perm, svp);
                        permute_col(mass, perm, smass);
                    },
                    || {
                        permute_col(h, perm, sh);
                        permute_col(rho_prev, perm, srp);
                    },
                )
            },
        );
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
fn permute_col<T: Copy>(col: &mut Vec<T>, perm: &[u32], tmp: &mut Vec<T>) {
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
pub struct WallParticles {
    /// Position, m.
    pub pos: Vec<V2>,
    /// Volume (area in 2D) of the wall particle, m².
    pub volume: Vec<f64>,
    /// Prescribed wall velocity, m/s (zero for fixed walls).
    pub vel: Vec<V2>,
    /// Whether the wall particle belongs to a no-slip side.
    pub no_slip: Vec<bool>,
    /// Extrapolated pressure, Pa (Adami et al. 2012 Eq. 27), as the wall terms read it: less
    /// the split-off hydrostatic column under `numerics.pressure_split`.
    pub p: Vec<f64>,
    /// Ghost velocity for the viscous terms, m/s (Adami et al. 2012 Eq. 23).
    pub ghost_vel: Vec<V2>,
    /// Wall density per phase from the phase's inverse EOS at p: `rho[phase * n + w]`.
    pub rho: Vec<f64>,
}

impl WallParticles {
    /// Number of wall particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Whether there are no walls.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }
}
