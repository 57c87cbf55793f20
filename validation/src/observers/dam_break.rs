//! Dam breaks: the paper's wet-bed case (Section 3.1) against Stoker's solution, and the
//! dry-bed column collapse against Martin & Moyce (1952) and Koshizuka & Oka (1996). Each is
//! run with the paper's kernel and with the cubic spline and Wendland C2 (the case files'
//! variants).

use super::Observer;
use crate::metrics::{bore_position, depth_profile, rms_against, surge_front};
use crate::reference::stoker::Stoker;
use crate::results::{Check, CheckSpec, Expect, Series};
use solver::case::Case;
use solver::scheme::Simulation;

/// Times of the paper's Figure 2 profiles, s.
const PROFILE_TIMES: [f64; 3] = [0.28, 0.345, 0.47];
const STOKER_SOURCE: &str = "Stoker (1957) shallow-water wet-bed solution, computed in code (reference-data/dam-break-wet/)";
const WET_BASIS: &str = "assumed, not from data: shallow-water theory omits the non-hydrostatic collapse; no experimental data set is available (reference-data/dam-break-wet/README.md)";

/// One recorded depth profile.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct Profile1 {
    t: f64,
    x_from_gate: Vec<f64>,
    depth: Vec<f64>,
    stoker: Vec<f64>,
    valid_from: f64,
    bore_sim: Option<f64>,
}

/// The wet bed's geometry, read from the case it judges: the gate is the reservoir block's
/// downstream face, the reservoir depth its top, the tail water's depth the tail block's top
/// (the blocks labelled `reservoir` and `tail`, else the first two), m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WetBed {
    /// Gate position x, m.
    pub gate: f64,
    /// Reservoir depth h0, m.
    pub h0: f64,
    /// Tail-water depth h1, m.
    pub h1: f64,
    /// The reservoir's length from its back wall to the gate, m.
    pub length: f64,
}

impl WetBed {
    /// The geometry of `case`.
    pub fn of(case: &Case) -> WetBed {
        let block = |label: &str, k: usize| {
            case.blocks
                .iter()
                .find(|b| b.label.as_deref() == Some(label))
                .unwrap_or(&case.blocks[k.min(case.blocks.len() - 1)])
                .shape
                .bounds()
        };
        let (reservoir, tail) = (block("reservoir", 0), block("tail", 1));
        WetBed {
            gate: reservoir.1[0],
            h0: reservoir.1[1],
            h1: tail.1[1],
            length: reservoir.1[0] - reservoir.0[0],
        }
    }
}

/// Observer of the wet dam break.
pub struct WetDamBreak {
    bed: WetBed,
    stoker: Stoker,
    dx: f64,
    length: f64,
    level: f64,
    profiles: Vec<Profile1>,
}

impl WetDamBreak {
    pub(crate) fn new(case: &Case) -> Self {
        let g = -case.physics.gravity[1];
        let bed = WetBed::of(case);
        let stoker = Stoker::new(bed.h0, bed.h1, g);
        WetDamBreak {
            bed,
            stoker,
            dx: case.numerics.dx,
            length: case.domain.max[0],
            level: bed.h1 + 0.5 * (stoker.h2 - bed.h1),
            profiles: Vec::new(),
        }
    }

    fn profile(&self, sim: &Simulation) -> (Vec<f64>, Vec<f64>) {
        let f = &sim.fluid;
        let xs: Vec<f64> = f.pos.iter().map(|p| p.x).collect();
        let vs: Vec<f64> = f.mass.iter().zip(&f.rho).map(|(m, r)| m / r).collect();
        let (c, h) = depth_profile(&xs, &vs, 0.0, self.length, 2.0 * self.dx);
        (c.iter().map(|x| x - self.bed.gate).collect(), h)
    }
}

impl Observer for WetDamBreak {
    fn columns(&self) -> Vec<String> {
        vec![
            "bore_x_from_gate".into(),
            "stoker_bore_x".into(),
            "max_depth".into(),
        ]
    }

