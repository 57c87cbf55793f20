//! One case file's runs: its own levels, then its variants at theirs, each with its overrides
//! resolved per profile (the order is the module doc of [`super::file`]), and the derived
//! results it declares.

use super::file::{self, Harness, Level, Sections, Variant};
use super::registry::{Derived, Registered, Resolved, PROFILES};
use super::Profile;
use solver::error::CaseError;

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
            file: path.to_string(),
        })
        .collect();
    Ok((runs, derived))
}

/// Names are unique, and a derived result reads registered runs only.
pub(super) fn check_names(cases: &[Registered], derived: &[Derived]) -> Result<(), CaseError> {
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
}
