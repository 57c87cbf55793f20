//! The paper's claims for one run (A1-A4 for case A, B1-B2 for case B) as checks, from the
//! run's [`Summary`]; the trends over the density ratio are in the sweeps.

use super::summary::Summary;
use super::{ONE_SIDED, RATIOS_B, TEXT, TOP_GAP};
use crate::results::{Check, CheckSpec, Expect, ToleranceKind};

/// Every check of one run: whether it reached the top, the claims of its case, and the
/// claims both cases share.
pub(super) fn checks(m: &Summary, lid: f64, ratio: f64, pair: bool) -> Vec<Check> {
    let at = Some(m.t_end);
    let mut out = vec![reached_top(m, lid, at)];
    out.extend(if pair {
        case_b(m, ratio, at)
    } else {
        case_a(m, ratio, at)
    });
    out.extend(common(m));
    out
}

/// The highest gas particle reached the lid.
fn reached_top(m: &Summary, lid: f64, at: Option<f64>) -> Check {
    Check::from(CheckSpec {
        id: "reached_top".into(),
        metric: "height of the highest gas particle at the end of the run (the run stops once it is within 0.25 m of the lid)".into(),
        at,
        value: m.top_end,
        expect: Expect::at_least(lid - TOP_GAP, 0.0),
        unit: "m".into(),
        source: "paper Sec. 4.1: the bubbles rise to the top (Figures 5, 6, 11)".into(),
        basis: "a run that ends below this has not reached what the claims describe".into(),
    })
}

/// Claims A1-A3 of a single bubble (case A).
fn case_a(m: &Summary, ratio: f64, at: Option<f64>) -> Vec<Check> {
    let mut out = vec![
        Check::from(CheckSpec {
            id: "A1:peak_rise_velocity".into(),
            metric: "largest 1-s moving average of the bubble's mean vertical velocity (Eq. 17)"
                .into(),
            at: Some(m.t_peak_gas),
            value: m.peak_gas,
            expect: Expect::at_least(0.3, 0.0),
            unit: "m/s".into(),
            source: "paper Sec. 4.1.2: 'the maximum rising speed can be larger than 0.3 m/s'"
                .into(),
            basis: ONE_SIDED.into(),
        }),
        Check::from(CheckSpec {
            id: "A1:time_of_peak".into(),
            metric: "time of that peak".into(),
            at: None,
            value: m.t_peak_gas,
            expect: Expect::abs(80.0, 45.0),
            unit: "s".into(),
            source: "paper Sec. 4.1.2: the peak is reached 'at about t = 35-125 s in each case'"
                .into(),
            basis: "the paper's stated range 35-125 s, written as 80 ± 45 s".into(),
        }),
        Check::from(CheckSpec {
            id: "A2:fluid_velocity_negative".into(),
            metric: "most negative 1-s moving average of the liquid's mean vertical velocity"
                .into(),
            at: Some(m.t_peak_liquid),
            value: m.peak_liquid,
            expect: Expect::at_most(0.0, 0.0),
            unit: "m/s".into(),
            source: "paper Sec. 4.1.2: the fluid's mean vertical velocity is always negative"
                .into(),
            basis: ONE_SIDED.into(),
        }),
        Check::from(CheckSpec {
            id: "A2:fluid_peak_speed".into(),
            metric: "|most negative liquid mean vertical velocity|".into(),
            at: Some(m.t_peak_liquid),
            value: m.peak_liquid.abs(),
            expect: Expect::at_most(0.03, 0.0),
            unit: "m/s".into(),
            source: "paper Sec. 4.1.2: 'a maximum magnitude lower than 0.03 m/s'".into(),
            basis: ONE_SIDED.into(),
        }),
        Check::from(CheckSpec {
            id: "A2:fluid_to_bubble_ratio".into(),
            metric: "|liquid peak| / bubble peak (mean vertical velocities)".into(),
            at: None,
            value: m.peak_liquid.abs() / m.peak_gas,
            expect: Expect::rel(0.1, 0.5),
            unit: "-".into(),
            source:
                "paper Sec. 4.1.2: 'about one order of magnitude smaller than that of the bubble'"
                    .into(),
            basis: TEXT.into(),
        }),
        Check::from(CheckSpec {
            id: "A2:peak_time_lag".into(),
            metric: "|t(liquid peak) − t(bubble peak)| / t(bubble peak)".into(),
            at: None,
            value: (m.t_peak_liquid - m.t_peak_gas).abs() / m.t_peak_gas,
            expect: Expect::abs(0.0, 0.1),
            unit: "-".into(),
            source: "paper Sec. 4.1.2: the two peaks are 'almost simultaneous'".into(),
            basis: TEXT.into(),
        }),
    ];
    let paper = if (ratio - 0.11).abs() < 1e-9 {
        Some(0.407)
    } else if (ratio - 0.55).abs() < 1e-9 {
        Some(0.458)
    } else {
        None
    };
    out.push(Check::from(CheckSpec {
        id: "A3:bubble_density_reduction".into(),
        metric: "(largest − final) / largest mean bubble density (Eq. 18)".into(),
        at,
        value: m.gas_density_drop,
        expect: Expect::of_kind(if paper.is_some() {
            ToleranceKind::Abs
        } else {
            ToleranceKind::AtLeast
        }, paper.unwrap_or(0.40), if paper.is_some() { 0.02 } else { 0.0 }),
        unit: "-".into(),
        source: if paper.is_some() {
            "paper Sec. 4.1.3: the bubble's density falls by 40.7 % (ratio 0.11) to 45.8 % (0.55)"
        } else {
            "paper Sec. 4.1.3: the bubble's density falls by 'more than 40 %'"
        }.into(),
        basis: if paper.is_some() {
            "assumed ± 2 percentage points: the text quotes the value alone, no spread; fixed before the first run"
        } else {
            ONE_SIDED
        }.into(),
    }));
    out
}

