//! What the paper claims of its squares (Sections 3.2 and 3.3, ladders S1 and S2 of
//! `validation/claims.toml`), measured for any square of one phase relaxing to a disk: the
//! share of the surface-tension force at the corners at t = 0, which way the corners and the
//! sides' midpoints move first (at t = 0.02 t_σ, t_σ = (ρ L³/σ)^½ the capillary time of the
//! square of side L, ρ the denser phase's density: a few dozen steps in), and the contour
//! circularity at t = 2 s and at the end. The relaxation and rounding observers each carry one; the checks
//! come from the claims file for the case files on those ladders (none for the others).

use crate::judge::claims::checks::{checks as claim_checks, ClaimCheck, Measured};
use crate::judge::claims::data::Of;
use crate::judge::resolved::unresolved_unless_one_body;
use crate::results::{Check, Series};
use solver::case::Case;
use solver::particles::V2;
use solver::scheme::Simulation;

/// The time of the paper's "nearly circular" for the bubble (Sec. 3.3, Fig. 4h), s.
const ROUND_BY: f64 = 2.0;

/// The time of the first motion in capillary times.
const FIRST_MOTION: f64 = 0.02;

/// The initial square: its centre, side, corners and the midpoints of its sides, m.
#[derive(Debug, Clone)]
pub struct Square {
    centre: V2,
    /// Its side L, m.
    pub side: f64,
    corners: [V2; 4],
    midpoints: [V2; 4],
}

impl Square {
    /// The square of `phase`'s first block in `case`.
    pub fn of(case: &Case, phase: u8) -> Self {
        let b = case
            .blocks
            .iter()
            .find(|b| case.phase_index(&b.phase) == Some(phase as usize))
            .expect("block of the phase");
        let (lo, hi) = b.shape.bounds();
        let c = V2::new(0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]));
        Square {
            centre: c,
            side: hi[0] - lo[0],
            corners: [
                V2::new(lo[0], lo[1]),
                V2::new(hi[0], lo[1]),
                V2::new(lo[0], hi[1]),
                V2::new(hi[0], hi[1]),
            ],
            midpoints: [
                V2::new(c.x, lo[1]),
                V2::new(c.x, hi[1]),
                V2::new(lo[0], c.y),
                V2::new(hi[0], c.y),
            ],
        }
    }

    /// Whether `p` lies within 0.2 L of one of `points`.
    fn near(&self, p: &V2, points: &[V2; 4]) -> bool {
        points.iter().any(|c| (p - c).norm() < 0.2 * self.side)
    }
}

/// 0.02 t_σ, t_σ = (ρ L³/σ)^½ with ρ the denser phase's density and L the square's side, s.
fn motion_time(case: &Case, phase: u8) -> f64 {
    let rho = case.phases.iter().map(|p| p.rho0).fold(0.0, f64::max);
    let side = Square::of(case, phase).side;
    let sigma = crate::probes::body::sigma(case);
    FIRST_MOTION * (rho * side.powi(3) / sigma).sqrt()
}

/// The claims' measures of a relaxing square.
pub struct SquareClaims {
    file: String,
    phase: u8,
    phase_is_gas: bool,
    square: Square,
    /// Share of Σ m|a_S| on the phase's particles near a corner, at t = 0.
    corner_force_share: Option<f64>,
    /// When the first motion is read, s.
    motion_time: f64,
    /// The first motion: its time, the share of the particles near a corner moving towards
    /// the centre, and of those near a side's midpoint moving away from it.
    first_motion: Option<(f64, f64, f64)>,
}

impl SquareClaims {
    /// The measures of the square of `phase` in `case`.
    pub fn new(case: &Case, phase: u8) -> Self {
        SquareClaims {
            file: case.name.clone(),
            phase,
            phase_is_gas: case.phases.len() > 1
                && case.phases[phase as usize].rho0
                    < case.phases.iter().map(|p| p.rho0).fold(0.0, f64::max),
            square: Square::of(case, phase),
            motion_time: motion_time(case, phase),
            corner_force_share: None,
            first_motion: None,
        }
    }

    /// The initial square.
    pub fn square(&self) -> &Square {
        &self.square
    }

    /// Records the force at t = 0; called at every sample.
    pub fn sample(&mut self, sim: &Simulation) {
        if self.corner_force_share.is_none() {
            self.corner_force_share = Some(self.corner_force_share_now(sim));
        }
    }

    /// The time at which the first motion is read, for the observer's snapshot times, s.
    pub fn snapshot_time(&self) -> f64 {
        self.motion_time
    }

    /// Records the first motion when `target` is its time.
    pub fn at_time(&mut self, target: f64, sim: &Simulation) {
        if target == self.motion_time && self.first_motion.is_none() {
            let corners_in = self.moving_share(sim, &self.square.corners, false);
            let sides_out = self.moving_share(sim, &self.square.midpoints, true);
            self.first_motion = Some((sim.time, corners_in, sides_out));
        }
    }

