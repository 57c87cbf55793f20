//! Phase mixing: the share of a body's particles whose near neighbours are mostly of another
//! phase. A bubble with a sharp interface has only its convex corners so (none on a disk); a
//! bubble whose gas has scattered among the liquid has most of its scattered particles so.
//! A body's claims need it to be one body with a sharp interface: above [`MIXING_THRESHOLD`]
//! the harness calls it mixed and its checks unresolved.
//!
//! Near neighbours are the particles within [`CONTACT`] Δx: on the square lattice the eight
//! around a particle (the diagonal at √2 Δx), on the hexagonal one its six, so a particle one
//! lattice cell away from its phase's others is not in contact with them.

/// Two particles closer than this many Δx are in contact (near neighbours).
pub const CONTACT: f64 = 1.6;

/// Above this share of mixed particles a body counts as mixed into the other phase.
pub const MIXING_THRESHOLD: f64 = 0.05;

/// The share of the members (`member`, of `n` particles) whose contacts (`pairs` (i, j),
/// each contact once in either order) are more than half non-members: NaN without a member.
/// A member with no contact at all (a single particle in a void) is not mixed into anything
/// and does not count as mixed.
pub fn mixed_share(
    n: usize,
    member: &[bool],
    pairs: impl IntoIterator<Item = (usize, usize)>,
) -> f64 {
    let (mut own, mut other) = (vec![0u32; n], vec![0u32; n]);
    let mut count = |i: usize, j: usize| {
        if member[i] {
            if member[j] {
                own[i] += 1;
            } else {
                other[i] += 1;
            }
        }
    };
    for (i, j) in pairs {
        count(i, j);
        count(j, i);
    }
    let total = member.iter().filter(|&&m| m).count();
    if total == 0 {
        return f64::NAN;
    }
    let mixed = (0..n).filter(|&i| member[i] && other[i] > own[i]).count();
    mixed as f64 / total as f64
}

#[cfg(test)]
mod tests {
    use super::super::cluster::{largest_cluster_share, pairs_brute_force};
    use super::*;
    use solver::particles::V2;

    /// A square lattice of spacing 1 over [0, 40)², the members those `inside` selects, with
    /// the contacts within 1.6 (pairs within 2h for h = 0.8).
    fn lattice(inside: impl Fn(f64, f64) -> bool) -> (usize, Vec<bool>, Vec<(usize, usize)>) {
        let pos: Vec<V2> = (0..1600)
            .map(|k| V2::new((k % 40) as f64, (k / 40) as f64))
            .collect();
        let member = pos.iter().map(|p| inside(p.x, p.y)).collect();
        let pairs = pairs_brute_force(&pos, &vec![0.5 * CONTACT; pos.len()]);
        (pos.len(), member, pairs)
    }

    fn disk(x: f64, y: f64) -> bool {
        (x - 20.0).hypot(y - 20.0) < 10.0
    }

    #[test]
    fn a_disk_is_not_mixed_and_is_one_body() {
        let (n, member, pairs) = lattice(disk);
        let m = mixed_share(n, &member, pairs.iter().copied());
        // Only the staircase's outermost corners may have more outside contacts than inside.
        assert!(m < 0.02, "{m}");
        assert_eq!(largest_cluster_share(n, &member, pairs), 1.0);
    }

    #[test]
    fn gas_sprinkled_into_the_liquid_is_mixed_and_not_one_body() {
        // The disk and 30 single particles in the liquid, each at least 3 cells from the others.
        let sprinkled = |x: f64, y: f64| (x as i64 % 4 == 1 && y as i64 % 4 == 1) && y < 4.0;
        let (n, member, pairs) = lattice(|x, y| disk(x, y) || sprinkled(x, y));
        let (n_disk, n_spray) = (
            member
                .iter()
                .enumerate()
                .filter(|&(k, &m)| m && disk((k % 40) as f64, (k / 40) as f64))
                .count(),
            10,
        );
        let m = mixed_share(n, &member, pairs.iter().copied());
        let expect = n_spray as f64 / (n_disk + n_spray) as f64;
        assert!((m - expect).abs() < 0.02, "{m} against {expect}");
        let one = largest_cluster_share(n, &member, pairs);
        assert!((one - n_disk as f64 / (n_disk + n_spray) as f64).abs() < 1e-12);
    }

    #[test]
    fn a_spray_two_cells_apart_is_all_mixed_and_no_body() {
        // Particles every other lattice point in both directions, among the other phase: no two
        // in contact (2 apart, beyond 1.6), so each is alone among foreign neighbours.
        let (n, member, pairs) = lattice(|x, y| x as i64 % 2 == 0 && y as i64 % 2 == 0);
        assert_eq!(mixed_share(n, &member, pairs.iter().copied()), 1.0);
        let one = largest_cluster_share(n, &member, pairs);
        assert!(one < 0.01, "{one}");
        assert!(mixed_share(4, &[false; 4], []).is_nan());
    }
}
