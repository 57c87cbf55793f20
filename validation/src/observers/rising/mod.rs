//! Rising bubbles: the paper's case A (one bubble in a 2 m x 8 m bed, ρ_g/ρ_f = 0.11-0.55)
//! and case B (two bubbles, 'lb' and 'ub', in a 2 m x 10 m bed, 0.11-0.44), Zhang et al.
//! 2022 Section 4, Table 3, with explicit buoyancy (Eq. 6) off and on.
//!
//! Probes per phase and per bubble (particles tagged by the block they started in): mean
//! vertical velocity (Eq. 17), mean density (Eq. 18), mean |f_S| (N/m³), mean curvature of
//! the interface particles (1/m), mean STF power f_S·v (Eq. 19, W/m³), mean smoothing length
//! (m); the gas centroid and circularity; in case B the smallest 'lb'-'ub' particle gap and
//! the time the bubbles merge. Means are plain particle means (1/N Σ), as Eqs. 17-18 are
//! written. The claims A1-A4 and B1-B2 of the paper (Section 4, text only: its figures are
//! not available) become checks per run and, over the density ratios, checks of a sweep
//! (see [`sweep_a`], [`sweep_b`]).

mod claims;
mod eos_bound;
mod summary;
mod sweep;

pub use sweep::{sweep_a, sweep_b};

use super::Observer;
use crate::judge::resolved::unresolved_if_broken;
use crate::probes::body::{block_integrity, body, body_shape};
use crate::results::{CaseResult, Check, CheckSpec, Expect, Series, Status};
use solver::case::Case;
use solver::particles::V2;
use solver::scheme::Simulation;
use solver::surface::Interface;
use summary::summarise;

/// Density ratios of case B (Section 4.2: 0.11-0.44).
pub const RATIOS_B: [f64; 4] = [0.11, 0.22, 0.33, 0.44];

/// The run stops when the highest gas particle is this close to the lid, m (the bubble has
/// 'risen close to the top', paper Sec. 4.1.1). Runs that went on spread gas along the lid at
/// Mach ~0.5 and pushed liquid through the top corners (bubble-pair at Δx = 0.1 m, t = 8.56 s;
/// rising-bubble with explicit buoyancy, t = 8.41 s); a centroid rule missed the arrival
/// when fragments stayed behind.
const TOP_GAP: f64 = 0.25;
/// The bubble's diameter in both cases, m (paper Table 3).
const DIAMETER: f64 = 1.0;
/// Checks of either case that do not need the bubbles to be one body each.
const LIQUID_OR_RUN_CHECKS: [&str; 4] = [
    "reached_top",
    "A3:fluid_density_change",
    "B2:liquid_h_constant",
    "mach_number",
];

/// The largest flow speed a weakly compressible run may reach, as a share of the liquid's
/// reference sound speed (c0 ≥ 10 × the largest flow speed: Monaghan 1994).
const WEAKLY_COMPRESSIBLE_MACH: f64 = 0.1;
/// Width of the centred moving average taken before reading a peak velocity, s.
const SMOOTH: f64 = 1.0;

const TEXT: &str = "assumed: the paper gives this claim in its text only (figures not available) and no spread; the tolerance was fixed before the first run";
const ONE_SIDED: &str =
    "one-sided claim from the paper's text (figures not available): no tolerance beyond it";

/// A group of particles probed together.
#[derive(Clone)]
struct Group {
    name: String,
    phase: u8,
    /// Blocks it takes particles from (empty: the whole phase).
    blocks: Vec<u16>,
}

/// Observer of a rising-bubble run (either case).
pub struct Rising {
    groups: Vec<Group>,
    gas: u8,
    dx: f64,
    lid: f64,
    ratio: f64,
    /// The two bubbles' blocks in case B ('lb', 'ub').
    pair: Option<(u16, u16)>,
    finished: bool,
    merged_at: Option<f64>,
    /// The hydrostatics of the case's EOS, when it starts from a hydrostatic column.
    column: Option<eos_bound::Column>,
    /// The liquid's reference sound speed (γ p_r/ρ0)^½, m/s.
    c0: f64,
}

