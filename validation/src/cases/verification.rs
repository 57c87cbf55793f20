//! Verification cases: flows with exact answers (plane Poiseuille and Couette start-up,
//! the Taylor-Green vortex at Re = 100 and 1000, a 2D drop oscillating in mode 2), each at
//! three resolutions with a convergence study. Their probes and checks are declared in their
//! case files (`validation/cases/*.toml`, `docs/case-format.md`); this module registers the
//! levels, the variants and the studies.

use super::{leak, set, Derived, Observer, Profile, Registered, Series};
use crate::results::Check;
use solver::case::Case;
use solver::scheme::Simulation;

/// One verification case: its file, its levels (name, Δx quick, Δx standard) and its end
/// time in the quick profile.
struct Spec {
    name: &'static str,
    summary: &'static str,
    file: &'static str,
    toml: &'static str,
    levels: [(&'static str, f64, f64); 3],
    quick_end: f64,
    standard_end: Option<f64>,
}

/// Channel levels: 10, 20 and 40 spacings across the channel (15 and 20 in the quick profile;
/// the periodic length 0.8 m must be a whole number of Δx and hold three supports).
const CHANNEL: [(&str, f64, f64); 3] = [
    ("coarse", 0.1, 0.1),
    ("medium", 1.0 / 15.0, 0.05),
    ("fine", 0.05, 0.025),
];

/// Taylor-Green levels: 25, 50 and 100 spacings per period (20, 25, 30 in the quick profile).
const VORTEX: [(&str, f64, f64); 3] = [
    ("coarse", 0.05, 0.04),
    ("medium", 0.04, 0.02),
    ("fine", 1.0 / 30.0, 0.01),
];

const SPECS: [Spec; 5] = [
    Spec {
        name: "poiseuille",
        summary: "plane Poiseuille flow from rest, periodic channel, against the series solution",
        file: "validation/cases/poiseuille.toml",
        toml: include_str!("../../cases/poiseuille.toml"),
        levels: CHANNEL,
        quick_end: 0.5,
        standard_end: None,
    },
    Spec {
        name: "couette",
        summary: "Couette flow from rest under a sliding wall, against the series solution",
        file: "validation/cases/couette.toml",
        toml: include_str!("../../cases/couette.toml"),
        levels: CHANNEL,
        quick_end: 0.5,
        standard_end: None,
    },
    Spec {
        name: "taylor-green-re100",
        summary: "Taylor-Green vortex at Re = 100, doubly periodic: kinetic-energy decay",
        file: "validation/cases/taylor-green-re100.toml",
        toml: include_str!("../../cases/taylor-green-re100.toml"),
        levels: VORTEX,
        quick_end: 0.2,
        standard_end: None,
    },
    Spec {
        name: "taylor-green-re1000",
        summary: "Taylor-Green vortex at Re = 1000, doubly periodic: kinetic-energy decay",
        file: "validation/cases/taylor-green-re1000.toml",
        toml: include_str!("../../cases/taylor-green-re1000.toml"),
        levels: VORTEX,
        quick_end: 0.2,
        standard_end: None,
    },
    Spec {
        name: "oscillating-drop",
        summary: "2D drop oscillating in mode 2: period against linear theory, decay rate",
        file: "validation/cases/oscillating-drop.toml",
        toml: include_str!("../../cases/oscillating-drop.toml"),
        levels: [
            ("coarse", 0.04, 0.02),
            ("medium", 1.0 / 30.0, 1.0 / 75.0),
            ("fine", 0.025, 0.01),
        ],
        quick_end: 0.7,
        standard_end: Some(0.8),
    },
];

/// The overrides of spec C at level L.
fn level<const C: usize, const L: usize>(p: Profile) -> Vec<(String, String)> {
    let s = &SPECS[C];
    let (_, quick, standard) = s.levels[L];
    match p {
        Profile::Quick => vec![set("numerics.dx", quick), set("time.end", s.quick_end)],
        _ => {
            let mut o = vec![set("numerics.dx", standard)];
            if let Some(end) = s.standard_end {
                o.push(set("time.end", end));
            }
            o
        }
    }
}

/// The overrides of one level in one profile.
type LevelFn = fn(Profile) -> Vec<(String, String)>;

const PROFILES: [[LevelFn; 3]; 5] = [
    [level::<0, 0>, level::<0, 1>, level::<0, 2>],
    [level::<1, 0>, level::<1, 1>, level::<1, 2>],
    [level::<2, 0>, level::<2, 1>, level::<2, 2>],
    [level::<3, 0>, level::<3, 1>, level::<3, 2>],
    [level::<4, 0>, level::<4, 1>, level::<4, 2>],
];

/// No probes of its own: a verification case is what its file declares.
struct FileOnly;

impl Observer for FileOnly {
    fn columns(&self) -> Vec<String> {
        Vec::new()
    }
    fn sample(&mut self, _sim: &Simulation) -> Vec<f64> {
        Vec::new()
    }
    fn checks(&self, _series: &Series) -> Vec<Check> {
        Vec::new()
    }
}

fn declared(_: &Case) -> Box<dyn Observer> {
    Box::new(FileOnly)
}

/// The levels of spec `c`, with `variant` overrides appended and `suffix` after the name.
fn levels(c: usize, suffix: &str, summary: &str, variant: &[(String, String)]) -> Vec<Registered> {
    let s = &SPECS[c];
    (0..3)
        .map(|l| {
            let (level, _, dx) = s.levels[l];
            Registered {
                name: leak(format!("{}{suffix}-{level}", s.name)),
                summary: leak(format!(
                    "{}{summary}, {level} (Δx = {dx:.4} m standard)",
                    s.summary
                )),
                file: s.file,
                toml: s.toml,
                variant: variant.to_vec(),
                profile: PROFILES[c][l],
                observer: declared,
            }
        })
        .collect()
}

/// The channel cases without the kernel gradient correction their files turn on.
const UNCORRECTED: &str = "-uncorrected";

/// Every verification case at every level: the files as they are, the channel flows also
/// without the kernel gradient correction, the drop also with the CSF models.
pub fn register() -> Vec<Registered> {
    let mut out = Vec::new();
    for c in 0..SPECS.len() {
        out.extend(levels(c, "", "", &[]));
    }
    for c in [0, 1] {
        out.extend(levels(
            c,
            UNCORRECTED,
            "; without the kernel gradient correction",
            &[set("numerics.kernel_correction", "none")],
        ));
    }
    for m in super::OTHER_MODELS {
        out.extend(levels(
            4,
            leak(format!("-{m}")),
            leak(format!("; {m} surface tension")),
            &[set("physics.surface_tension.model", m)],
        ));
    }
    out
}

/// The convergence study of each family of levels registered above.
pub fn studies() -> Vec<Derived> {
    let mut families: Vec<String> = SPECS.iter().map(|s| s.name.to_string()).collect();
    families.extend(["poiseuille", "couette"].map(|n| format!("{n}{UNCORRECTED}")));
    families.extend(super::OTHER_MODELS.map(|m| format!("oscillating-drop-{m}")));
    families
        .into_iter()
        .map(|f| Derived {
            name: leak(format!("{f}-convergence")),
            summary: leak(format!(
                "{f} over three resolutions: the error of each check and its observed order"
            )),
            inputs: ["coarse", "medium", "fine"]
                .iter()
                .map(|l| leak(format!("{f}-{l}")))
                .collect(),
            derive: crate::convergence::derive_errors,
        })
        .collect()
}
