//! Which samples of a rising-bubble run judge its bubbles, and the checks they leave
//! unresolved: a bubble that broke up (integrity below
//! [`crate::metrics::cluster::INTEGRITY_THRESHOLD`]) or mixed into the liquid (mixing above
//! [`crate::metrics::mixing::MIXING_THRESHOLD`]) before it was within two diameters of the lid
//! is no longer the body its claims describe.

use super::DIAMETER;
use crate::judge::resolved::{unresolved_if_broken, unresolved_if_mixed};
use crate::results::{Check, Series};

/// Marks the checks `on_body` selects unresolved when a bubble they measure broke up or mixed
/// ([`judged_integrity`], [`judged_mixing`]).
pub(super) fn mark(
    checks: &mut [Check],
    s: &Series,
    lid: f64,
    pair: bool,
    on_body: impl Fn(&Check) -> bool,
) {
    let t = s.column("t").unwrap_or_default();
    unresolved_if_broken(
        checks,
        &t,
        &judged_integrity(s, lid, pair),
        "bubble",
        &on_body,
    );
    unresolved_if_mixed(checks, &t, &judged_mixing(s, lid), "bubble", &on_body);
}

/// Whether sample k counts: the gas's top more than two diameters below the lid.
fn counts(s: &Series, lid: f64) -> Vec<bool> {
    let top = s.column("gas_top").unwrap_or_default();
    top.iter().map(|&y| y < lid - 2.0 * DIAMETER).collect()
}

/// The integrity each sample of `s` judges the bubbles by (NaN where it does not count): in
/// case A (`pair` false) the gas's share in its largest cluster; in case B each bubble's own
/// share ('lb_integrity', 'ub_integrity', the smaller of the two) until the bubbles merge,
/// the gas's share from then on; only while the gas's top is more than two diameters below
/// the lid at height `lid`.
fn judged_integrity(s: &Series, lid: f64, pair: bool) -> Vec<f64> {
    let col = |n: &str| s.column(n).unwrap_or_default();
    let at = |c: &[f64], k: usize| c.get(k).copied().unwrap_or(f64::NAN);
    let gas = col("integrity");
    let (merged, lb, ub) = (col("merged"), col("lb_integrity"), col("ub_integrity"));
    let counts = counts(s, lid);
    (0..gas.len())
        .map(|k| {
            let whole = !pair || at(&merged, k) > 0.5;
            let share = if whole {
                gas[k]
            } else {
                at(&lb, k).min(at(&ub, k))
            };
            if counts[k] {
                share
            } else {
                f64::NAN
            }
        })
        .collect()
}

/// The gas's mixing at each sample that counts (NaN elsewhere).
fn judged_mixing(s: &Series, lid: f64) -> Vec<f64> {
    let mixing = s.column("mixing").unwrap_or_default();
    counts(s, lid)
        .iter()
        .zip(&mixing)
        .map(|(&c, &m)| if c { m } else { f64::NAN })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::results::{CheckSpec, Expect};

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
                id: "B6:liquid_h_constant".into(),
                metric: String::new(),
                at: None,
                value: 0.0,
                expect: Expect::abs(0.0, 0.01),
                unit: "-".into(),
                source: String::new(),
                basis: String::new(),
            }),
        ];
        mark(&mut checks, &s, 10.0, true, |c| {
            c.id != "B6:liquid_h_constant"
        });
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
