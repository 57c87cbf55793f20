//! The registry built from the embedded case files: each file's runs (its levels, its
//! variants at theirs), with their overrides resolved per profile, their observer and
//! ensemble members, and the derived results the files declare.

use super::file::{self, DerivedKind, Loaded, ObserverKind};
use super::Profile;
use crate::observers::{declared, Observer};
use crate::results::CaseResult;
use solver::case::Case;
use solver::error::CaseError;
use std::sync::OnceLock;

mod embedded {
    include!(concat!(env!("OUT_DIR"), "/case_files.rs"));
}

/// The overrides of one run, in the order they apply.
pub(super) type Resolved = Vec<(String, toml::Value)>;

/// A registered case: a case file with its resolved overrides.
#[derive(Debug, Clone)]
pub struct Registered {
    /// Name, also the output folder.
    pub name: String,
    /// One line for `list`: the file's summary, the variant's reason, the level's summary.
    pub summary: String,
    /// The file's summary (`[harness] summary`).
    pub file_summary: String,
    /// The case file's path, for messages (`validation/cases/<file>`).
    pub file: String,
    /// Its text.
    pub toml: &'static str,
    /// The variant's name, if the run is one.
    pub variant: Option<String>,
    /// Why the variant is run, if the run is one.
    pub reason: Option<String>,
    /// The level's summary, if the run is at one.
    pub level: Option<String>,
    /// The overrides per profile (quick, standard, paper).
    pub(super) overrides: [Resolved; 3],
    /// The observer the file names.
    pub(super) observer: Option<ObserverKind>,
    /// The phase it measures.
    pub(super) body: Option<String>,
    /// Ensemble members per profile.
    pub(super) members: file::Members,
}

impl Registered {
    /// The case with its overrides for `profile` and the user's `--set`s applied, in that
    /// order, and the probes and checks it declares.
    pub fn load(&self, profile: Profile, sets: &[(String, String)]) -> Result<Loaded, CaseError> {
        let mut o = self.overrides[index(profile)].clone();
        o.extend(file::parsed(sets));
        file::load(self.toml, &self.file, &o)
    }

    /// The observer of a loaded case: the file's, followed by the probes and checks the file
    /// declares.
    pub fn observe(&self, loaded: &Loaded) -> Result<Box<dyn Observer>, CaseError> {
        let own = observer(
            self.observer,
            self.body.as_deref(),
            &loaded.case,
            &self.file,
        )?;
        let declared = loaded.declared(&self.file, None)?;
        Ok(declared::WithDeclared::boxed(own, declared))
    }

    /// Ensemble members in `profile` when `--ensemble` is not given.
    pub fn members(&self, profile: Profile) -> u64 {
        self.members.of(profile)
    }

    /// The overrides in `profile`, in the order they apply (for tests and `list`).
    pub fn overrides(&self, profile: Profile) -> &[(String, toml::Value)] {
        &self.overrides[index(profile)]
    }
}

fn index(p: Profile) -> usize {
    match p {
        Profile::Quick => 0,
        Profile::Standard => 1,
        Profile::Paper => 2,
    }
}

pub(super) const PROFILES: [Profile; 3] = [Profile::Quick, Profile::Standard, Profile::Paper];

/// The observer `kind` of a case (none: the declared probes alone), measuring the phase
/// named `body`.
pub fn observer(
    kind: Option<ObserverKind>,
    body: Option<&str>,
    case: &Case,
    file: &str,
) -> Result<Box<dyn Observer>, CaseError> {
    use crate::observers::{
        dam_break, hysing, laplace, relaxation, rising, rounding, still_tank, FileOnly, Generic,
    };
    let phase = || -> Result<u8, CaseError> {
        let name = body.ok_or_else(|| {
            CaseError::invalid(
                file,
                "harness.body",
                "this observer measures a phase: name it",
            )
        })?;
        case.phase_index(name).map(|k| k as u8).ok_or_else(|| {
            let names: Vec<&str> = case.phases.iter().map(|p| p.name.as_str()).collect();
            CaseError::invalid(
                file,
                "harness.body",
                format!("no phase named {name:?}; the phases are {names:?}"),
            )
        })
    };
    let two_phase = case.phases.len() > 1;
    Ok(match kind {
        None => Box::new(FileOnly),
        Some(ObserverKind::Generic) => Box::new(Generic),
        Some(ObserverKind::WetDamBreak) => Box::new(dam_break::WetDamBreak::new(case)),
        Some(ObserverKind::DryDamBreak) => Box::new(dam_break::DryDamBreak::new(case)),
        Some(ObserverKind::StillTank) => Box::new(still_tank::StillTank::new(case)),
        Some(ObserverKind::Laplace) => Box::new(laplace::Laplace::new(case, phase()?)),
        Some(ObserverKind::Relaxation) => {
            Box::new(relaxation::Relaxation::new(case, phase()?, two_phase))
        }
        Some(ObserverKind::Rounding) => Box::new(rounding::Rounding::new(case, phase()?)),
        Some(ObserverKind::Rising) => Box::new(rising::Rising::new(case)),
        Some(ObserverKind::Hysing) => Box::new(hysing::Hysing::new(case)),
    })
}

