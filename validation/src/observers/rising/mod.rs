//! Rising bubbles: the paper's case A (one bubble in a 2 m x 8 m bed, ρ_g/ρ_f = 0.11-0.55)
//! and case B (two bubbles, 'lb' and 'ub', in a 2 m x 10 m bed, 0.11-0.44), Zhang et al.
//! 2022 Section 4, Table 3.
//!
//! Probes per phase and per bubble (particles tagged by the block they started in,
//! `probes`): the plain particle means (1/N Σ over all N of the group, as Eqs. 17-19 are
//! written) of the vertical velocity (Eq. 17), the density (Eq. 18), |f_S| and the magnitude of
//! the mean f_S (Eq. 19, N/m³), the curvature over the interface particles and κ̄ of Eq. 19
//! over all of them (1/m), the STF power f_S·v (Eq. 19, W/m³), h (m) and the height; the gas's
//! centroid, top, area, contour circularity, deformation, integrity and mixing; in case B the
//! smallest 'lb'-'ub' gap and the time the bubbles first touch. The claims file
//! (`validation/claims.toml`) turns what the series gives (`summary`) into checks per run and,
//! over the density ratios, per sweep ([`sweep_a`], [`sweep_b`]); case B against case A is
//! [`b_against_a`].

mod eos_bound;
mod probes;
mod resolved;
mod summary;
mod sweep;

pub use sweep::{b_against_a, sweep_a, sweep_b};

use super::Observer;
use crate::judge::claims::{checks::checks as claim_checks, data::Of};
use crate::results::{Check, CheckSpec, Expect, Series};
use probes::{Group, PairProbe};
use solver::case::Case;
use solver::scheme::Simulation;
use summary::summarise;

/// The run stops when the highest gas particle is this close to the lid, m (the bubble has
/// 'risen close to the top', paper Sec. 4.1.1). Runs that went on spread gas along the lid at
/// Mach ~0.5 and pushed liquid through the top corners (bubble-pair at Δx = 0.1 m, t = 8.56 s;
/// rising-bubble with explicit buoyancy, t = 8.41 s).
const TOP_GAP: f64 = 0.25;
/// The bubble's diameter in both cases, m (paper Table 3).
const DIAMETER: f64 = 1.0;
/// The largest flow speed a weakly compressible run may reach, as a share of the liquid's
/// reference sound speed (c0 ≥ 10 × the largest flow speed: Monaghan 1994).
const WEAKLY_COMPRESSIBLE_MACH: f64 = 0.1;
/// Width of the centred moving average taken before reading a peak velocity, s.
const SMOOTH: f64 = 1.0;

/// Observer of a rising-bubble run (either case).
pub struct Rising {
    groups: Vec<Group>,
    gas: u8,
    lid: f64,
    ratio: f64,
    /// The case file's name, which the claims file's ladders name.
    file: String,
    /// Case B's pair of bubbles.
    pair: Option<PairProbe>,
    finished: bool,
    /// The hydrostatics of the case's EOS, when it starts from a hydrostatic column.
    column: Option<eos_bound::Column>,
    /// The liquid's reference sound speed (γ p_r/ρ0)^½, m/s.
    c0: f64,
}

impl Rising {
    pub(crate) fn new(case: &Case) -> Self {
        let liquid = case.phase_index(&case.blocks[0].phase).unwrap_or(0) as u8;
        let gas = 1 - liquid;
        let (groups, pair) = probes::groups(case, gas, liquid);
        Rising {
            groups,
            gas,
            lid: case.domain.max[1],
            ratio: case.phases[gas as usize].rho0 / case.phases[liquid as usize].rho0,
            file: case.name.clone(),
            pair,
            finished: false,
            column: eos_bound::Column::of(case, liquid as usize, gas as usize),
            c0: {
                let p = &case.phases[liquid as usize];
                (p.eos.gamma * p.eos.p_r / p.rho0).sqrt()
            },
        }
    }

    fn merged_at(&self) -> Option<f64> {
        self.pair.as_ref().and_then(|p| p.merged_at)
    }
}

impl Observer for Rising {
    fn columns(&self) -> Vec<String> {
        probes::columns(&self.groups, self.pair.is_some())
    }

    fn sample(&mut self, sim: &Simulation) -> Vec<f64> {
        let (row, top) = probes::sample(sim, &self.groups, self.gas, self.pair.as_mut());
        if top >= self.lid - TOP_GAP {
            self.finished = true;
        }
        row
    }

    fn finished(&self) -> bool {
        self.finished
    }

