//! The schema of the probes and checks a case file declares (`[[probes]]`, `[[checks]]`): what
//! the harness records over time and what it compares with a reference, and their checks
//! against the case (every error names the file, the key and the problem). Sampling is
//! `crate::cases::declared`, which judges them too.

use crate::results::ToleranceKind as Tolerance;
use serde::{Deserialize, Serialize};
use solver::case::Case;
use solver::error::{finite, non_negative, CaseError};

/// A quantity of the fluid at a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Velocity along x, m/s.
    U,
    /// Velocity along y, m/s.
    V,
    /// |v|, m/s.
    Speed,
    /// Pressure, Pa.
    P,
    /// Density, kg/m³.
    Rho,
}

/// An axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    /// x.
    X,
    /// y.
    Y,
}

/// Which end of a body along an axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum End {
    /// The largest coordinate.
    #[default]
    Max,
    /// The smallest coordinate.
    Min,
}

/// What a probe measures. Over the probe's particles (its `phase`, its block `label`, or all
/// the fluid): `centroid` Σ V x/Σ V (m) and `mean_velocity` Σ V v/Σ V (m/s) give two columns
/// `<name>_x`, `<name>_y`; `area` Σ m/ρ (m²); `circularity` 2(π A)^½/P of the C = ½
/// iso-contour of the kernel-smoothed colour function; `max_speed` (m/s); `kinetic_energy`
/// Σ ½ m |v|² (J/m); `front` the farthest particle along `axis` at its `end` (m);
/// `deformation` (I_xx − I_yy)/(I_xx + I_yy) of the second moments Σ V (x − x_c)² about the
/// centroid (an ellipse of semi-axes a along x and b along y gives (a² − b²)/(a² + b²)). And
/// `field`: the `quantity` at `point`, Σ_j V_j f_j W_j / Σ_j V_j W_j over the fluid (the
/// case's kernel, normalised by the kernel sum).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProbeKind {
    /// Volume-weighted centroid, m (two columns).
    Centroid,
    /// Volume-weighted mean velocity, m/s (two columns).
    MeanVelocity,
    /// Area, m².
    Area,
    /// Contour circularity (dimensionless).
    Circularity,
    /// A quantity at a point.
    Field,
    /// Largest speed, m/s.
    MaxSpeed,
    /// Kinetic energy, J/m.
    KineticEnergy,
    /// Farthest particle along an axis, m.
    Front,
    /// Second-moment deformation (dimensionless).
    Deformation,
}

/// A declared probe (`[[probes]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Probe {
    /// Name (letters, digits, `_`, `-`); its column or columns in `probes.csv`.
    pub name: String,
    /// What it measures.
    pub kind: ProbeKind,
    /// The probe's particles: a phase (not for `field`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phase: Option<String>,
    /// The probe's particles: a block label, instead of a phase (not for `field`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    /// `field`: the quantity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<Quantity>,
    /// `field`: the point [x, y], m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point: Option<[f64; 2]>,
    /// `front`: the axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis: Option<Axis>,
    /// `front`: which end, `max` (default) or `min`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end: Option<End>,
}

impl Probe {
    /// Whether the probe gives two columns (`_x`, `_y`).
    pub fn is_vector(&self) -> bool {
        matches!(self.kind, ProbeKind::Centroid | ProbeKind::MeanVelocity)
    }

    /// The columns this probe writes.
    pub fn columns(&self) -> Vec<String> {
        if self.is_vector() {
            vec![format!("{}_x", self.name), format!("{}_y", self.name)]
        } else {
            vec![self.name.clone()]
        }
    }
}

/// What value of a probe's series a check judges.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CheckKind {
    /// The value at time `at` (linear between the samples either side).
    ValueAt,
    /// The last sample.
    Final,
    /// The largest value.
    Max,
    /// The smallest value.
    Min,
    /// The time of the largest value, s.
    TimeOfMax,
    /// The time of the smallest value, s.
    TimeOfMin,
    /// The RMS distance between the series and a reference curve over the samples within
    /// the curve's time range (with `relative`, divided by the curve's RMS over them); the
    /// reference is 0 and the tolerance kind `at_most`. The curve is a CSV `file` (path
    /// relative to the case file) or a `curve`, an expression of `t`.
    RmsToCurve,
    /// The mean period of the oscillation of the series about its mean, from its upward
    /// crossings of the mean (at least two), s.
    Period,
    /// The rate λ of the exponential decay of the oscillation's amplitude, |x − mean| ~
    /// e^(−λ t) at the largest deviation of each complete half-cycle (between consecutive
    /// crossings of the mean; at least two), by least squares on its logarithm, 1/s.
    DampingRate,
}