/// A case file given by its path (not registered): its `[profiles.<profile>]` overrides and
/// then `sets` applied, the observer its `[harness]` names (without one, the generic probes),
/// and its declared probes and checks (CSV paths relative to the file's folder).
pub fn load_path(
    path: &std::path::Path,
    profile: Profile,
    sets: &[(String, String)],
) -> Result<(Loaded, Box<dyn Observer>), CaseError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| CaseError::Io {
        file: name.clone(),
        problem: e.to_string(),
    })?;
    let sections = file::split(&text, &name, &[])?.sections;
    let mut o: Resolved = sections
        .profiles
        .of(profile)
        .iter()
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    o.extend(file::parsed(sets));
    let loaded = file::load(&text, &name, &o)?;
    let (kind, body) = match &loaded.sections.harness {
        Some(h) => (h.observer, h.body.clone()),
        None => (Some(ObserverKind::Generic), None),
    };
    let own = observer(kind, body.as_deref(), &loaded.case, &name)?;
    let declared = loaded.declared(&name, path.parent())?;
    Ok((loaded, declared::WithDeclared::boxed(own, declared)))
}

/// A result computed from other results.
#[derive(Debug, Clone)]
pub struct Derived {
    /// Name, also the output folder.
    pub name: String,
    /// One line for `list`.
    pub summary: String,
    /// The results it needs, in the order its kind reads them.
    pub inputs: Vec<String>,
    /// How it is computed.
    pub kind: DerivedKind,
    /// The case file that declares it, for messages and the report's grouping.
    pub file: String,
}

impl Derived {
    /// Builds it from the inputs (in the order of `inputs`).
    pub fn derive(&self, inputs: &[CaseResult]) -> CaseResult {
        let f = match self.kind {
            DerivedKind::Convergence => crate::judge::convergence::derive,
            DerivedKind::Errors => crate::judge::convergence::derive_errors,
            DerivedKind::Hysing => crate::observers::hysing::convergence,
            DerivedKind::SweepA => crate::observers::rising::sweep_a,
            DerivedKind::SweepB => crate::observers::rising::sweep_b,
            DerivedKind::BAgainstA => crate::observers::rising::b_against_a,
        };
        f(&self.name, inputs)
    }
}

/// Every registered case and derived result.
struct Registry {
    cases: Vec<Registered>,
    derived: Vec<Derived>,
}

fn built() -> &'static Result<Registry, CaseError> {
    static REGISTRY: OnceLock<Result<Registry, CaseError>> = OnceLock::new();
    REGISTRY.get_or_init(build)
}

/// Whether every embedded case file registers: the first error, naming file and key.
pub fn check_registry() -> Result<(), CaseError> {
    built().as_ref().map(|_| ()).map_err(Clone::clone)
}

fn the() -> &'static Registry {
    built()
        .as_ref()
        .unwrap_or_else(|e| panic!("the embedded case files do not register: {e}"))
}

/// Every registered case: the files in name order, each file's own levels first, then its
/// variants in file order, each at its levels in the order it lists them.
pub fn registry() -> &'static [Registered] {
    &the().cases
}

/// Every derived result, in file order.
pub fn derived() -> &'static [Derived] {
    &the().derived
}

/// A case by name.
pub fn find(name: &str) -> Option<&'static Registered> {
    registry().iter().find(|c| c.name == name)
}

fn build() -> Result<Registry, CaseError> {
    let mut cases = Vec::new();
    let mut derived = Vec::new();
    for (name, text) in embedded::CASE_FILES {
        let (c, d) = super::runs::runs_of(&format!("validation/cases/{name}"), text)?;
        cases.extend(c);
        derived.extend(d);
    }
    super::runs::check_names(&cases, &derived)?;
    Ok(Registry { cases, derived })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_embedded_case_file_registers_and_every_run_loads_with_its_observer() {
        check_registry().unwrap();
        assert!(registry().len() > 100);
        for r in registry() {
            for p in PROFILES {
                let loaded = r
                    .load(p, &[])
                    .unwrap_or_else(|e| panic!("{} ({}): {e}", r.name, p.name()));
                r.observe(&loaded)
                    .unwrap_or_else(|e| panic!("{} ({}): {e}", r.name, p.name()));
            }
        }
    }

    #[test]
    fn the_paper_rising_runs_are_ensembles_of_three_in_the_standard_profile_only() {
        let members = |n: &str| find(n).unwrap_or_else(|| panic!("{n}")).members;
        for name in [
            "rising-bubble-0.11",
            "bubble-pair-0.44-coarse",
            "rising-bubble-0.11-buoyancy",
            "rising-bubble-0.22-fine",
        ] {
            assert_eq!(members(name).of(Profile::Standard), 3, "{name}");
            assert_eq!(members(name).of(Profile::Quick), 1, "{name}");
            assert_eq!(members(name).of(Profile::Paper), 1, "{name}");
        }
        for name in [
            "rising-bubble-0.11-wc",
            "rising-bubble-0.11-morris2000",
            "hysing-tc1-fine",
        ] {
            assert_eq!(members(name).of(Profile::Standard), 1, "{name}");
        }
    }

    #[test]
    fn a_coarse_level_has_twice_the_spacing_and_the_variant_its_sound_speed() {
        let load = |n: &str| find(n).unwrap().load(Profile::Standard, &[]).unwrap().case;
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
        }
        let c0 = |case: &Case, k: usize| {
            let p = &case.phases[k];
            (p.eos.gamma * p.eos.p_r / p.rho0).sqrt()
        };
        // The sound speeds the variants' reasons name.
        assert!((c0(&wc, 0) - 50.0).abs() < 1e-9);
        assert!((c0(&wc_b, 0) - 60.0).abs() < 1e-9);
        assert_eq!(wc_b.phases[0].eos.p_r, wc_b.phases[1].eos.p_r);
        assert_eq!(wc.phases[0].eos.p_r, wc.phases[1].eos.p_r);
        assert_eq!(wc.phases[1].rho0, fine.phases[1].rho0);
        assert_eq!(wc.physics.surface_tension, fine.physics.surface_tension);
    }
}
