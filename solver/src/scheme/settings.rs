//! The case's choices that the stages read, resolved once when the simulation is built.

use crate::case::{
    Case, DensityDiffusionForm, Integrator, KernelCorrection, PressureForm, SmoothingLength,
    StepControl, Viscosity,
};
use crate::kernel::KernelKind;
use crate::particles::V2;
use crate::surface::zhang2022;

/// The kernel gradient correction (`numerics.kernel_correction`,
/// [`super::kernel_correction`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GradientCorrection {
    /// None.
    None,
    /// Bonet & Lok's L_i, computed per particle every evaluation.
    PerParticle,
    /// One L for every particle, that of the case's fill lattice
    /// ([`super::kernel_correction::lattice_correction`]).
    Constant(crate::particles::Sym2),
}

impl GradientCorrection {
    /// Whether the stages read the correction column.
    pub fn is_on(self) -> bool {
        self != GradientCorrection::None
    }
}

/// Every setting a stage reads, taken from the case once.
#[derive(Debug, Clone)]
pub struct Settings {
    /// Smoothing kernel.
    pub kernel: KernelKind,
    /// η of the smoothing length.
    pub eta: f64,
    /// Fixed or variable smoothing length.
    pub smoothing_length: SmoothingLength,
    /// The smoothing length when every fluid particle has the same fixed one (a fixed h
    /// never changes, so this is decided once, at set-up).
    pub h_uniform: Option<f64>,
    /// Viscous term.
    pub viscosity: Viscosity,
    /// Whether the Morris term's pair viscosity is the harmonic form 4μ_iμ_j/(μ_i + μ_j).
    pub harmonic_viscosity: bool,
    /// Pressure term.
    pub pressure_form: PressureForm,
    /// Monaghan's artificial viscosity α.
    pub artificial_viscosity: f64,
    /// Density diffusion δ.
    pub density_diffusion: f64,
    /// Whether the diffusion uses the renormalised density gradient (Antuono et al. 2010).
    pub renormalised_diffusion: bool,
    /// The kernel gradient correction the stages apply.
    pub kernel_correction: GradientCorrection,
    /// Time integrator.
    pub integrator: Integrator,
    /// Verlet: an Euler step every this many steps.
    pub verlet_reset: u64,
    /// Step control.
    pub step: StepControl,
    /// Factor on the viscous limit: ½ when a walled side is no-slip, else 1. The ghost
    /// velocity 2 v_w − v_f of Adami et al. (2012) doubles the velocity difference across the
    /// wall, so the particles next to it diffuse momentum as with twice the viscosity
    /// (measured: a fluid at rest with ν = 0.2 m²/s in a closed no-slip box, Δx = 1.25 cm,
    /// lost a corner particle through the wall at t = 0.05 s with C_ν = 0.125 and held to
    /// 0.3 s with 0.06, or with free-slip walls at 0.125).
    pub viscous_wall_factor: f64,
    /// Gravity, m/s².
    pub gravity: V2,
    /// The explicit buoyancy of Eq. 6: (liquid phase, its ρ0), if on.
    pub buoyancy: Option<(u8, f64)>,
    /// Surface-tension coefficient σ of the case's model, N/m (0 without one).
    pub surface_tension_coefficient: f64,
    /// Whether the fluid lists hold only the later neighbours j > i: every pass over fluid
    /// pairs is symmetric unless a surface-tension model, shifting, the transport velocity,
    /// the renormalised diffusion, the kernel correction or the viscous transpose term needs
    /// whole lists.
    pub later_only: bool,
    /// Particle shifting, if on.
    pub shifting: Option<crate::case::regularisation::Shifting>,
    /// The transport-velocity formulation, if on, with p_b of each phase (Pa, by phase
    /// index; 0 where the phase is not advected with ṽ).
    pub transport_velocity: Option<(crate::case::regularisation::TransportVelocity, Vec<f64>)>,
    /// Lattice spacing Δx, m.
    pub dx: f64,
    /// Whether a negative extrapolated wall pressure is clamped at 0.
    pub clamp_negative_pressure: bool,
    /// The walled faces the guard keeps particles inside (empty when the guard is off).
    pub guard_faces: crate::boundary::guard::Faces,
    /// The largest share of the particles the guard may move back per step, averaged over
    /// its window, before the run is stopped (`health.guard_rate`).
    pub guard_rate: f64,
    /// The domain box widened by the health margin: [x_min, x_max, y_min, y_max], m.
    pub health_box: [f64; 4],
    /// Corners of the box the cell grids cover (the domain, its wall layers and a margin), m.
    pub grid_lo: V2,
    /// See `grid_lo`.
    pub grid_hi: V2,
    /// Position divergence of a full lattice for this kernel and η (free-surface detection).
    pub full_lattice_divergence: f64,
    /// The periodic axes of the domain box.
    pub periodic: crate::neighbours::periodic::Periodic,
    /// Skin of the reused neighbour lists, a fraction of 2 h_max (0: a fresh search at every
    /// evaluation).
    pub neighbour_skin: f64,
    /// The hydrostatic split of the pressure terms, if on.
    pub pressure_split: Option<Split>,
    /// Whether the momentum equation adds the viscous transpose term (∇v)ᵀ·∇μ/ρ.
    pub viscosity_transpose: bool,
}

/// The column the pressure terms split off (`numerics.pressure_split`):
/// p_h(x) = offset + ρ0 g·(x − (0, surface)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Split {
    /// ρ0 of the column's phase, kg/m³.
    pub rho0: f64,
    /// Height of its free surface, m.
    pub surface: f64,
    /// The uniform part p_b: the phase's background pressure p0 with `background = true`,
    /// else 0, Pa.
    pub offset: f64,
}