    /// Share of Σ m|a_S| carried by the phase's particles near a corner.
    fn corner_force_share_now(&self, sim: &Simulation) -> f64 {
        let f = &sim.fluid;
        let (mut near, mut all) = (0.0, 0.0);
        for i in (0..f.len()).filter(|&i| f.phase[i] == self.phase) {
            let fs = f.mass[i] * sim.surface.accel[i].norm();
            all += fs;
            if self.square.near(&f.pos[i], &self.square.corners) {
                near += fs;
            }
        }
        if all > 0.0 {
            near / all
        } else {
            f64::NAN
        }
    }

    /// Share of the phase's particles near `points` whose velocity points away from the
    /// centre (`outward`) or towards it.
    fn moving_share(&self, sim: &Simulation, points: &[V2; 4], outward: bool) -> f64 {
        let f = &sim.fluid;
        let (mut yes, mut all) = (0usize, 0usize);
        for i in (0..f.len()).filter(|&i| f.phase[i] == self.phase) {
            if !self.square.near(&f.pos[i], points) {
                continue;
            }
            all += 1;
            let radial = f.vel[i].dot(&(f.pos[i] - self.square.centre));
            if radial != 0.0 && (radial > 0.0) == outward {
                yes += 1;
            }
        }
        if all > 0 {
            yes as f64 / all as f64
        } else {
            f64::NAN
        }
    }

    /// What the first samples measured, by the claims file's names.
    fn measured_at_start(&self) -> Measured {
        let mut m = Measured::default();
        if let Some(share) = self.corner_force_share {
            m.set_at("corner_force_share_t0", share, 0.0);
        }
        if let Some((t, corners_in, sides_out)) = self.first_motion {
            m.set_at("corners_in", corners_in, t);
            m.set_at("sides_out", sides_out, t);
            m.set_at("corners_in_sides_out", corners_in.min(sides_out), t);
        }
        m
    }

    /// Everything the claims file may ask of the run, from its `circularity` column.
    pub fn measured(&self, s: &Series) -> Measured {
        let mut m = self.measured_at_start();
        let t = s.column("t").unwrap_or_default();
        let circ = s.column("circularity").unwrap_or_default();
        if let Some(k) = t.iter().position(|&x| x >= ROUND_BY - 1e-9) {
            m.set_at("circularity_t2", circ[k], t[k]);
        }
        if let (Some(&t_end), Some(&c)) = (t.last(), circ.last()) {
            m.set_at("circularity_end", c, t_end);
        }
        m
    }

    /// The claims' checks from `m`, the one at t = 2 s unresolved if the run ends before.
    fn claims(&self, m: &Measured, s: &Series) -> Vec<ClaimCheck> {
        let mut out = claim_checks(&self.file, Of::Run, None, m);
        let t_end = s.column("t").and_then(|t| t.last().copied()).unwrap_or(0.0);
        for c in out.iter_mut().filter(|c| c.value == "circularity_t2") {
            if !m.has("circularity_t2") {
                c.check.mark_unresolved(&format!(
                    "the run ends at t = {t_end:.3} s, before t = {ROUND_BY} s"
                ));
            }
        }
        out
    }

    /// The claims' checks of a run that reached its end: unresolved where the series'
    /// `integrity` or `mixing` column shows the body was not one body with a sharp interface.
    pub fn checks(&self, s: &Series) -> Vec<Check> {
        let m = self.measured(s);
        let mut out: Vec<Check> = self.claims(&m, s).into_iter().map(|c| c.check).collect();
        let what = if self.phase_is_gas { "bubble" } else { "drop" };
        unresolved_unless_one_body(&mut out, s, what, |c| c.unresolved.is_none());
        out
    }

    /// The claims' checks the samples before a divergence decide.
    pub fn checks_before_divergence(&self, s: &Series) -> Vec<Check> {
        let m = self.measured_at_start();
        self.claims(&m, s)
            .into_iter()
            .filter(|c| m.has(&c.value))
            .map(|c| c.check)
            .collect()
    }

    /// What the first samples recorded, for a checkpoint (bit-exact).
    pub fn save_state(&self) -> serde_json::Value {
        let motion = self.first_motion;
        serde_json::json!({
            "corner_share_bits": self.corner_force_share.map(f64::to_bits),
            "first_motion_bits": motion.map(|(t, a, b)| [t.to_bits(), a.to_bits(), b.to_bits()]),
        })
    }

    /// Restores what [`SquareClaims::save_state`] returned.
    pub fn load_state(&mut self, state: &serde_json::Value) {
        fn bits(v: &serde_json::Value) -> Option<f64> {
            v.as_u64().map(f64::from_bits)
        }
        self.corner_force_share = bits(&state["corner_share_bits"]);
        self.first_motion = state["first_motion_bits"].as_array().and_then(|a| {
            let v: Vec<f64> = a.iter().filter_map(bits).collect();
            (v.len() == 3).then(|| (v[0], v[1], v[2]))
        });
    }
}