    /// Every 2 s (the paper's Figures 5, 6 and 11 are sequences of snapshots).
    fn snapshot_times(&self) -> Vec<f64> {
        (1..=12).map(|k| 2.0 * k as f64).collect()
    }

    fn save_state(&self) -> serde_json::Value {
        serde_json::json!({ "finished": self.finished, "merged_at": self.merged_at().map(f64::to_bits) })
    }

    fn load_state(&mut self, st: &serde_json::Value) {
        self.finished = st["finished"].as_bool().unwrap_or(false);
        if let Some(p) = self.pair.as_mut() {
            p.merged_at = st["merged_at"].as_u64().map(f64::from_bits);
        }
    }

    fn checks(&self, s: &Series) -> Vec<Check> {
        let m = summarise(s, self.lid, self.pair.is_some(), self.merged_at());
        let claims = claim_checks(&self.file, Of::Run, Some(self.ratio), &m);
        let mut checks = vec![self.reached_top(&m)];
        let mut on_body = Vec::new();
        for c in claims {
            if c.needs_body {
                on_body.push(c.check.id.clone());
            }
            checks.push(c.check);
        }
        checks.push(self.mach_check(s));
        resolved::mark(&mut checks, s, self.lid, self.pair.is_some(), |c| {
            on_body.contains(&c.id)
        });
        checks
    }

    fn extra(&self, s: &Series) -> serde_json::Value {
        let m = summarise(s, self.lid, self.pair.is_some(), self.merged_at());
        let t = s.column("t").unwrap_or_default();
        let end = t.iter().position(|&x| x >= m.get("t_end_point"));
        serde_json::json!({
            "ratio": self.ratio,
            "measures": m.to_json(),
            "eos_density_drop": self.eos_drop(s, "gas", end),
            "eos_density_drop_lb": self.eos_drop(s, "lb", end),
            "eos_density_drop_ub": self.eos_drop(s, "ub", end),
        })
    }
}

impl Rising {
    /// The highest gas particle reached the lid.
    fn reached_top(&self, m: &crate::judge::claims::checks::Measured) -> Check {
        Check::from(CheckSpec {
            id: "reached_top".into(),
            metric: "height of the highest gas particle at the end of the run (the run stops once it is within 0.25 m of the lid)".into(),
            at: Some(m.get("t_end")),
            value: m.get("top_end"),
            expect: Expect::at_least(self.lid - TOP_GAP, 0.0),
            unit: "m".into(),
            source: "paper Sec. 4.1.1 and 4.2: the bubbles rise to the top (Figures 5, 6, 11)".into(),
            basis: "a run that ends below this has not reached what the claims describe".into(),
        })
    }

    /// Whether the run stayed weakly compressible: the largest particle speed sampled over
    /// the run against the liquid's reference sound speed.
    fn mach_check(&self, s: &Series) -> Check {
        let col = s.column("max_speed").unwrap_or_default();
        let (k, vmax) = col
            .iter()
            .copied()
            .enumerate()
            .fold((0, f64::NAN), |best, (k, v)| {
                if best.1.is_nan() || v > best.1 {
                    (k, v)
                } else {
                    best
                }
            });
        Check::from(CheckSpec {
            id: "mach_number".into(),
            metric: format!(
                "largest particle speed over the run / the liquid's reference sound speed c0 = {:.3} m/s",
                self.c0
            ),
            at: s.column("t").and_then(|t| t.get(k).copied()),
            value: vmax / self.c0,
            expect: Expect::at_most(WEAKLY_COMPRESSIBLE_MACH, 0.0),
            unit: "-".into(),
            source: "weakly compressible SPH: c0 ≥ 10 × the largest flow speed keeps density variations near 1 % (Monaghan 1994)".into(),
            basis: "the rule the weakly compressible variants are built to; not a claim of the paper, which states p_r = 1 Pa".into(),
        })
    }

    /// What the hydrostatics of the EOS give for the density drop of group `g` to the end
    /// point (the sample `end`; [`eos_bound::Column::expected_drop`]); NaN without a
    /// hydrostatic column, the group or an end point.
    fn eos_drop(&self, s: &Series, g: &str, end: Option<usize>) -> f64 {
        let (Some(col), Some(y), Some(rho), Some(end)) = (
            &self.column,
            s.column(&format!("{g}_y")),
            s.column(&format!("{g}_rho")),
            end,
        ) else {
            return f64::NAN;
        };
        col.expected_drop(&y, &rho, end)
    }
}
