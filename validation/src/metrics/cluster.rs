//! Body integrity: the share of a phase's particles in its largest connected cluster, two
//! particles of the phase being connected when they are in contact (within
//! [`super::mixing::CONTACT`] Δx: near neighbours, not the kernel support, so gas particles two
//! or three spacings apart with liquid between them are not one body). A bubble broken into
//! fragments or a spray of single particles has a small share; the harness calls a body
//! unresolved below [`INTEGRITY_THRESHOLD`].

use solver::particles::V2;

/// Below this share in the largest cluster a body counts as broken up.
pub const INTEGRITY_THRESHOLD: f64 = 0.95;

/// Share of the members in the largest cluster, from the pairs (i, j) of `pairs` (each pair
/// at least once, in either order; pairs with a non-member are ignored). NaN with no member.
pub fn largest_cluster_share(
    n: usize,
    member: &[bool],
    pairs: impl IntoIterator<Item = (usize, usize)>,
) -> f64 {
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for (i, j) in pairs {
        if member[i] && member[j] {
            let (a, b) = (root(&mut parent, i), root(&mut parent, j));
            if a != b {
                parent[a.max(b)] = a.min(b);
            }
        }
    }
    let mut size = vec![0usize; n];
    let mut total = 0usize;
    for i in 0..n {
        if member[i] {
            let r = root(&mut parent, i);
            size[r] += 1;
            total += 1;
        }
    }
    if total == 0 {
        return f64::NAN;
    }
    *size.iter().max().unwrap_or(&0) as f64 / total as f64
}

/// All pairs within 2h (h per particle, pair h_ij = (h_i + h_j)/2), by brute force: for
/// synthetic sets and tests (h = CONTACT Δx/2 gives the contacts).
pub fn pairs_brute_force(pos: &[V2], h: &[f64]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for i in 0..pos.len() {
        for j in i + 1..pos.len() {
            let s = h[i] + h[j];
            if (pos[i] - pos[j]).norm_squared() <= s * s {
                out.push((i, j));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_body_and_its_spray() {
        // A 10 x 10 block at spacing 1 and 20 single particles far apart.
        let mut pos: Vec<V2> = (0..100)
            .map(|k| V2::new((k % 10) as f64, (k / 10) as f64))
            .collect();
        pos.extend((0..20).map(|k| V2::new(100.0 + 10.0 * k as f64, 50.0)));
        let h = vec![0.65; pos.len()];
        let member = vec![true; pos.len()];
        let s = largest_cluster_share(pos.len(), &member, pairs_brute_force(&pos, &h));
        assert!((s - 100.0 / 120.0).abs() < 1e-12, "{s}");
        // Non-members do not connect members.
        let mut member = vec![true; 100];
        for k in 0..10 {
            member[k * 10 + 5] = false; // a column of non-members cuts the block in two
        }
        let s = largest_cluster_share(100, &member, pairs_brute_force(&pos[..100], &h[..100]));
        assert!((s - 50.0 / 90.0).abs() < 1e-12, "{s}");
    }
}