/// A declared check (`[[checks]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeclaredCheck {
    /// A column of a declared probe (`<name>`, or `<name>_x`/`<name>_y` for centroid and
    /// mean velocity).
    pub probe: String,
    /// What value of its series is judged.
    pub kind: CheckKind,
    /// Identifier in the results (default `<probe>:<kind>`, with `@t=<at>` for `value_at`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<String>,
    /// `value_at`: the time, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<f64>,
    /// `rms_to_curve`: CSV file with a header row, path relative to the case file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// `rms_to_curve`: the file's columns [time, value] (default: its first two).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub columns: Option<[String; 2]>,
    /// `rms_to_curve`: the curve as an expression of `t`, instead of a file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve: Option<String>,
    /// `rms_to_curve`: divide by the RMS of the curve over the same samples.
    #[serde(default)]
    pub relative: bool,
    /// Only the samples with t in [t0, t1] count, s (every kind but `value_at`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window: Option<[f64; 2]>,
    /// The reference value (not with `rms_to_curve`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<f64>,
    /// Tolerance (≥ 0).
    pub tolerance: f64,
    /// How it is applied (not with `rms_to_curve`, which is `at_most`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance_kind: Option<Tolerance>,
    /// Unit of the value.
    #[serde(default = "dash")]
    pub unit: String,
    /// Where the reference comes from.
    pub source: String,
    /// Why the tolerance is what it is.
    pub basis: String,
}

fn dash() -> String {
    "-".into()
}

type Checked = Result<(), CaseError>;

/// The declared probes and checks of `case` (from `file`): unique names, the keys each kind
/// needs (and no others), selections that exist, checks on declared columns.
pub fn validate(case: &Case, probes: &[Probe], checks: &[DeclaredCheck], file: &str) -> Checked {
    for (i, p) in probes.iter().enumerate() {
        check_probe(case, probes, file, i, p)?;
    }
    let columns: Vec<String> = probes.iter().flat_map(Probe::columns).collect();
    for (i, c) in checks.iter().enumerate() {
        check_one(file, i, c, &columns)?;
    }
    Ok(())
}

fn check_probe(case: &Case, probes: &[Probe], file: &str, i: usize, p: &Probe) -> Checked {
    let key = |k: &str| format!("probes[{i}].{k}");
    let name_ok = !p.name.is_empty()
        && p.name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if !name_ok {
        return bad(
            file,
            &key("name"),
            format!("must be letters, digits, `_` or `-`, got {:?}", p.name),
        );
    }
    if probes[..i].iter().any(|q| q.name == p.name) {
        return bad(
            file,
            &key("name"),
            format!("{:?} is declared twice", p.name),
        );
    }
    let field = p.kind == ProbeKind::Field;
    let front = p.kind == ProbeKind::Front;
    for (k, given, wanted) in [
        ("phase", p.phase.is_some(), !field),
        ("label", p.label.is_some(), !field),
        ("quantity", p.quantity.is_some(), field),
        ("point", p.point.is_some(), field),
        ("axis", p.axis.is_some(), front),
        ("end", p.end.is_some(), front),
    ] {
        if given && !wanted {
            return bad(
                file,
                &key(k),
                format!("is not a key of a {:?} probe", p.kind),
            );
        }
    }
    for (k, missing) in [
        ("quantity", field && p.quantity.is_none()),
        ("point", field && p.point.is_none()),
        ("axis", front && p.axis.is_none()),
    ] {
        if missing {
            return bad(
                file,
                &key(k),
                format!("is required by a {:?} probe", p.kind),
            );
        }
    }
    if let Some(point) = &p.point {
        for (k, x) in point.iter().enumerate() {
            finite(file, &key(&format!("point[{k}]")), *x)?;
        }
    }
    check_selection(case, file, i, p)
}