/// Claims B1-B2 of the bubble pair (case B).
fn case_b(m: &Summary, ratio: f64, at: Option<f64>) -> Vec<Check> {
    let mut out = Vec::new();
    out.push(Check::from(CheckSpec {
        id: "B1:merge".into(),
        metric: "time the two bubbles first touch (an 'lb' and a 'ub' particle closer than 1.5 Δx; NaN if never), against the end of the run".into(),
        at: None,
        value: m.merged_at.unwrap_or(f64::NAN),
        expect: Expect::at_most(m.t_end, 0.0),
        unit: "s".into(),
        source: "paper Sec. 4.2: 'the two bubbles merge into a larger one when they rise'".into(),
        basis: "any time within the run passes".into(),
    }));
    for g in ["lb", "ub"] {
        out.push(Check::from(CheckSpec {
            id: format!("B1:{g}_density_reduction"),
            metric: format!("(largest − final) / largest mean density of '{g}' (Eq. 18)"),
            at,
            value: m.drop.get(g).copied().unwrap_or(f64::NAN),
            expect: Expect::abs(0.375, 0.02),
            unit: "-".into(),
            source: "paper Sec. 4.2: the bubbles' density falls by 'only about 37-38 %'".into(),
            basis: "the paper's range 37-38 % as 37.5 %, assumed ± 2 percentage points (text only, no spread); fixed before the first run".into(),
        }));
    }
    out.push(Check::from(CheckSpec {
        id: "B1:lb_ub_density_alike".into(),
        metric: "|reduction('lb') − reduction('ub')|".into(),
        at,
        value: (m.drop.get("lb").copied().unwrap_or(f64::NAN)
            - m.drop.get("ub").copied().unwrap_or(f64::NAN))
        .abs(),
        expect: Expect::abs(0.0, 0.02),
        unit: "-".into(),
        source: "paper Sec. 4.2: the densities of 'lb' and 'ub' are 'almost coinciding'".into(),
        basis: TEXT.into(),
    }));
    let largest = RATIOS_B[RATIOS_B.len() - 1];
    let paper = if (ratio - 0.11).abs() < 1e-9 {
        Some((0.655, 0.342))
    } else if (ratio - largest).abs() < 1e-9 {
        Some((0.336, 0.313))
    } else {
        None
    };
    if let Some((lb, ub)) = paper {
        for (g, v) in [("lb", lb), ("ub", ub)] {
            out.push(Check::from(CheckSpec {
                id: format!("B2:{g}_peak_rise_velocity"),
                metric: format!("largest 1-s moving average of the mean vertical velocity of '{g}'"),
                at: m.t_peak.get(g).copied(),
                value: m.peak.get(g).copied().unwrap_or(f64::NAN),
                expect: Expect::rel(v, 0.2),
                unit: "m/s".into(),
                source: "paper Sec. 4.2: peaks 65.5 ('lb') and 34.2 cm/s ('ub') at ratio 0.11, 33.6 and 31.3 cm/s at the largest ratio (the text says 0.55; case B runs to 0.44)".into(),
                basis: "assumed ± 20 %: the text quotes values alone, no spread; fixed before the first run".into(),
            }));
        }
    }
    out.push(Check::from(CheckSpec {
        id: "B2:liquid_h_constant".into(),
        metric: "(largest − smallest) / mean of the liquid's mean smoothing length over the run"
            .into(),
        at: None,
        value: m.liquid_h_spread,
        expect: Expect::abs(0.0, 0.01),
        unit: "-".into(),
        source: "paper Sec. 4.2: the fluid's mean h is 'almost independent of ratio and time'"
            .into(),
        basis: TEXT.into(),
    }));
    out
}