const PROBES: [&str; 7] = ["vy", "rho", "fs", "kappa", "power", "h", "y"];

impl Rising {
    pub(crate) fn new(case: &Case) -> Self {
        let liquid = case.phase_index(&case.blocks[0].phase).unwrap_or(0) as u8;
        let gas = 1 - liquid;
        let mut groups = vec![
            Group {
                name: "gas".into(),
                phase: gas,
                blocks: vec![],
            },
            Group {
                name: "liquid".into(),
                phase: liquid,
                blocks: vec![],
            },
        ];
        let bubbles: Vec<(u16, String)> = case
            .blocks
            .iter()
            .enumerate()
            .filter(|(_, b)| case.phase_index(&b.phase) == Some(gas as usize))
            .map(|(k, b)| (k as u16, b.label.clone().unwrap_or(format!("b{k}"))))
            .collect();
        let pair = if bubbles.len() == 2 {
            for (k, label) in &bubbles {
                groups.push(Group {
                    name: label.clone(),
                    phase: gas,
                    blocks: vec![*k],
                });
            }
            Some((bubbles[0].0, bubbles[1].0))
        } else {
            None
        };
        Rising {
            groups,
            gas,
            dx: case.numerics.dx,
            lid: case.domain.max[1],
            ratio: case.phases[gas as usize].rho0 / case.phases[liquid as usize].rho0,
            pair,
            finished: false,
            merged_at: None,
            column: eos_bound::Column::of(case, liquid as usize, gas as usize),
            c0: {
                let p = &case.phases[liquid as usize];
                (p.eos.gamma * p.eos.p_r / p.rho0).sqrt()
            },
        }
    }

    fn in_group(g: &Group, phase: u8, block: u16) -> bool {
        phase == g.phase && (g.blocks.is_empty() || g.blocks.contains(&block))
    }
}

impl Observer for Rising {
    fn columns(&self) -> Vec<String> {
        let mut c = Vec::new();
        for g in &self.groups {
            for p in PROBES {
                c.push(format!("{}_{p}", g.name));
            }
        }
        c.extend(
            [
                "gas_x",
                "gas_top",
                "circularity",
                "gas_area",
                "integrity",
                "max_speed",
            ]
            .map(String::from),
        );
        if self.pair.is_some() {
            c.extend(["pair_gap", "merged", "lb_integrity", "ub_integrity"].map(String::from));
        }
        c
    }