fn check_selection(case: &Case, file: &str, i: usize, p: &Probe) -> Checked {
    if p.phase.is_some() && p.label.is_some() {
        return bad(
            file,
            &format!("probes[{i}].label"),
            "give a phase or a label, not both".into(),
        );
    }
    if let Some(ph) = &p.phase {
        if case.phase_index(ph).is_none() {
            let names: Vec<&str> = case.phases.iter().map(|p| p.name.as_str()).collect();
            return bad(
                file,
                &format!("probes[{i}].phase"),
                format!("unknown phase {ph:?}; the phases are {names:?}"),
            );
        }
    }
    if let Some(l) = &p.label {
        if !case.blocks.iter().any(|b| b.label.as_deref() == Some(l)) {
            let labels: Vec<&str> = case
                .blocks
                .iter()
                .filter_map(|b| b.label.as_deref())
                .collect();
            return bad(
                file,
                &format!("probes[{i}].label"),
                format!("no block has the label {l:?}; the labels are {labels:?}"),
            );
        }
    }
    Ok(())
}

fn check_one(file: &str, i: usize, c: &DeclaredCheck, columns: &[String]) -> Checked {
    let key = |k: &str| format!("checks[{i}].{k}");
    if !columns.contains(&c.probe) {
        return bad(
            file,
            &key("probe"),
            format!(
                "{:?} is no declared probe column; the columns are {columns:?}",
                c.probe
            ),
        );
    }
    finite(file, &key("tolerance"), c.tolerance)?;
    non_negative(file, &key("tolerance"), c.tolerance)?;
    if c.source.trim().is_empty() {
        return bad(
            file,
            &key("source"),
            "must say where the reference comes from".into(),
        );
    }
    if c.basis.trim().is_empty() {
        return bad(
            file,
            &key("basis"),
            "must say why the tolerance is what it is".into(),
        );
    }
    let rms = c.kind == CheckKind::RmsToCurve;
    let value_at = c.kind == CheckKind::ValueAt;
    let curve_keys = c.file.is_some() || c.columns.is_some() || c.curve.is_some() || c.relative;
    if !rms && curve_keys {
        return bad(
            file,
            &key("file"),
            "file, columns, curve and relative are keys of an rms_to_curve check".into(),
        );
    }
    if let Some([t0, t1]) = c.window {
        if value_at {
            return bad(
                file,
                &key("window"),
                "is not a key of a value_at check".into(),
            );
        }
        finite(file, &key("window[0]"), t0)?;
        finite(file, &key("window[1]"), t1)?;
        if t1 <= t0 {
            return bad(
                file,
                &key("window"),
                format!("must be [t0, t1] with t1 > t0, got [{t0}, {t1}]"),
            );
        }
    }
    if !value_at && c.at.is_some() {
        return bad(file, &key("at"), "is a key of a value_at check".into());
    }
    if value_at {
        let Some(at) = c.at else {
            return bad(file, &key("at"), "is required by a value_at check".into());
        };
        finite(file, &key("at"), at)?;
        non_negative(file, &key("at"), at)?;
    }
    if rms {
        if c.reference.is_some() || c.tolerance_kind.is_some() {
            return bad(
                file,
                &key("reference"),
                "an rms_to_curve check has reference 0 and tolerance kind at_most: give neither"
                    .into(),
            );
        }
        match (&c.file, &c.curve) {
            (Some(_), Some(_)) | (None, None) => {
                return bad(
                    file,
                    &key("file"),
                    "give a file or a curve, exactly one".into(),
                )
            }
            (None, Some(e)) => {
                solver::case::field::Curve::parse(file, &key("curve"), e)?;
            }
            (Some(_), None) => {}
        }
        return Ok(());
    }
    let Some(r) = c.reference else {
        return bad(file, &key("reference"), "is required".into());
    };
    finite(file, &key("reference"), r)?;
    if c.tolerance_kind.is_none() {
        return bad(
            file,
            &key("tolerance_kind"),
            "is required (abs, rel, at_least or at_most)".into(),
        );
    }
    Ok(())
}

fn bad(file: &str, key: &str, problem: String) -> Checked {
    Err(CaseError::invalid(file, key, problem))
}
