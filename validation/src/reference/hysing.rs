//! Hysing et al. (2009)'s test case 1 (`reference-data/hysing-tc1/`): the three groups' curves
//! resampled at 0.01 s and the benchmark quantities of their finest levels.

const CURVES: &str =
    include_str!("../../../reference-data/hysing-tc1/tc1_all_groups_resampled_dt0.01.csv");
const SUMMARY: &str = include_str!("../../../reference-data/hysing-tc1/tc1_all_levels_summary.csv");

/// Finest level of each group in the summary file.
const FINEST: [(&str, &str); 3] = [("g1", "7"), ("g2", "3"), ("g3", "4")];

/// (mean, half range) of a benchmark quantity over the three groups' finest levels.
pub fn reference(column: &str) -> (f64, f64) {
    let mut rdr = csv::Reader::from_reader(SUMMARY.as_bytes());
    let head = rdr.headers().expect("summary header").clone();
    let k = |name: &str| head.iter().position(|h| h == name).expect("summary column");
    let (kg, kl, kc) = (k("group"), k("level"), k(column));
    let vals: Vec<f64> = rdr
        .records()
        .filter_map(|r| r.ok())
        .filter(|r| FINEST.iter().any(|(g, l)| &r[kg] == *g && &r[kl] == *l))
        .filter_map(|r| r[kc].parse().ok())
        .collect();
    assert_eq!(vals.len(), 3, "three finest levels of {column}");
    let (lo, hi) = vals
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    (vals.iter().sum::<f64>() / 3.0, 0.5 * (hi - lo))
}

/// The groups' mean curves: (t, circularity, y_c, v_c).
pub fn curves() -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let mean = |suffix: &str| -> Vec<f64> {
        let g = group_curves(suffix);
        (0..g[0].len())
            .map(|k| g.iter().map(|c| c[k]).sum::<f64>() / g.len() as f64)
            .collect()
    };
    let t = columns(|h| h == "t").swap_remove(0);
    (t, mean("_circularity"), mean("_yc"), mean("_vc"))
}

/// The resampled curves' columns (`reference-data/hysing-tc1/`) whose header `pick` accepts,
/// in file order (NaN where a value does not parse).
pub fn columns(pick: impl Fn(&str) -> bool) -> Vec<Vec<f64>> {
    let mut rdr = csv::Reader::from_reader(CURVES.as_bytes());
    let head = rdr.headers().expect("curves header").clone();
    let ks: Vec<usize> = (0..head.len()).filter(|&k| pick(&head[k])).collect();
    let mut out = vec![Vec::new(); ks.len()];
    for r in rdr.records().filter_map(|r| r.ok()) {
        for (g, &k) in ks.iter().enumerate() {
            out[g].push(r[k].parse::<f64>().unwrap_or(f64::NAN));
        }
    }
    out
}

/// Each group's curve of the quantity whose column ends in `suffix` (t as in [`curves`]).
pub fn group_curves(suffix: &str) -> Vec<Vec<f64>> {
    columns(|h| h.ends_with(suffix))
}

/// The largest RMS of one group's curve about the groups' mean over `lo ≤ t ≤ hi`: the spread
/// between the published codes, for a curve check's tolerance.
pub fn group_spread(suffix: &str, t: &[f64], mean: &[f64], lo: f64, hi: f64) -> f64 {
    group_curves(suffix)
        .iter()
        .map(|g| {
            let d: Vec<f64> = (0..t.len())
                .filter(|&k| t[k] >= lo && t[k] <= hi && g[k].is_finite() && mean[k].is_finite())
                .map(|k| g[k] - mean[k])
                .collect();
            (d.iter().map(|x| x * x).sum::<f64>() / d.len().max(1) as f64).sqrt()
        })
        .fold(0.0, f64::max)
}