    fn sample(&mut self, sim: &Simulation) -> Vec<f64> {
        let (c, h) = self.profile(sim);
        let bore = bore_position(&c, &h, self.level).unwrap_or(f64::NAN);
        let hmax = h.iter().cloned().fold(0.0, f64::max);
        vec![bore, self.stoker.bore(sim.time), hmax]
    }

    fn snapshot_times(&self) -> Vec<f64> {
        PROFILE_TIMES.to_vec()
    }

    fn at_time(&mut self, _target: f64, sim: &Simulation) {
        let (c, h) = self.profile(sim);
        let t = sim.time;
        let stoker = c.iter().map(|&x| self.stoker.depth(x, t)).collect();
        let bore_sim = bore_position(&c, &h, self.level);
        self.profiles.push(Profile1 {
            t,
            valid_from: self.stoker.valid_from(self.bed.length, t),
            x_from_gate: c,
            depth: h,
            stoker,
            bore_sim,
        });
    }

    fn checks(&self, _series: &Series) -> Vec<Check> {
        let mut out = Vec::new();
        for (p, target) in self.profiles.iter().zip(PROFILE_TIMES) {
            out.push(Check::from(CheckSpec {
                id: format!("bore_x@t={target}"),
                metric: "bore position from the gate (depth crosses h1 + (h2 - h1)/2)".into(),
                at: Some(p.t),
                value: p.bore_sim.unwrap_or(f64::NAN),
                expect: Expect::rel(self.stoker.bore(p.t), 0.10),
                unit: "m".into(),
                source: STOKER_SOURCE.into(),
                basis: WET_BASIS.into(),
            }));
            let hi = self.stoker.bore(p.t) + 0.05;
            let (mut s, mut n) = (0.0, 0);
            for ((&x, &h), &hs) in p.x_from_gate.iter().zip(&p.depth).zip(&p.stoker) {
                if x >= p.valid_from && x <= hi {
                    s += (h - hs) * (h - hs);
                    n += 1;
                }
            }
            let rms = if n > 0 {
                (s / n as f64).sqrt()
            } else {
                f64::NAN
            };
            out.push(Check::from(CheckSpec {
                id: format!("depth_rms@t={target}"),
                metric: "RMS depth error against Stoker over the valid region".into(),
                at: Some(p.t),
                value: rms,
                expect: Expect::abs(0.0, 0.1 * self.bed.h0),
                unit: "m".into(),
                source: STOKER_SOURCE.into(),
                basis: WET_BASIS.into(),
            }));
        }
        out
    }

    fn save_state(&self) -> serde_json::Value {
        serde_json::to_value(&self.profiles).unwrap_or_default()
    }

    fn load_state(&mut self, state: &serde_json::Value) {
        if let Ok(p) = serde_json::from_value(state.clone()) {
            self.profiles = p;
        }
    }

    fn extra(&self, _series: &Series) -> serde_json::Value {
        serde_json::json!({ "profiles": self.profiles, "stoker": {
            "h0": self.stoker.h0, "h1": self.stoker.h1, "h2": self.stoker.h2,
            "u2": self.stoker.u2, "bore_speed": self.stoker.s, "gate": self.bed.gate } })
    }
}

/// An experimental surge-front series.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FrontSeries {
    /// Label.
    pub name: String,
    /// Source.
    pub source: String,
    /// T = t (2g/a)^(1/2).
    pub t: Vec<f64>,
    /// Z = x/a.
    pub z: Vec<f64>,
}