impl Settings {
    /// The settings of a validated case whose fluid particles have smoothing lengths `h`.
    pub fn of_case(case: &Case, h: &[f64]) -> Settings {
        let n = &case.numerics;
        let layers = crate::setup::wall_layers(case) as f64;
        let pad = (layers + 2.0) * n.dx + case.health.domain_margin;
        let (lo, hi) = (case.domain.min, case.domain.max);
        let m = case.health.domain_margin;
        let buoyancy = case.physics.explicit_buoyancy.as_ref().map(|b| {
            let k = case.phase_index(&b.liquid).expect("validated");
            (k as u8, case.phases[k].rho0)
        });
        let h_uniform = if n.smoothing_length == SmoothingLength::Fixed {
            h.first().copied().filter(|&h0| h.iter().all(|&x| x == h0))
        } else {
            None
        };
        let renormalised_diffusion = n.density_diffusion > 0.0
            && n.density_diffusion_form == DensityDiffusionForm::Antuono2010;
        let kernel_correction = match n.kernel_correction {
            KernelCorrection::None => GradientCorrection::None,
            KernelCorrection::BonetLok1999 => GradientCorrection::PerParticle,
            KernelCorrection::Lattice => {
                let lattice = crate::setup::lattice::Lattice::of(case);
                GradientCorrection::Constant(crate::with_kernel!(n.kernel, K => {
                    super::kernel_correction::lattice_correction::<K>(&lattice, n.dx, n.eta)
                }))
            }
        };
        let axes = case.periodic_axes();
        Settings {
            kernel: n.kernel,
            eta: n.eta,
            smoothing_length: n.smoothing_length,
            h_uniform,
            viscosity: n.viscosity,
            harmonic_viscosity: n.viscosity_mean == crate::case::ViscosityMean::Harmonic,
            pressure_form: n.pressure_form,
            artificial_viscosity: n.artificial_viscosity,
            density_diffusion: n.density_diffusion,
            renormalised_diffusion,
            kernel_correction,
            integrator: n.integrator,
            verlet_reset: n.verlet_reset,
            step: case.time.step.clone(),
            viscous_wall_factor: if no_slip_walls(case) { 0.5 } else { 1.0 },
            gravity: V2::from(case.physics.gravity),
            buoyancy,
            surface_tension_coefficient: case
                .physics
                .surface_tension
                .as_ref()
                .map_or(0.0, |s| s.sigma()),
            later_only: case.physics.surface_tension.is_none()
                && n.shifting.is_none()
                && n.transport_velocity.is_none()
                && !renormalised_diffusion
                && !kernel_correction.is_on()
                && !n.viscosity_transpose,
            shifting: n.shifting.clone(),
            transport_velocity: n.transport_velocity.as_ref().map(|t| {
                let phases: Vec<(&str, f64, f64)> = case
                    .phases
                    .iter()
                    .map(|p| {
                        let c0 = crate::eos::Tait::from_phase(p).sound_speed(p.rho0);
                        (p.name.as_str(), p.rho0, c0)
                    })
                    .collect();
                (
                    t.clone(),
                    super::regularisation::transport_velocity::background_pressures(t, &phases),
                )
            }),
            dx: n.dx,
            clamp_negative_pressure: case.walls.clamp_negative_pressure,
            guard_faces: if case.walls.guard {
                crate::boundary::guard::Faces::of_case(case)
            } else {
                crate::boundary::guard::Faces::default()
            },
            guard_rate: case.health.guard_rate,
            health_box: [
                if axes[0] {
                    f64::NEG_INFINITY
                } else {
                    lo[0] - m
                },
                if axes[0] { f64::INFINITY } else { hi[0] + m },
                if axes[1] {
                    f64::NEG_INFINITY
                } else {
                    lo[1] - m
                },
                if axes[1] { f64::INFINITY } else { hi[1] + m },
            ],
            // Along a periodic axis the grid is the periodic length itself.
            grid_lo: V2::new(
                if axes[0] { lo[0] } else { lo[0] - pad },
                if axes[1] { lo[1] } else { lo[1] - pad },
            ),
            grid_hi: V2::new(
                if axes[0] { hi[0] } else { hi[0] + pad },
                if axes[1] { hi[1] } else { hi[1] + pad },
            ),
            periodic: crate::neighbours::periodic::Periodic::new(lo, hi, axes),
            neighbour_skin: n.neighbour_skin,
            pressure_split: n.pressure_split.as_ref().map(|sp| {
                let k = case.phase_index(&sp.phase).expect("validated");
                Split {
                    rho0: case.phases[k].rho0,
                    surface: sp.surface,
                    offset: if sp.background {
                        case.phases[k].eos.p0
                    } else {
                        0.0
                    },
                }
            }),
            viscosity_transpose: n.viscosity_transpose,
            full_lattice_divergence: crate::with_kernel!(n.kernel, K => {
                zhang2022::full_lattice_divergence::<K>(n.dx, n.eta)
            }),
        }
    }

    /// Whether x and y are periodic.
    pub fn periodic_axes(&self) -> [bool; 2] {
        [self.periodic.on(0), self.periodic.on(1)]
    }

    /// Whether the strain rate of Eq. 5 is needed (the zhang2022 viscosity).
    pub fn with_strain_rate(&self) -> bool {
        self.viscosity == Viscosity::Zhang2022
    }
}

/// Whether some walled side of the case is no-slip.
fn no_slip_walls(case: &Case) -> bool {
    let w = &case.walls;
    w.condition == crate::case::WallCondition::NoSlip
        && w.sides.iter().any(|s| !w.free_slip_sides.contains(s))
}