/// The liquid's density (A3) and the trends with the bubble's height (A4), for both cases.
fn common(m: &Summary) -> Vec<Check> {
    vec![
        Check::from(CheckSpec {
            id: "A3:fluid_density_change".into(),
            metric: "largest |mean liquid density − its initial value| / initial value".into(),
            at: None,
            value: m.liquid_density_change,
            expect: Expect::at_most(0.008, 0.0),
            unit: "-".into(),
            source: "paper Sec. 4.1.3: the fluids' density changes 'within about 0.8 %'".into(),
            basis: ONE_SIDED.into(),
        }),
        Check::from(CheckSpec {
            id: "A4:stf_falls_as_bubble_rises".into(),
            metric: "correlation (Pearson) of the gas's mean |f_S| with the gas centroid height".into(),
            at: None,
            value: m.corr_fs,
            expect: Expect::at_most(0.0, 0.0),
            unit: "-".into(),
            source: "paper Sec. 4.1.4: 'the mean surface tension force is generally decreasing as the bubble rises'".into(),
            basis: "sign of the trend only".into(),
        }),
        Check::from(CheckSpec {
            id: "A4:curvature_grows_as_bubble_rises".into(),
            metric: "correlation of the gas interface's mean κ with the gas centroid height".into(),
            at: None,
            value: m.corr_kappa,
            expect: Expect::at_least(0.0, 0.0),
            unit: "-".into(),
            source: "paper Sec. 4.1.4: 'the interfacial curvature ... is also increasing as the bubble rises'".into(),
            basis: "sign of the trend only".into(),
        }),
        Check::from(CheckSpec {
            id: "A4:h_grows_as_bubble_rises".into(),
            metric: "correlation of the gas's mean h with the gas centroid height".into(),
            at: None,
            value: m.corr_h,
            expect: Expect::at_least(0.0, 0.0),
            unit: "-".into(),
            source: "paper Sec. 4.1.4: 'h̄ is increasing when the bubbles rise'".into(),
            basis: "sign of the trend only".into(),
        }),
    ]
}