/// The experiments in reference-data/dam-break-dry/.
pub fn dry_references() -> Vec<FrontSeries> {
    let mm =
        include_str!("../../../reference-data/dam-break-dry/martin_moyce_1952_surge_front.csv");
    let ko =
        include_str!("../../../reference-data/dam-break-dry/koshizuka_oka_1996_surge_front.csv");
    let mut out = Vec::new();
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(mm.as_bytes());
    for rec in rdr.records() {
        let r = rec.expect("reference CSV parses");
        let name = format!("Martin & Moyce 1952, a = {} in", &r[2]);
        let (t, z) = (r[3].parse().unwrap(), r[4].parse().unwrap());
        match out.iter_mut().find(|s: &&mut FrontSeries| s.name == name) {
            Some(s) => {
                s.t.push(t);
                s.z.push(z);
            }
            None => out.push(FrontSeries {
                name,
                source: "Martin & Moyce (1952) Phil. Trans. R. Soc. A 244:312, doi:10.1098/rsta.1952.0006, Fig. 3 (PySPH digitisation)".into(),
                t: vec![t],
                z: vec![z],
            }),
        }
    }
    let mut k = FrontSeries {
        name: "Koshizuka & Oka 1996".into(),
        source: "Koshizuka & Oka (1996) Nucl. Sci. Eng. 123:421, doi:10.13182/NSE96-A24205 (PySPH digitisation)".into(),
        t: vec![],
        z: vec![],
    };
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(ko.as_bytes());
    for rec in rdr.records() {
        let r = rec.expect("reference CSV parses");
        k.t.push(r[0].parse().unwrap());
        k.z.push(r[1].parse().unwrap());
    }
    out.push(k);
    out
}

/// Experimental scatter: RMS of Koshizuka & Oka against Martin & Moyce (a = 2.25 in) at the
/// latter's times within the former's range.
pub fn dry_scatter(refs: &[FrontSeries]) -> f64 {
    let ko = refs
        .iter()
        .find(|s| s.name.starts_with("Koshizuka"))
        .expect("KO series");
    let mm = refs
        .iter()
        .find(|s| s.name.ends_with("2.25 in"))
        .expect("MM 2.25 in series");
    rms_against(&ko.t, &ko.z, &mm.t, &mm.z).0
}

/// Observer of the dry dam break.
pub struct DryDamBreak {
    a: f64,
    dx: f64,
    t_scale: f64,
}

impl DryDamBreak {
    pub(crate) fn new(case: &Case) -> Self {
        let a = match &case.blocks[0].shape {
            solver::case::Shape::Rectangle { min, max } => max[0] - min[0],
            other => other.bounds().1[0] - other.bounds().0[0],
        };
        let g = -case.physics.gravity[1];
        DryDamBreak {
            a,
            dx: case.numerics.dx,
            t_scale: (2.0 * g / a).sqrt(),
        }
    }
}

impl Observer for DryDamBreak {
    fn columns(&self) -> Vec<String> {
        vec!["T".into(), "Z".into()]
    }

    fn sample(&mut self, sim: &Simulation) -> Vec<f64> {
        let f = &sim.fluid;
        let xs: Vec<f64> = f.pos.iter().map(|p| p.x).collect();
        let ys: Vec<f64> = f.pos.iter().map(|p| p.y).collect();
        let front = surge_front(&xs, &ys, 3.0 * self.dx, self.dx);
        vec![sim.time * self.t_scale, front / self.a]
    }

    fn checks(&self, series: &Series) -> Vec<Check> {
        let t = series.column("T").unwrap_or_default();
        let z = series.column("Z").unwrap_or_default();
        let refs = dry_references();
        let tol = dry_scatter(&refs);
        refs.iter()
            .map(|r| {
                let (rms, n) = rms_against(&t, &z, &r.t, &r.z);
                let last = t.last().copied().unwrap_or(0.0);
                Check::from(CheckSpec {
                    id: format!("front_rms:{}", r.name),
                    metric: format!("RMS of Z = x/a against {} over T in [0, {last:.2}] ({n} points)", r.name),
                    at: None,
                    value: rms,
                    expect: Expect::abs(0.0, tol),
                    unit: "-".into(),
                    source: r.source.clone(),
                    basis: format!(
                        "experimental scatter: RMS difference between Koshizuka & Oka and Martin & Moyce (a = 2.25 in) = {tol:.4}"
                    ),
                })
            })
            .collect()
    }

    fn extra(&self, _series: &Series) -> serde_json::Value {
        let refs = dry_references();
        serde_json::json!({ "references": refs, "a": self.a })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_load_and_the_scatter_is_positive() {
        let r = dry_references();
        assert_eq!(r.len(), 3);
        assert!(r.iter().all(|s| s.t.len() == s.z.len() && s.t.len() >= 9));
        let tol = dry_scatter(&r);
        assert!(tol > 0.0 && tol < 1.0, "scatter {tol}");
    }
}
