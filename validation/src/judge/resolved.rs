//! Checks that cannot be judged because the run does not resolve what they measure.

use crate::results::{Check, Series};

/// Marks the checks `on_body` selects unresolved when the series' `integrity` column shows the
/// body broke up ([`unresolved_if_broken`]) or its `mixing` column that it mixed into another
/// phase ([`unresolved_if_mixed`]); a series without a column is not judged on it.
pub fn unresolved_unless_one_body(
    checks: &mut [Check],
    s: &Series,
    what: &str,
    on_body: impl Fn(&Check) -> bool,
) {
    let t = s.column("t").unwrap_or_default();
    if let Some(integrity) = s.column("integrity") {
        unresolved_if_broken(checks, &t, &integrity, what, &on_body);
    }
    if let Some(mixing) = s.column("mixing") {
        unresolved_if_mixed(checks, &t, &mixing, what, &on_body);
    }
}

/// Marks the checks in `checks` that `on_body` selects unresolved when the body's integrity
/// (`integrity` at the times `t`; NaN where it does not count) fell below
/// [`crate::metrics::cluster::INTEGRITY_THRESHOLD`] at some sample: what they measure was no
/// longer one body.
pub fn unresolved_if_broken(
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

/// Marks the checks in `checks` that `on_body` selects unresolved when the body's mixing
/// (`mixing` at the times `t`, the share of its particles whose contacts are mostly another
/// phase; NaN where it does not count) rose above
/// [`crate::metrics::mixing::MIXING_THRESHOLD`] at some sample: it no longer had a sharp
/// interface. A check already unresolved keeps its first reason.
pub fn unresolved_if_mixed(
    checks: &mut [Check],
    t: &[f64],
    mixing: &[f64],
    what: &str,
    on_body: impl Fn(&Check) -> bool,
) {
    let threshold = crate::metrics::mixing::MIXING_THRESHOLD;
    let worst = t
        .iter()
        .zip(mixing)
        .filter(|(_, m)| m.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1));
    if let Some((&at, &share)) = worst {
        if share > threshold {
            let why = format!(
                "the {what} mixed into the other phase: {:.1} % of its particles with mostly foreign contacts at t = {at:.3} s (above {:.0} %)",
                100.0 * share,
                100.0 * threshold
            );
            for c in checks
                .iter_mut()
                .filter(|c| on_body(c) && c.unresolved.is_none())
            {
                c.mark_unresolved(&why);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::results::{CheckSpec, Expect};

    fn check() -> Check {
        Check::from(CheckSpec {
            id: "x".into(),
            metric: String::new(),
            at: None,
            value: 1.0,
            expect: Expect::abs(1.0, 0.1),
            unit: "-".into(),
            source: String::new(),
            basis: String::new(),
        })
    }

    #[test]
    fn a_body_that_broke_up_or_mixed_leaves_its_checks_unresolved() {
        let t = [0.0, 1.0, 2.0];
        let mut c = [check()];
        unresolved_if_mixed(&mut c, &t, &[0.0, 0.01, f64::NAN], "bubble", |_| true);
        assert!(c[0].unresolved.is_none(), "below the threshold");
        unresolved_if_mixed(&mut c, &t, &[0.0, 0.2, 0.01], "bubble", |_| true);
        let why = c[0].unresolved.clone().unwrap();
        assert!(
            why.contains("20.0 %") && why.contains("t = 1.000 s"),
            "{why}"
        );
        let mut c = [check()];
        unresolved_if_broken(&mut c, &t, &[1.0, 0.5, 1.0], "bubble", |_| true);
        unresolved_if_mixed(&mut c, &t, &[0.0, 0.2, 0.0], "bubble", |_| true);
        assert!(c[0].unresolved.as_deref().unwrap().contains("broke up"));
    }
}
