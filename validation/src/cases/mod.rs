//! The case registry: every case the harness runs, its profiles and its observer.
//!
//! A case is a TOML file in `validation/cases/` (embedded in the binary, so the harness runs
//! from anywhere), a variant (e.g. the kernel), overrides per profile, and an observer that
//! records probes over time and turns them into checks.

pub mod dam_break;
pub mod declared;
pub mod hysing;
pub mod rising;
pub mod rounding;
pub mod still_tank;
pub mod surface;
pub mod verification;

use crate::results::Check;
use solver::case::Case;
use solver::particles::V2;
use solver::scheme::Simulation;
use solver::surface::Interface;

/// Resolution and length of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Profile {
    /// For tests: all quick runs together well under 5 minutes on 2 cores.
    Quick,
    /// The default: resolved enough that the checks mean something.
    Standard,
    /// The paper's particle counts, Δt and end times.
    Paper,
}

impl Profile {
    /// Name used in results.
    pub fn name(self) -> &'static str {
        match self {
            Profile::Quick => "quick",
            Profile::Standard => "standard",
            Profile::Paper => "paper",
        }
    }
}

/// Probes over time, as a table with `t` first.
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Column names, `t` first.
    pub columns: Vec<String>,
    /// Rows of values.
    pub rows: Vec<Vec<f64>>,
}

impl Series {
    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }
}

/// Records what a case measures and turns it into checks.
pub trait Observer {
    /// Names of the probe columns (without `t`).
    fn columns(&self) -> Vec<String>;
    /// Probe values now (one per column).
    fn sample(&mut self, sim: &Simulation) -> Vec<f64>;
    /// Times at which [`Observer::at_time`] is called and a snapshot written, s.
    fn snapshot_times(&self) -> Vec<f64> {
        Vec::new()
    }
    /// Called at the first step at or after each snapshot time.
    fn at_time(&mut self, _target: f64, _sim: &Simulation) {}
    /// The checks, from the recorded series and snapshots.
    fn checks(&self, series: &Series) -> Vec<Check>;
    /// Case-specific data for the report (and for sweeps over runs), from the recorded series.
    fn extra(&self, _series: &Series) -> serde_json::Value {
        serde_json::Value::Null
    }
    /// State to carry through a checkpoint (what `at_time`/`sample` accumulated).
    fn save_state(&self) -> serde_json::Value {
        serde_json::Value::Null
    }
    /// Restores what [`Observer::save_state`] returned.
    fn load_state(&mut self, _state: &serde_json::Value) {}
    /// Whether the run has reached what it was for (e.g. the bubble reached the top) and may
    /// stop before `time.end`; asked after each sample.
    fn finished(&self) -> bool {
        false
    }
}

/// A registered case.
#[derive(Clone)]
pub struct Registered {
    /// Name, also the output folder.
    pub name: &'static str,
    /// One line for `list`.
    pub summary: &'static str,
    /// Name of the embedded case file.
    pub file: &'static str,
    /// Its text.
    pub toml: &'static str,
    /// Overrides that make this variant (e.g. the kernel).
    pub variant: Vec<(String, String)>,
    /// Overrides per profile.
    pub profile: fn(Profile) -> Vec<(String, String)>,
    /// Builds the observer for a loaded case.
    pub observer: fn(&Case) -> Box<dyn Observer>,
}

impl Registered {
    /// The case with variant and profile overrides and the user's `--set`s applied, in that
    /// order.
    pub fn load(
        &self,
        profile: Profile,
        sets: &[(String, String)],
    ) -> Result<Case, solver::error::CaseError> {
        let mut o = self.variant.clone();
        o.extend((self.profile)(profile));
        o.extend(sets.iter().cloned());
        Case::from_toml_str(self.toml, self.file, &o)
    }

    /// The observer of a loaded case: the registered one, followed by the probes and checks
    /// the case file declares.
    pub fn observe(&self, case: &Case) -> Result<Box<dyn Observer>, solver::error::CaseError> {
        let declared = declared::Declared::new(case, self.file, None)?;
        Ok(declared::WithDeclared::boxed(
            (self.observer)(case),
            declared,
        ))
    }

