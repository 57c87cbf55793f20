//! One evaluation of the rates: the stages in the order of the module's doc
//! ([`crate::scheme`]), each timed into [`super::StageSeconds`].

use super::search::Neighbours;
use super::timing::Stopwatch;
use super::{
    density_gradient, forces, kernel_correction, list_reuse, pressure, regularisation, search,
    strain_rate, viscous_transpose, Derived, GradientCorrection, Settings, Simulation,
};
use crate::boundary::adami2012;
use crate::neighbours::Neighbourhood;
use crate::particles::{Fluid, WallParticles};
use crate::surface::{self, zhang2022, SurfaceState, SurfaceTension};

impl Simulation {
    /// Recomputes every derived quantity and the rates (a, dρ/dt) from positions,
    /// velocities and densities: the stages of one evaluation, in order.
    pub fn compute_derivatives(&mut self) {
        self.evaluate(false);
    }

    /// [`Simulation::compute_derivatives`]; `restored`: the state (and the anchors of reused
    /// lists, if any) was just read from a checkpoint, in its stored order.
    pub(super) fn evaluate(&mut self, restored: bool) {
        // The state is about to change: extremes of the last health check no longer hold.
        self.next_extremes = None;
        let mut clock = Stopwatch::start();
        self.sort_for_lists(restored);
        clock.lap(&mut self.stage.sort);
        let s = &self.settings;
        pressure::compute(
            &self.phases,
            s.pressure_form,
            s.pressure_split,
            s.gravity,
            &mut self.fluid,
            &mut self.derived,
        );
        clock.lap(&mut self.stage.eos_and_walls);
        crate::with_kernel!(self.settings.kernel, K => self.evaluate_with::<K>(&mut clock));
    }

    /// The smoothing length, and the cell sort where the lists are built afresh (with the
    /// reused lists' anchors and candidates).
    fn sort_for_lists(&mut self, restored: bool) {
        let s = &self.settings;
        search::update_smoothing_length(s, &mut self.fluid);
        // Reused lists restored with their anchors keep the stored order.
        let keep = restored && self.neighbours.reuse.valid;
        let rebuild = !keep && list_reuse::needs_rebuild(s, &self.neighbours.reuse, &self.fluid);
        if rebuild {
            search::sort(
                s,
                &mut self.neighbours,
                &mut self.fluid,
                &mut self.permute_scratch,
            );
            if s.neighbour_skin > 0.0 {
                list_reuse::anchor(s, &mut self.neighbours.reuse, &self.fluid);
            }
        }
        if s.neighbour_skin > 0.0 && (rebuild || keep) {
            list_reuse::build_candidates(s, &mut self.neighbours.reuse, &self.walls);
        }
    }

    /// The stages after the EOS, with the kernel `K`, each timed into its slot.
    fn evaluate_with<K: crate::kernel::Kernel>(&mut self, clock: &mut Stopwatch) {
        let s = &self.settings;
        search::fluid_lists::<K>(
            s,
            &self.fluid,
            &self.derived.volume,
            &mut self.neighbours,
            &mut self.strain_sums,
        );
        search::wall_lists(s, &self.fluid, &self.walls, &mut self.neighbours);
        clock.lap(&mut self.stage.neighbours);
        self.walls_and_correction::<K>();
        clock.lap(&mut self.stage.eos_and_walls);
        let s = &self.settings;
        surface_stage::<K>(
            self.case.physics.surface_tension.as_ref(),
            s,
            &self.fluid,
            &self.derived,
            &self.neighbours,
            &self.walls,
            &mut self.surface,
            &mut self.surface_scratch,
        );
        clock.lap(&mut self.stage.surface_tension);
        if s.with_strain_rate() {
            strain_rate::compute::<K>(
                &self.phases,
                &self.strain_sums,
                &self.derived.kernel_correction,
                &self.neighbours.fluid_wall,
                &self.walls,
                &mut self.fluid,
                &mut self.derived.stress,
            );
        }
        clock.lap(&mut self.stage.strain_rate);
        self.rates::<K>();
        clock.lap(&mut self.stage.forces);
        self.regularisation::<K>();
        clock.lap(&mut self.stage.shifting);
    }

    /// The walls' extrapolated state (with their hydrostatic split) and the kernel gradient
    /// correction.
    fn walls_and_correction<K: crate::kernel::Kernel>(&mut self) {
        let s = &self.settings;
        adami2012::extrapolate::<K>(
            &self.fluid,
            &self.neighbours.wall_fluid,
            &self.phases,
            s.gravity,
            s.clamp_negative_pressure,
            &mut self.walls,
        );
        pressure::split_walls(s.pressure_split, s.gravity, &mut self.walls);
        match s.kernel_correction {
            GradientCorrection::Constant(l) => {
                // One value for every particle: written once, whatever their order.
                let out = &mut self.derived.kernel_correction;
                if out.len() != self.fluid.len() {
                    out.clear();
                    out.resize(self.fluid.len(), l);
                }
            }
            GradientCorrection::PerParticle => kernel_correction::compute::<K>(
                s.full_lattice_divergence,
                &self.fluid,
                &self.derived.volume,
                &self.neighbours.fluid,
                &self.neighbours.fluid_wall,
                &self.walls,
                &mut self.derived.kernel_correction,
            ),
            GradientCorrection::None => {}
        }
    }