    fn sample(&mut self, sim: &Simulation) -> Vec<f64> {
        let f = &sim.fluid;
        let s = &sim.surface;
        let mut row = Vec::new();
        for g in &self.groups {
            let (mut n, mut nk) = (0.0, 0.0);
            let mut acc = [0.0; 7];
            for i in 0..f.len() {
                if !Self::in_group(g, f.phase[i], f.block[i]) {
                    continue;
                }
                let fs = s.accel.get(i).copied().unwrap_or_else(V2::zeros) * f.rho[i];
                n += 1.0;
                acc[0] += f.vel[i].y;
                acc[1] += f.rho[i];
                acc[2] += fs.norm();
                acc[4] += fs.dot(&f.vel[i]);
                acc[5] += f.h[i];
                acc[6] += f.pos[i].y;
                if matches!(
                    s.flag.get(i),
                    Some(Interface::Interface | Interface::FreeSurface)
                ) {
                    acc[3] += s.kappa[i];
                    nk += 1.0;
                }
            }
            for (k, a) in acc.iter().enumerate() {
                let d = if k == 3 { nk } else { n };
                row.push(if d > 0.0 { a / d } else { f64::NAN });
            }
        }
        // Gas body: volume-weighted centroid, area, highest particle, contour circularity,
        // share in the largest cluster.
        let g = body(sim, self.gas);
        let shape = body_shape(sim, self.gas);
        let (c, top, area) = (g.centre, g.top, g.area);
        let max_speed = f.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
        row.extend([
            c.x,
            top,
            shape.outline.circularity,
            area,
            shape.integrity,
            max_speed,
        ]);
        if top >= self.lid - TOP_GAP {
            self.finished = true;
        }
        if let Some((lb, ub)) = self.pair {
            // Smallest distance between a particle of one bubble and one of the other, in Δx,
            // over the neighbour pairs (each pair is looked at from both ends, so this holds
            // whether the lists hold every neighbour or only the later ones).
            let nb = sim.fluid_neighbours();
            let gas_block = |k: usize| (f.phase[k] == self.gas).then_some(f.block[k]);
            let mut gap = f64::INFINITY;
            for i in 0..f.len() {
                let Some(bi) = gas_block(i) else { continue };
                if bi != lb && bi != ub {
                    continue;
                }
                for &j in nb.get(i) {
                    let j = j as usize;
                    let bj = gas_block(j);
                    if (bi == lb && bj == Some(ub)) || (bi == ub && bj == Some(lb)) {
                        gap = gap.min((f.pos[i] - f.pos[j]).norm() / self.dx);
                    }
                }
            }
            // Beyond the neighbour reach the gap is only known to be large.
            let gap = if gap.is_finite() { gap } else { 99.0 };
            if gap < MERGE_GAP && self.merged_at.is_none() {
                self.merged_at = Some(sim.time);
            }
            row.extend([
                gap,
                if self.merged_at.is_some() { 1.0 } else { 0.0 },
                block_integrity(sim, self.gas, lb),
                block_integrity(sim, self.gas, ub),
            ]);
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
        serde_json::json!({ "finished": self.finished, "merged_at": self.merged_at.map(f64::to_bits) })
    }

    fn load_state(&mut self, st: &serde_json::Value) {
        self.finished = st["finished"].as_bool().unwrap_or(false);
        self.merged_at = st["merged_at"].as_u64().map(f64::from_bits);
    }

    fn checks(&self, s: &Series) -> Vec<Check> {
        let m = summarise(s, self.lid, self.pair.is_some(), self.merged_at);
        let mut checks = claims::checks(&m, self.lid, self.ratio, self.pair.is_some());
        checks.push(self.mach_check(s));
        mark_broken_bubbles(&mut checks, s, self.lid, self.pair.is_some());
        checks
    }

    fn extra(&self, s: &Series) -> serde_json::Value {
        let m = summarise(s, self.lid, self.pair.is_some(), self.merged_at);
        serde_json::json!({
            "ratio": self.ratio,
            "peak_gas": m.peak_gas,
            "t_peak_gas": m.t_peak_gas,
            "peak_liquid": m.peak_liquid,
            "t_top": m.t_top,
            "gas_density_drop": m.gas_density_drop,
            "mean_gas_h": m.mean_gas_h,
            "mean_gas_power": m.mean_gas_power,
            "liquid_h_mean": m.liquid_h_mean,
            "peaks": m.peak,
            "drops": m.drop,
            "merged_at": m.merged_at,
            "eos_density_drop": self.eos_drop(s, "gas"),
            "eos_density_drop_lb": self.eos_drop(s, "lb"),
            "eos_density_drop_ub": self.eos_drop(s, "ub"),
        })
    }
}

impl Rising {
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

