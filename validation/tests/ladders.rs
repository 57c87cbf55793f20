//! The claims file's ladders against the registered runs: every run a ladder or a measure
//! names is registered, comes from a case file on the ladder, and each rung changes the case
//! (rung 0 is the paper's scheme as the ladder's words say).

use solver::case::Case;
use std::collections::BTreeMap;
use validation::cases::{derived, find, Profile};
use validation::judge::claims::claims;

fn load(name: &str) -> Case {
    find(name)
        .unwrap_or_else(|| panic!("{name} is not registered"))
        .load(Profile::Standard, &[])
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .case
}

fn registered(name: &str) -> bool {
    find(name).is_some() || derived().iter().any(|d| d.name == name)
}

/// The case as flat `key path → value` pairs, for naming what two cases differ in.
fn flat(case: &Case) -> BTreeMap<String, String> {
    fn walk(prefix: &str, v: &serde_json::Value, out: &mut BTreeMap<String, String>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    walk(&format!("{prefix}.{k}"), x, out);
                }
            }
            serde_json::Value::Array(a) => {
                for (k, x) in a.iter().enumerate() {
                    walk(&format!("{prefix}[{k}]"), x, out);
                }
            }
            _ => {
                out.insert(prefix.to_string(), v.to_string());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk("", &serde_json::to_value(case).unwrap(), &mut out);
    out
}

/// The key paths in which `a` and `b` differ.
fn differences(a: &Case, b: &Case) -> Vec<String> {
    let (fa, fb) = (flat(a), flat(b));
    let mut keys: Vec<String> = fa.keys().chain(fb.keys()).cloned().collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .filter(|k| fa.get(k) != fb.get(k))
        .collect()
}

#[test]
fn every_run_of_a_ladder_is_registered_and_from_a_file_on_it() {
    for l in &claims().ladders {
        for r in l.rungs.iter().chain(&l.readings) {
            let case = load(&r.run);
            assert!(
                l.has_file(&case.name),
                "{}: {} is a run of {}",
                l.name,
                r.run,
                case.name
            );
            if let Some(c) = &r.coarser {
                assert_eq!(
                    load(c).numerics.dx,
                    2.0 * case.numerics.dx,
                    "{}: {c}",
                    l.name
                );
            }
        }
        for r in &l.rungs {
            for s in r.sweep.iter().chain(&r.sweep_coarser) {
                assert!(registered(s), "{}: the sweep {s} is not registered", l.name);
            }
        }
    }
}

#[test]
fn every_run_a_measure_names_is_registered() {
    for c in &claims().claims {
        for m in &c.measures {
            for r in &m.runs {
                assert!(
                    registered(r),
                    "{} {}: {r} is not registered",
                    c.code,
                    m.check
                );
            }
        }
    }
}

#[test]
fn each_rung_changes_the_case() {
    for l in &claims().ladders {
        for w in l.rungs.windows(2) {
            let d = differences(&load(&w[0].run), &load(&w[1].run));
            assert!(
                !d.is_empty(),
                "{}: {} and {} are the same case",
                l.name,
                w[0].run,
                w[1].run
            );
        }
    }
}

#[test]
fn the_rising_ladders_change_one_choice_per_rung_from_the_paper_as_written() {
    let after_the_step = [
        ".numerics.pressure_form",
        ".numerics.kernel",
        ".physics.surface_tension.magnitude",
        ".physics.surface_tension.normal_sign",
        ".numerics.artificial_viscosity",
        ".physics.explicit_buoyancy",
    ];
    for name in ["A", "B"] {
        let l = claims().ladder(name).unwrap();
        let rung = |k: usize| load(&l.rungs[k].run);
        let step = differences(&rung(0), &rung(1));
        assert!(!step.is_empty(), "{name}: rung 0 → 1");
        assert!(
            step.iter().all(|k| k.starts_with(".time.step")),
            "{name}: {step:?}"
        );
        for (k, key) in after_the_step.iter().enumerate() {
            let d = differences(&rung(k + 1), &rung(k + 2));
            let what = format!("{name}: rung {} → {}: {d:?}", k + 1, k + 2);
            assert!(
                !d.is_empty() && d.iter().all(|x| x.starts_with(key)),
                "{what}"
            );
        }
        let paper = flat(&rung(0));
        for (key, value) in [
            (".numerics.kernel", "\"zhang2022\""),
            (".numerics.pressure_form", "\"zhang2022\""),
            (".numerics.artificial_viscosity", "0.0"),
            (".physics.surface_tension.magnitude", "\"literal\""),
            (
                ".physics.surface_tension.normal_sign",
                "\"density_gradient\"",
            ),
            (".time.step.dt", "0.00005"),
        ] {
            assert_eq!(
                paper.get(key).map(String::as_str),
                Some(value),
                "{name}: rung 0's {key}"
            );
        }
    }
}