    /// This case with the kernel gradient correction of Bonet & Lok (1999): named
    /// `<name>-bonet-lok1999`, to be read beside the uncorrected run.
    pub fn with_kernel_correction(&self) -> Registered {
        let mut r = self.clone();
        r.name = leak(format!("{}-bonet-lok1999", self.name));
        r.summary = leak(format!(
            "{}; kernel gradient correction (Bonet & Lok 1999)",
            self.summary
        ));
        r.variant
            .push(set("numerics.kernel_correction", "bonet_lok1999"));
        r
    }

    /// This case with another surface-tension model: named `<name>-<model>`, its
    /// `[physics.surface_tension]` replaced by that model with the case's σ (the options of
    /// the file's own model, e.g. `curve`, are not the other model's), appended to the
    /// variant (the scorecard's columns).
    pub fn with_model(&self, model: &str) -> Registered {
        // σ as the variant leaves it (its last override of σ, else the file's).
        let overridden = self
            .variant
            .iter()
            .rev()
            .find(|(k, _)| k == "physics.surface_tension.sigma")
            .and_then(|(_, v)| v.parse::<f64>().ok());
        let sigma = overridden
            .or_else(|| {
                let t = self.toml.parse::<toml::Table>().ok()?;
                t.get("physics")?
                    .get("surface_tension")?
                    .get("sigma")?
                    .as_float()
            })
            .unwrap_or_else(|| panic!("{} has no [physics.surface_tension] sigma", self.file));
        let mut r = self.clone();
        r.name = leak(format!("{}-{model}", self.name));
        r.summary = leak(format!("{}; {model} surface tension", self.summary));
        r.variant.push(set(
            "physics.surface_tension",
            format!("{{ model = \"{model}\", sigma = {sigma:?} }}"),
        ));
        r
    }
}

/// A name built at registration that lives for the whole run (the registry is built a few
/// times per process, so this leaks a few hundred bytes at most).
pub(crate) fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

/// Geometry of one phase's body: volume-weighted centroid and vertical velocity, area, the
/// highest particle, and the boundary points (the phase's particles flagged as interface,
/// free surface or unfitted interface by the surface-tension stage).
pub(crate) struct Body {
    pub centre: V2,
    pub vy: f64,
    pub area: f64,
    pub top: f64,
    pub boundary: Vec<[f64; 2]>,
}

/// The [`Body`] of `phase` now.
pub(crate) fn body(sim: &Simulation, phase: u8) -> Body {
    let f = &sim.fluid;
    let (mut c, mut vy, mut a) = (V2::zeros(), 0.0, 0.0);
    let mut top = f64::NEG_INFINITY;
    let mut boundary = Vec::new();
    for i in 0..f.len() {
        if f.phase[i] != phase {
            continue;
        }
        let v = f.mass[i] / f.rho[i];
        c += v * f.pos[i];
        vy += v * f.vel[i].y;
        a += v;
        top = top.max(f.pos[i].y);
        if matches!(
            sim.surface.flag.get(i),
            Some(Interface::Interface | Interface::FreeSurface | Interface::NoFit)
        ) {
            boundary.push([f.pos[i].x, f.pos[i].y]);
        }
    }
    Body {
        centre: c / a,
        vy: vy / a,
        area: a,
        top,
        boundary,
    }
}

/// The outline of a phase's body (contour perimeter and circularity,
/// [`crate::metrics::contour`]) and its integrity (share of its particles in its largest
/// connected cluster, [`crate::metrics::cluster`]).
pub(crate) struct BodyShape {
    pub outline: crate::metrics::contour::Outline,
    pub integrity: f64,
}

/// The [`BodyShape`] of `phase` now.
pub(crate) fn body_shape(sim: &Simulation, phase: u8) -> BodyShape {
    let f = &sim.fluid;
    let member: Vec<bool> = f.phase.iter().map(|&p| p == phase).collect();
    let vol: Vec<f64> = f.mass.iter().zip(&f.rho).map(|(m, r)| m / r).collect();
    BodyShape {
        outline: crate::metrics::contour::outline(&f.pos, &vol, &member),
        integrity: integrity(sim, &member),
    }
}

