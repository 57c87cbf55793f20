//! Checks that cannot be judged because the run does not resolve what they measure.

use crate::results::Check;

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
