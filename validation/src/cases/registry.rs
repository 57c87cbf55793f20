//! The registry built from the embedded case files: each file's runs (its levels, its
//! variants at theirs), with their overrides resolved per profile, their observer and
//! ensemble members, and the derived results the files declare.

use super::file::{self, DerivedKind, Harness, Level, Loaded, ObserverKind, Sections, Variant};
use super::{declared, Observer, Profile};
use crate::results::CaseResult;
use solver::case::Case;
use solver::error::CaseError;
use std::sync::OnceLock;

mod embedded {
    include!(concat!(env!("OUT_DIR"), "/case_files.rs"));
}

/// The overrides of one run, in the order they apply.
type Resolved = Vec<(String, toml::Value)>;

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
    overrides: [Resolved; 3],
    /// The observer the file names.
    observer: Option<ObserverKind>,
    /// The phase it measures.
    body: Option<String>,
    /// Ensemble members per profile.
    members: file::Members,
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
        let declared = declared::Declared::new(loaded, &self.file, None)?;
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

const PROFILES: [Profile; 3] = [Profile::Quick, Profile::Standard, Profile::Paper];

/// The observer `kind` of a case (none: the declared probes alone), measuring the phase
/// named `body`.
pub fn observer(
    kind: Option<ObserverKind>,
    body: Option<&str>,
    case: &Case,
    file: &str,
) -> Result<Box<dyn Observer>, CaseError> {
    use super::{dam_break, hysing, rising, rounding, still_tank, surface};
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
        None => Box::new(super::FileOnly),
        Some(ObserverKind::Generic) => Box::new(super::Generic),
        Some(ObserverKind::WetDamBreak) => Box::new(dam_break::WetDamBreak::new(case)),
        Some(ObserverKind::DryDamBreak) => Box::new(dam_break::DryDamBreak::new(case)),
        Some(ObserverKind::StillTank) => Box::new(still_tank::StillTank::new(case)),
        Some(ObserverKind::Laplace) => Box::new(surface::Laplace::new(case, phase()?)),
        Some(ObserverKind::Relaxation) => {
            Box::new(surface::Relaxation::new(case, phase()?, two_phase))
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
    let declared = declared::Declared::new(&loaded, &name, path.parent())?;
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
}

impl Derived {
    /// Builds it from the inputs (in the order of `inputs`).
    pub fn derive(&self, inputs: &[CaseResult]) -> CaseResult {
        let f = match self.kind {
            DerivedKind::Convergence => crate::convergence::derive,
            DerivedKind::Errors => crate::convergence::derive_errors,
            DerivedKind::Hysing => super::hysing::convergence,
            DerivedKind::SweepA => super::rising::sweep_a,
            DerivedKind::SweepB => super::rising::sweep_b,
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
        let (c, d) = runs_of(&format!("validation/cases/{name}"), text)?;
        cases.extend(c);
        derived.extend(d);
    }
    check_names(&cases, &derived)?;
    Ok(Registry { cases, derived })
}

/// The runs and derived results of one case file (`path` names it in messages).
pub fn runs_of(
    path: &str,
    text: &'static str,
) -> Result<(Vec<Registered>, Vec<Derived>), CaseError> {
    let split = file::split(text, path, &[])?;
    let base = split
        .solver
        .get("name")
        .and_then(|v| v.as_str())
        .ok_or_else(|| CaseError::invalid(path, "name", "is required but missing"))?
        .to_string();
    let sections = split.sections;
    let harness = sections
        .harness
        .clone()
        .ok_or_else(|| CaseError::invalid(path, "harness", "is required but missing"))?;
    let runs = FileRuns {
        path,
        base: &base,
        text,
        harness: &harness,
        sections: &sections,
    }
    .all()?;
    let derived = sections
        .derived
        .iter()
        .map(|d| Derived {
            name: d.name.clone(),
            summary: d.summary.clone(),
            inputs: d.inputs.clone(),
            kind: d.kind,
        })
        .collect();
    Ok((runs, derived))
}

/// Names are unique, and a derived result reads registered runs only.
fn check_names(cases: &[Registered], derived: &[Derived]) -> Result<(), CaseError> {
    let mut seen = std::collections::BTreeMap::new();
    for c in cases {
        if let Some(first) = seen.insert(c.name.as_str(), c.file.as_str()) {
            return Err(CaseError::invalid(
                &c.file,
                "variants",
                format!("the run {:?} is also registered by {first}", c.name),
            ));
        }
    }
    for d in derived {
        for (k, input) in d.inputs.iter().enumerate() {
            if !seen.contains_key(input.as_str()) {
                return Err(CaseError::invalid(
                    "validation/cases",
                    format!("derived {:?}: inputs[{k}]", d.name),
                    format!("no registered run named {input:?}"),
                ));
            }
        }
    }
    Ok(())
}

/// One file's runs.
struct FileRuns<'a> {
    path: &'a str,
    base: &'a str,
    text: &'static str,
    harness: &'a Harness,
    sections: &'a Sections,
}

impl FileRuns<'_> {
    fn all(&self) -> Result<Vec<Registered>, CaseError> {
        let mut out = Vec::new();
        for (k, level) in self.harness.levels.iter().enumerate() {
            let key = format!("harness.levels[{k}]");
            out.push(self.run(None, self.level(level, &key)?, false)?);
        }
        for (i, v) in self.sections.variants.iter().enumerate() {
            let key = |k: &str| format!("variants[{i}].{k}");
            if v.levels.is_some() && v.on_level.is_some() {
                return Err(CaseError::invalid(
                    self.path,
                    key("on_level"),
                    "give levels or on_level, not both",
                ));
            }
            if let Some(l) = &v.on_level {
                out.push(self.run(Some(v), self.level(l, &key("on_level"))?, true)?);
                continue;
            }
            let levels = v.levels.clone().unwrap_or_else(|| vec![String::new()]);
            for (k, l) in levels.iter().enumerate() {
                let level = self.level(l, &key(&format!("levels[{k}]")))?;
                out.push(self.run(Some(v), level, false)?);
            }
        }
        Ok(out)
    }

    /// The level named `name` (`""`: none), `key` naming where it was asked for.
    fn level(&self, name: &str, key: &str) -> Result<Option<(&str, &Level)>, CaseError> {
        if name.is_empty() {
            return Ok(None);
        }
        match self.sections.levels.get_key_value(name) {
            Some((n, l)) => Ok(Some((n.as_str(), l))),
            None => Err(CaseError::invalid(
                self.path,
                key,
                format!(
                    "no level named {name:?}; the levels are {:?}",
                    self.sections.levels.keys().collect::<Vec<_>>()
                ),
            )),
        }
    }

    /// The chain of `first` and what it extends, root first; `key` names an item's
    /// `extends` in messages.
    fn chain<'b, T>(
        &self,
        first: &'b T,
        find: impl Fn(&str) -> Option<&'b T>,
        extends: impl Fn(&T) -> Option<&String>,
        key: impl Fn(&T) -> String,
    ) -> Result<Vec<&'b T>, CaseError> {
        let mut chain = vec![first];
        loop {
            let last = chain[chain.len() - 1];
            let Some(parent) = extends(last) else { break };
            let p = find(parent).ok_or_else(|| {
                CaseError::invalid(self.path, key(last), format!("nothing named {parent:?}"))
            })?;
            if chain.iter().any(|c| std::ptr::eq(*c, p)) {
                return Err(CaseError::invalid(
                    self.path,
                    key(last),
                    format!("{parent:?} extends itself through its chain"),
                ));
            }
            chain.push(p);
        }
        chain.reverse();
        Ok(chain)
    }

    /// One run: variant `v` (none: the file) at `level`; `on_level`: the level is the
    /// variant's base and gives no suffix.
    fn run(
        &self,
        v: Option<&Variant>,
        level: Option<(&str, &Level)>,
        on_level: bool,
    ) -> Result<Registered, CaseError> {
        let variants = match v {
            Some(v) => self.chain(
                v,
                |n| self.sections.variants.iter().find(|x| x.name == n),
                |x| x.extends.as_ref(),
                |x| {
                    let vs = &self.sections.variants;
                    let i = vs.iter().position(|y| std::ptr::eq(x, y)).unwrap_or(0);
                    format!("variants[{i}].extends")
                },
            )?,
            None => Vec::new(),
        };
        let levels = match level {
            Some((_, l)) => self.chain(
                l,
                |n| self.sections.levels.get(n),
                |x| x.extends.as_ref(),
                |x| {
                    let ls = &self.sections.levels;
                    let name = ls.iter().find(|(_, y)| std::ptr::eq(x, *y)).map(|(n, _)| n);
                    format!("levels.{}.extends", name.map_or("?", |n| n.as_str()))
                },
            )?,
            None => Vec::new(),
        };
        let resolve = |p: Profile| -> Resolved {
            let file = self.sections.profiles.of(p).iter();
            let lv = levels.iter().flat_map(|l| l.overrides(p));
            let vs = variants.iter().flat_map(|v| v.overrides(p));
            file.chain(lv)
                .chain(vs)
                .map(|(k, v)| (k.clone(), v.clone()))
                .collect()
        };
        let mut name = self.base.to_string();
        let mut summary = self.harness.summary.clone();
        if let Some(v) = v {
            name = format!("{name}-{}", v.name);
            summary = format!("{summary}; {}", v.reason);
        }
        if let Some((key, l)) = level {
            let suffix = l.suffix.as_deref().unwrap_or(key);
            if !on_level && !suffix.is_empty() {
                name = format!("{name}-{suffix}");
            }
            summary = format!("{summary} ({})", l.summary);
        }
        let members = variants
            .iter()
            .rev()
            .find_map(|v| v.members)
            .unwrap_or(self.harness.members);
        Ok(Registered {
            name,
            summary,
            file_summary: self.harness.summary.clone(),
            file: self.path.to_string(),
            toml: self.text,
            variant: v.map(|v| v.name.clone()),
            reason: v.map(|v| v.reason.clone()),
            level: level.map(|(_, l)| l.summary.clone()),
            overrides: PROFILES.map(resolve),
            observer: self.harness.observer,
            body: self.harness.body.clone(),
            members,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small case file with a level, as a literal (for `concat!`).
    macro_rules! tank {
        () => {
            r#"
version = 1
name = "tank"
domain = { min = [0.0, 0.0], max = [0.2, 0.2] }
walls = { sides = ["left", "right", "bottom"] }
[[phases]]
name = "water"
rho0 = 1000.0
mu = 1.0e-3
eos = { p_r = 1.0e4, gamma = 7.0 }
[[blocks]]
phase = "water"
shape = { kind = "rectangle", min = [0.0, 0.0], max = [0.2, 0.1] }
[numerics]
dx = 0.01
kernel = "wendland_c2"
eta = 1.3
[time]
end = 1.0
output_interval = 0.1
step = { mode = "adaptive" }
[harness]
summary = "a tank"
observer = "still_tank"
levels = ["", "fine"]
[profiles.quick]
"time.end" = 0.1
[levels.fine]
summary = "Δx = 5 mm"
set = { "numerics.dx" = 0.005 }
quick = { "numerics.dx" = 0.008 }
"#
        };
    }

    fn runs(text: &'static str) -> Result<Vec<Registered>, CaseError> {
        runs_of("t.toml", text).map(|(r, _)| r)
    }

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
    fn a_variant_is_a_few_lines_of_data_at_the_levels_it_names() {
        const WITH_VARIANT: &str = concat!(
            tank!(),
            r#"
[[variants]]
name = "cubic"
reason = "the cubic spline"
levels = ["fine"]
set = { "numerics.kernel" = "cubic_spline" }
"#
        );
        let r = runs(WITH_VARIANT).unwrap();
        let names: Vec<&str> = r.iter().map(|r| r.name.as_str()).collect();
        assert_eq!(names, ["tank", "tank-fine", "tank-cubic-fine"]);
        let cubic = &r[2];
        assert_eq!(cubic.variant.as_deref(), Some("cubic"));
        assert!(
            cubic.summary.contains("the cubic spline"),
            "{}",
            cubic.summary
        );
        let quick = cubic.load(Profile::Quick, &[]).unwrap().case;
        assert_eq!(quick.numerics.dx, 0.008);
        assert_eq!(quick.time.end, 0.1);
        assert_eq!(quick.numerics.kernel.name(), "cubic_spline");
        let standard = cubic.load(Profile::Standard, &[]).unwrap().case;
        assert_eq!((standard.numerics.dx, standard.time.end), (0.005, 1.0));
        // The user's --set comes last.
        let set = [("numerics.dx".to_string(), "0.004".to_string())];
        assert_eq!(
            cubic.load(Profile::Quick, &set).unwrap().case.numerics.dx,
            0.004
        );
    }

    #[test]
    fn a_variant_naming_what_does_not_exist_is_refused_with_its_key() {
        let bad = |text: &'static str| runs(text).unwrap_err().to_string();
        let e = bad(concat!(
            tank!(),
            "[[variants]]\nname = \"v\"\nreason = \"r\"\nlevels = [\"coarse\"]\n"
        ));
        assert_eq!(e, "t.toml: key `variants[0].levels[0]`: no level named \"coarse\"; the levels are [\"fine\"]");
        let e = bad(concat!(
            tank!(),
            "[[variants]]\nname = \"v\"\nreason = \"r\"\nextends = \"w\"\n"
        ));
        assert_eq!(e, "t.toml: key `variants[0].extends`: nothing named \"w\"");
        let e = bad(concat!(
            tank!(),
            "[[variants]]\nname = \"v\"\nreason = \"r\"\nlevels = [\"fine\"]\non_level = \"fine\"\n"
        ));
        assert_eq!(
            e,
            "t.toml: key `variants[0].on_level`: give levels or on_level, not both"
        );
        let e = bad(concat!(
            tank!(),
            "[[variants]]\nname = \"v\"\nreason = \"r\"\nextends = \"v\"\n"
        ));
        assert!(e.contains("extends itself"), "{e}");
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