/// The share of the particles `member` selects in their largest connected cluster, over the
/// simulation's neighbour lists ([`crate::metrics::cluster`]).
fn integrity(sim: &Simulation, member: &[bool]) -> f64 {
    let n = sim.fluid.len();
    let lists = sim.fluid_neighbours();
    let pairs = (0..n).flat_map(|i| lists.get(i).iter().map(move |&j| (i, j as usize)));
    crate::metrics::cluster::largest_cluster_share(n, member, pairs)
}

/// The share of the particles of `phase` that started in `block` in their largest connected
/// cluster ([`crate::metrics::cluster`]): one bubble's integrity while others share its phase.
pub(crate) fn block_integrity(sim: &Simulation, phase: u8, block: u16) -> f64 {
    let f = &sim.fluid;
    let member: Vec<bool> = (0..f.len())
        .map(|i| f.phase[i] == phase && f.block[i] == block)
        .collect();
    integrity(sim, &member)
}

/// Marks the checks in `checks` that `on_body` selects unresolved when the body's integrity
/// (`integrity` at the times `t`; NaN where it does not count) fell below
/// [`crate::metrics::cluster::INTEGRITY_THRESHOLD`] at some sample: what they measure was no
/// longer one body.
pub(crate) fn unresolved_if_broken(
    checks: &mut [Check],
    t: &[f64],
    integrity: &[f64],
    what: &str,
    on_body: impl Fn(&Check) -> bool,
) {
    let threshold = crate::metrics::cluster::INTEGRITY_THRESHOLD;
    let worst = t
        .iter()
        .zip(integrity)
        .filter(|(_, s)| s.is_finite())
        .min_by(|a, b| a.1.total_cmp(b.1));
    if let Some((&at, &share)) = worst {
        if share < threshold {
            let why = format!(
                "the {what} broke up: {:.1} % of its particles in its largest cluster at t = {at:.3} s (below {:.0} %)",
                100.0 * share,
                100.0 * threshold
            );
            for c in checks.iter_mut().filter(|c| on_body(c)) {
                c.mark_unresolved(&why);
            }
        }
    }
}

/// Shorthand for an override pair.
pub fn set(k: &str, v: impl ToString) -> (String, String) {
    (k.to_string(), v.to_string())
}

/// Every registered case, in report order.
pub fn registry() -> Vec<Registered> {
    let mut r = Vec::new();
    r.extend(dam_break::register());
    r.extend(surface::register());
    r.extend(rising::register());
    r.extend(surface::square_bubble_levels());
    r.extend(hysing::register());
    r.extend(still_tank::register());
    r.extend(rounding::register());
    r.extend(verification::register());
    // The paper's kernel with its gradient deficit corrected, beside the uncorrected runs.
    let corrected: Vec<Registered> = KERNEL_CORRECTED
        .iter()
        .map(|name| {
            r.iter()
                .find(|c| c.name == *name)
                .expect("corrected case is registered")
                .with_kernel_correction()
        })
        .collect();
    r.extend(corrected);
    let bases: Vec<Registered> = SCORECARD
        .iter()
        .map(|(_, base)| {
            r.iter()
                .find(|c| c.name == *base)
                .expect("scorecard case is registered")
                .clone()
        })
        .collect();
    for m in OTHER_MODELS {
        r.extend(bases.iter().map(|b| b.with_model(m)));
    }
    r
}

/// The cases with the paper's kernel that also run with the kernel gradient correction.
const KERNEL_CORRECTED: [&str; 4] = [
    "dam-break-wet",
    "dam-break-dry",
    "still-tank-zhang2022-kernel",
    "laplace-drop-zhang2022-kernel",
];

/// The scorecard's tests: (row label, the case that runs it with the paper's model). The
/// square cases use Wendland C2, which the CSF models need.
const SCORECARD: [(&str, &str); 5] = [
    ("Laplace drop (medium)", "laplace-drop-medium"),
    ("square drop (Wendland C2)", "square-drop-wendland-c2"),
    ("square bubble (Wendland C2)", "square-bubble-wendland-c2"),
    ("Hysing test case 1 (medium)", "hysing-tc1-medium"),
    ("rising bubble, ratio 0.11", "rising-bubble-0.11"),
];