    /// The rates a and dρ/dt: the density gradient where the diffusion or the density
    /// convection reads it, the force pass and the viscous transpose term.
    fn rates<K: crate::kernel::Kernel>(&mut self) {
        let s = &self.settings;
        let convection = s
            .transport_velocity
            .as_ref()
            .is_some_and(|t| t.0.density_correction);
        if s.renormalised_diffusion || convection {
            density_gradient::compute(
                &self.fluid,
                &self.derived.volume,
                &self.neighbours.fluid,
                &mut self.derived.density_gradient,
            );
        }
        let inputs = forces::Inputs {
            phases: &self.phases,
            derived: &self.derived,
            fluid_lists: &self.neighbours.fluid,
            fluid_wall: &self.neighbours.fluid_wall,
            walls: &self.walls,
            surface_accel: self
                .case
                .physics
                .surface_tension
                .as_ref()
                .map(|_| &self.surface.accel[..]),
        };
        forces::compute::<K>(s, &inputs, &mut self.pair_sums, &mut self.fluid);
        if s.viscosity_transpose {
            viscous_transpose::compute(
                &self.phases,
                &self.neighbours.fluid,
                &self.derived.volume,
                &mut self.fluid,
            );
        }
    }

    /// The transport velocity and particle shifting, where the case asks for them.
    fn regularisation<K: crate::kernel::Kernel>(&mut self) {
        let s = &self.settings;
        transport_stage::<K>(
            s,
            self.evaluation_dt,
            &mut self.fluid,
            &mut self.derived,
            &self.neighbours,
            &self.walls,
            &mut self.transport_scratch,
        );
        if let Some(p) = &s.shifting {
            regularisation::shifting::compute::<K>(
                p,
                &neighbourhood(
                    s,
                    &self.fluid,
                    &self.derived.volume,
                    &self.neighbours,
                    &self.walls,
                ),
                s.dx,
                &mut self.shifting_scratch,
                &mut self.derived.shift_velocity,
            );
        }
    }
}

/// The shift of this step's positions, when the case shifts particles or advects them with
/// the transport velocity.
pub(super) fn shift_of<'a>(
    s: &Settings,
    derived: &'a Derived,
) -> Option<crate::integrate::Shift<'a>> {
    let max_step = match (&s.shifting, &s.transport_velocity) {
        (Some(p), _) => p.max_step,
        (None, Some((p, _))) => p.max_step,
        (None, None) => return None,
    };
    Some(crate::integrate::Shift {
        velocity: &derived.shift_velocity,
        max_step,
    })
}

/// The neighbourhood the surface model and shifting read.
fn neighbourhood<'a>(
    s: &Settings,
    fluid: &'a Fluid,
    volume: &'a [f64],
    nb: &'a Neighbours,
    walls: &'a WallParticles,
) -> Neighbourhood<'a> {
    Neighbourhood {
        fluid,
        volume,
        fluid_lists: &nb.fluid,
        fluid_wall: &nb.fluid_wall,
        walls,
        full_lattice_divergence: s.full_lattice_divergence,
    }
}

/// The transport-velocity stage, when the case has it: ṽ − v into the derived shift velocity
/// for a step `dt`, then the extra stress on the accelerations and the density convection
/// on the density rates ([`regularisation::transport_velocity`]).
fn transport_stage<K: crate::kernel::Kernel>(
    s: &Settings,
    dt: f64,
    fluid: &mut Fluid,
    derived: &mut Derived,
    nb: &Neighbours,
    walls: &WallParticles,
    scratch: &mut regularisation::transport_velocity::Scratch,
) {
    use regularisation::transport_velocity as tv;
    let Some((p, p_b)) = &s.transport_velocity else {
        return;
    };
    // The rates are taken out while the stage reads the rest of the fluid.
    let (mut acc, mut drho) = (
        std::mem::take(&mut fluid.acc),
        std::mem::take(&mut fluid.drho),
    );
    let inp = neighbourhood(s, fluid, &derived.volume, nb, walls);
    tv::compute::<K>(p, &inp, p_b, dt, scratch, &mut derived.shift_velocity);
    if p.extra_stress {
        tv::add_extra_stress::<K>(&inp, &derived.shift_velocity, &mut acc);
    }
    if p.density_correction {
        tv::add_density_convection(
            &derived.shift_velocity,
            &derived.density_gradient,
            &mut drho,
        );
    }
    (fluid.acc, fluid.drho) = (acc, drho);
}

/// The surface-tension stage: the case's model, if any, fills `state`.
#[allow(clippy::too_many_arguments)]
fn surface_stage<K: crate::kernel::Kernel>(
    model: Option<&SurfaceTension>,
    s: &Settings,
    fluid: &Fluid,
    derived: &Derived,
    nb: &Neighbours,
    walls: &WallParticles,
    state: &mut SurfaceState,
    scratch: &mut surface::Scratch,
) {
    match model {
        None => {}
        Some(SurfaceTension::Zhang2022(p)) => zhang2022::compute::<K>(
            p,
            &neighbourhood(s, fluid, &derived.volume, nb, walls),
            state,
            &mut scratch.zhang2022,
        ),
        Some(SurfaceTension::Morris2000(p)) => {
            surface::morris2000::compute::<K>(p, fluid, &nb.fluid, state)
        }
        Some(SurfaceTension::Adami2010(p)) => {
            surface::adami2010::compute::<K>(p, fluid, &nb.fluid, state)
        }
    }
    if model.is_some_and(|m| m.momentum() == surface::momentum::Momentum::Conserved) {
        surface::momentum::conserve(fluid, &nb.fluid, state, &mut scratch.momentum);
    }
}