    /// What the hydrostatics of the EOS give for the density drop of group `g` (its mean
    /// height at its largest and at its final mean density, [`eos_bound::Column::drop`]);
    /// NaN without a hydrostatic column or without the group.
    fn eos_drop(&self, s: &Series, g: &str) -> f64 {
        let (Some(col), Some(y), Some(rho)) = (
            &self.column,
            s.column(&format!("{g}_y")),
            s.column(&format!("{g}_rho")),
        ) else {
            return f64::NAN;
        };
        col.expected_drop(&y, &rho)
    }
}

/// Two gas particles of different bubbles closer than this (in Δx) have merged.
const MERGE_GAP: f64 = 1.5;

/// Marks the claims on the bubbles (every check but [`LIQUID_OR_RUN_CHECKS`]) unresolved
/// when a bubble they measure broke up before it was within two diameters of the lid
/// ([`judged_integrity`]).
fn mark_broken_bubbles(checks: &mut [Check], s: &Series, lid: f64, pair: bool) {
    let t = s.column("t").unwrap_or_default();
    unresolved_if_broken(checks, &t, &judged_integrity(s, lid, pair), "bubble", |c| {
        !LIQUID_OR_RUN_CHECKS.contains(&c.id.as_str())
    });
}

/// The integrity each sample of `s` judges the bubbles by (NaN where it does not count): in
/// case A (`pair` false) the gas's share in its largest cluster; in case B each bubble's own
/// share ('lb_integrity', 'ub_integrity', the smaller of the two) until the bubbles merge,
/// the gas's share from then on; only while the gas's top is more than two diameters below
/// the lid at height `lid`.
fn judged_integrity(s: &Series, lid: f64, pair: bool) -> Vec<f64> {
    let col = |n: &str| s.column(n).unwrap_or_default();
    let at = |c: &[f64], k: usize| c.get(k).copied().unwrap_or(f64::NAN);
    let (top, gas) = (col("gas_top"), col("integrity"));
    let (merged, lb, ub) = (col("merged"), col("lb_integrity"), col("ub_integrity"));
    (0..gas.len())
        .map(|k| {
            let whole = !pair || at(&merged, k) > 0.5;
            let share = if whole {
                gas[k]
            } else {
                at(&lb, k).min(at(&ub, k))
            };
            if at(&top, k) < lid - 2.0 * DIAMETER {
                share
            } else {
                f64::NAN
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(columns: &[&str], rows: &[&[f64]]) -> Series {
        Series {
            columns: columns.iter().map(|c| c.to_string()).collect(),
            rows: rows.iter().map(|r| r.to_vec()).collect(),
        }
    }

    #[test]
    fn case_a_is_judged_by_the_gas_share_while_the_top_is_two_diameters_below_the_lid() {
        let s = series(
            &["t", "gas_top", "integrity"],
            &[&[0.0, 1.5, 1.0], &[1.0, 5.9, 0.97], &[2.0, 6.1, 0.5]],
        );
        let k = judged_integrity(&s, 8.0, false);
        assert_eq!(&k[..2], &[1.0, 0.97]);
        assert!(k[2].is_nan(), "within two diameters of the lid: not judged");
    }

    #[test]
    fn case_b_is_judged_by_each_bubble_until_the_merge_then_by_the_gas() {
        let cols = [
            "t",
            "gas_top",
            "integrity",
            "merged",
            "lb_integrity",
            "ub_integrity",
        ];
        let s = series(
            &cols,
            &[
                // Two whole bubbles: half the gas each, each one body.
                &[0.0, 3.0, 0.5, 0.0, 1.0, 1.0],
                // 'ub' sheds a fifth of its particles before the merge.
                &[1.0, 4.0, 0.5, 0.0, 1.0, 0.8],
                // Merged: the gas's share counts.
                &[2.0, 5.0, 0.96, 1.0, 0.6, 0.4],
            ],
        );
        assert_eq!(judged_integrity(&s, 10.0, true), vec![1.0, 0.8, 0.96]);
        let mut checks = vec![
            Check::from(CheckSpec {
                id: "B1:lb_density_reduction".into(),
                metric: String::new(),
                at: None,
                value: 0.3,
                expect: Expect::abs(0.3, 0.1),
                unit: "-".into(),
                source: String::new(),
                basis: String::new(),
            }),
            Check::from(CheckSpec {
                id: "B2:liquid_h_constant".into(),
                metric: String::new(),
                at: None,
                value: 0.0,
                expect: Expect::abs(0.0, 0.01),
                unit: "-".into(),
                source: String::new(),
                basis: String::new(),
            }),
        ];
        mark_broken_bubbles(&mut checks, &s, 10.0, true);
        assert!(
            checks[0].unresolved.is_some(),
            "the bubble check is unresolved"
        );
        assert!(
            checks[1].unresolved.is_none(),
            "the liquid's check is judged"
        );
        assert!(checks[1].pass);
    }
}