/// Surface-tension models run beside the paper's on the scorecard cases.
pub const OTHER_MODELS: [&str; 2] = ["morris2000", "adami2010"];

/// The scorecard: (test, the case each model runs it as), the paper's model first.
pub fn scorecard() -> Vec<(&'static str, Vec<(&'static str, &'static str)>)> {
    SCORECARD
        .iter()
        .map(|&(test, base)| {
            let mut v = vec![("zhang2022", base)];
            v.extend(
                OTHER_MODELS
                    .iter()
                    .map(|m| (*m, leak(format!("{base}-{m}")))),
            );
            (test, v)
        })
        .collect()
}

/// A result computed from other results (a convergence study over resolutions).
pub struct Derived {
    /// Name, also the output folder.
    pub name: &'static str,
    /// One line for `list`.
    pub summary: &'static str,
    /// The results it needs, coarse to fine.
    pub inputs: Vec<&'static str>,
    /// Builds it from the inputs (in the order of `inputs`).
    pub derive: fn(&str, &[crate::results::CaseResult]) -> crate::results::CaseResult,
}

/// Every derived result.
pub fn derived() -> Vec<Derived> {
    let mut d = vec![
        Derived {
            name: "laplace-drop-convergence",
            summary:
                "observed order of convergence and GCI of the Laplace drop over three resolutions",
            inputs: surface::LAPLACE_LEVELS
                .iter()
                .map(|(l, _, _)| leak(format!("laplace-drop-{l}")))
                .collect(),
            derive: crate::convergence::derive,
        },
        Derived {
            name: "hysing-tc1-convergence",
            summary: "Hysing test case 1 over three resolutions: observed orders, GCI, and the finest run against the benchmark with the GCI added to the tolerance",
            inputs: hysing::LEVELS
                .iter()
                .map(|(l, _, _)| leak(format!("hysing-tc1-{l}")))
                .collect(),
            derive: hysing::convergence,
        },
        Derived {
            name: "square-bubble-convergence",
            summary: "square bubble (Wendland C2) over three resolutions: observed orders and GCI",
            inputs: surface::SQUARE_BUBBLE_LEVELS
                .iter()
                .map(|(l, _)| match *l {
                    "medium" => "square-bubble-wendland-c2",
                    l => leak(format!("square-bubble-wendland-c2-{l}")),
                })
                .collect(),
            derive: crate::convergence::derive,
        },
    ];
    d.extend(rising_sweeps());
    d.extend(surface::radius_studies());
    d.extend(verification::studies());
    d
}

/// The sweeps of cases A and B over the density ratio at each level (the paper's spacing,
/// then half and twice it), named and fed like the runs' levels
/// ([`rising::fine_name`], [`rising::coarse_name`]).
fn rising_sweeps() -> Vec<Derived> {
    type Level = (fn(&str) -> String, &'static str, &'static str);
    let levels: [Level; 3] = [
        (
            str::to_string,
            "case A over ρ_g/ρ_f = 0.11-0.55: the trends the paper claims (A1, A3, A4)",
            "case B over ρ_g/ρ_f = 0.11-0.44: the trends the paper claims (B2)",
        ),
        (
            rising::fine_name,
            "the case-A sweep at half the particle spacing (the level the claims judge)",
            "the case-B sweep at half the particle spacing (the level the claims judge)",
        ),
        (
            rising::coarse_name,
            "the case-A sweep at twice the particle spacing",
            "the case-B sweep at twice the particle spacing",
        ),
    ];
    let mut d = Vec::new();
    for (level, summary_a, summary_b) in levels {
        d.push(Derived {
            name: leak(level("rising-bubble-sweep")),
            summary: summary_a,
            inputs: rising::RATIOS_A
                .iter()
                .map(|&r| leak(level(rising::name_a(r, false))))
                .collect(),
            derive: rising::sweep_a,
        });
        d.push(Derived {
            name: leak(level("bubble-pair-sweep")),
            summary: summary_b,
            inputs: rising::RATIOS_B
                .iter()
                .map(|&r| leak(level(rising::name_b(r, false))))
                .collect(),
            derive: rising::sweep_b,
        });
    }
    d
}

/// How many ensemble members a case runs with when `--ensemble` is not given: three for the
/// paper-parameter rising-bubble runs (both levels) in the standard profile (their verdicts
/// have flipped with round-off at this resolution), one otherwise (the weakly compressible
/// variants too: each costs about three of their paper-parameter runs).
pub fn default_members(name: &str, profile: Profile) -> u64 {
    static PAPER_RUNS: std::sync::OnceLock<Vec<&'static str>> = std::sync::OnceLock::new();
    let paper_run = PAPER_RUNS
        .get_or_init(rising::paper_run_names)
        .contains(&name);
    if paper_run && profile == Profile::Standard {
        3
    } else {
        1
    }
}

/// A case by name.
pub fn find(name: &str) -> Option<Registered> {
    registry().into_iter().find(|c| c.name == name)
}

/// Observer for a case file that is not registered: energy and momentum over time, no checks
/// (the file's declared probes and checks follow, [`declared::WithDeclared`]).
pub struct Generic;

impl Observer for Generic {
    fn columns(&self) -> Vec<String> {
        [
            "kinetic_energy",
            "momentum_x",
            "momentum_y",
            "max_speed",
            "mean_density",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    }
    fn sample(&mut self, sim: &Simulation) -> Vec<f64> {
        let f = &sim.fluid;
        let p = f.momentum();
        let vmax = f.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let rho = f.rho.iter().sum::<f64>() / f.len().max(1) as f64;
        vec![f.kinetic_energy(), p.x, p.y, vmax, rho]
    }
    fn checks(&self, _series: &Series) -> Vec<Check> {
        Vec::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_rising_runs_are_ensembles_of_three_in_the_standard_profile_only() {
        for name in [
            "rising-bubble-0.11",
            "bubble-pair-0.44-coarse",
            "rising-bubble-0.11-buoyancy",
        ] {
            assert_eq!(default_members(name, Profile::Standard), 3, "{name}");
            assert_eq!(default_members(name, Profile::Quick), 1, "{name}");
            assert_eq!(default_members(name, Profile::Paper), 1, "{name}");
        }
        for name in [
            "rising-bubble-0.11-wc",
            "rising-bubble-0.11-morris2000",
            "hysing-tc1-fine",
        ] {
            assert_eq!(default_members(name, Profile::Standard), 1, "{name}");
        }
    }

    #[test]
    fn a_coarse_level_has_twice_the_spacing_and_the_variant_its_sound_speed() {
        let load = |n: &str| find(n).unwrap().load(Profile::Standard, &[]).unwrap();
        let (fine, coarse, wc, wc_b) = (
            load("rising-bubble-0.11"),
            load("rising-bubble-0.11-coarse"),
            load("rising-bubble-0.11-wc"),
            load("bubble-pair-0.11-wc"),
        );
        assert_eq!(coarse.numerics.dx, 2.0 * fine.numerics.dx);
        assert_eq!(wc.numerics.dx, fine.numerics.dx);
        for (case, finer) in [
            ("rising-bubble-0.11", "rising-bubble-0.11-fine"),
            ("bubble-pair-0.11", "bubble-pair-0.11-fine"),
        ] {
            assert_eq!(load(finer).numerics.dx, 0.5 * load(case).numerics.dx);
            assert_eq!(load(finer).numerics.dx, 0.05, "{finer}: Δx = 0.05 m");
            assert_eq!(default_members(finer, Profile::Standard), 3, "{finer}");
        }
        let c0 = |case: &Case, k: usize| {
            let p = &case.phases[k];
            (p.eos.gamma * p.eos.p_r / p.rho0).sqrt()
        };
        assert!((c0(&wc, 0) - rising::WC_SOUND_SPEED.0).abs() < 1e-9);
        assert!((c0(&wc_b, 0) - rising::WC_SOUND_SPEED.1).abs() < 1e-9);
        assert_eq!(wc_b.phases[0].eos.p_r, wc_b.phases[1].eos.p_r);
        assert_eq!(wc.phases[0].eos.p_r, wc.phases[1].eos.p_r);
        assert_eq!(wc.phases[1].rho0, fine.phases[1].rho0);
        assert_eq!(wc.physics.surface_tension, fine.physics.surface_tension);
    }
}
