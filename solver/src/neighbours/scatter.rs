//! Symmetric pair passes with a deterministic parallel scatter.
//!
//! A pair term that is the same for (i, j) and (j, i) up to sign and a factor of each side
//! (every term of the continuity and momentum equations is) need be computed once per pair.
//! A pass over the pairs (i, j) with j > i then adds to both particles; in parallel, the
//! adds to j would race. Here the particles are split into fixed blocks of consecutive
//! indices; the pass of one block adds into a buffer of its own that covers its particles
//! and the particles after it as far as its farthest neighbour (its *spill*). The block is
//! at least as long as the farthest reach of any particle, so a spill ends inside the next
//! block, and the total of particle k is its own block's entry plus, at most, one spill of
//! the block before: a sum of two terms, whose order does not matter in IEEE arithmetic.
//!
//! The blocks depend only on the number of particles and the neighbour lists, never on the
//! number of threads, and each block is summed in index order, so the totals are bitwise the
//! same for any thread count. Buffers are kept between steps: after the first, a pass
//! allocates nothing (unless the reach grows past every earlier one).

use rayon::prelude::*;

/// Four sums per particle (the force pass's a_x, a_y, Σ V_j v_ij·∇W_ij and the δ-SPH sum).
pub type Acc4 = [f64; 4];

/// The longest block chosen when the reach does not ask for more, in particles. In a wide
/// tank the reach (one row of cells) decides the block length, so a spill is as long as its
/// block; in a compact two-phase box n/16 does ([`BlockScatter::plan`]; docs/performance.md
/// gives the blocks of the benches).
pub const MAX_BLOCK: usize = 2048;

/// The shortest block, in particles.
pub const MIN_BLOCK: usize = 64;

/// Per-block buffers of a symmetric pair pass (see the module doc).
#[derive(Debug, Clone, Default)]
pub struct BlockScatter {
    n: usize,
    block: usize,
    /// `bufs[b]` holds the sums of particles `b·block ..  b·block + bufs[b].len()`.
    bufs: Vec<Vec<Acc4>>,
}

impl BlockScatter {
    /// Chooses the blocks for a pass over `n` particles in which particle i writes no index
    /// beyond `last(i)`: returns (particles per block, number of blocks). About n/16
    /// particles (so that threads have blocks to share even in small cases), between
    /// [`MIN_BLOCK`] and [`MAX_BLOCK`], but never shorter than the farthest reach + 1; a
    /// multiple of 64; decided by `n` and `last` alone.
    pub fn plan(&mut self, n: usize, last: impl Fn(usize) -> usize + Sync) -> (usize, usize) {
        let reach = (0..n)
            .into_par_iter()
            .with_min_len(4096)
            .map(|i| last(i).saturating_sub(i))
            .max()
            .unwrap_or(0);
        let block = (n / 16)
            .clamp(MIN_BLOCK, MAX_BLOCK)
            .max(reach + 1)
            .next_multiple_of(64);
        let nblocks = n.div_ceil(block);
        if self.bufs.len() < nblocks {
            self.bufs.resize_with(nblocks, Vec::new);
        }
        self.n = n;
        self.block = block;
        (block, nblocks)
    }

    /// Runs the pass planned by [`BlockScatter::plan`] (with the same `last`): for each block
    /// b in parallel, and each of its particles i in order, `pair(i, &mut ctx[b], out)` adds
    /// the terms of i's pairs with later particles j to `out[j − i]` and returns i's own
    /// sums, which are then added to `out[0]` (where the block's earlier particles have
    /// already added theirs). `ctx` has one entry per block (e.g. the block's neighbour
    /// lists, filled as the pass goes).
    pub fn run_blocks<C: Send>(
        &mut self,
        ctx: &mut [C],
        last: impl Fn(usize) -> usize + Sync,
        pair: impl Fn(usize, &mut C, &mut [Acc4]) -> Acc4 + Sync,
    ) {
        let (n, block) = (self.n, self.block);
        let nblocks = n.div_ceil(block);
        assert!(ctx.len() >= nblocks, "one context per block");
        self.bufs[..nblocks]
            .par_iter_mut()
            .zip(ctx[..nblocks].par_iter_mut())
            .enumerate()
            .for_each(|(b, (buf, ctx))| {
                let (s, e) = (b * block, ((b + 1) * block).min(n));
                let end = (s..e).map(&last).max().unwrap_or(s).max(e - 1) + 1;
                buf.clear();
                buf.resize(end - s, [0.0; 4]);
                for i in s..e {
                    let out = &mut buf[i - s..];
                    let own = pair(i, ctx, out);
                    for (o, x) in out[0].iter_mut().zip(own) {
                        *o += x;
                    }
                }
            });
    }

    /// [`BlockScatter::plan`] and [`BlockScatter::run_blocks`] without a context.
    pub fn run(
        &mut self,
        n: usize,
        last: impl Fn(usize) -> usize + Sync,
        pair: impl Fn(usize, &mut [Acc4]) -> Acc4 + Sync,
    ) {
        let (_, nblocks) = self.plan(n, &last);
        // A vector of a zero-sized type does not allocate.
        let mut units = vec![(); nblocks];
        self.run_blocks(&mut units, last, |i, _, out| pair(i, out));
    }

    /// Number of blocks of the last pass.
    pub fn blocks(&self) -> usize {
        if self.block == 0 {
            0
        } else {
            self.n.div_ceil(self.block)
        }
    }

    /// The sums of particle k after [`BlockScatter::run`].
    #[inline(always)]
    pub fn total(&self, k: usize) -> Acc4 {
        debug_assert!(k < self.n);
        let b = k / self.block;
        let mut t = self.bufs[b][k - b * self.block];
        if b > 0 {
            if let Some(spill) = self.bufs[b - 1].get(k - (b - 1) * self.block) {
                for (x, y) in t.iter_mut().zip(spill) {
                    *x += y;
                }
            }
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Random "neighbour lists" (each i with later partners up to `reach` ahead): the
    /// scattered sums equal the sums gathered pair by pair, and do not depend on threads.
    fn sums(n: usize, pairs: &[Vec<usize>], threads: usize) -> Vec<Acc4> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut s = BlockScatter::default();
            s.run(
                n,
                |i| pairs[i].iter().copied().max().unwrap_or(i),
                |i, out| {
                    let mut own = [0.0; 4];
                    for &j in &pairs[i] {
                        let t = ((i * 31 + j * 17) % 97) as f64 * 0.01 + 0.1;
                        own[0] += t;
                        own[1] += i as f64;
                        out[j - i][0] -= t;
                        out[j - i][2] += j as f64 - i as f64;
                        out[j - i][3] += 1.0;
                    }
                    own
                },
            );
            (0..n).map(|k| s.total(k)).collect()
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        #[test]
        fn scatter_equals_the_pairwise_sums(
            n in 1usize..9000, reach in 1usize..5000, seed in 0u64..1000
        ) {
            let mut pairs = vec![Vec::new(); n];
            let mut x = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            for (i, p) in pairs.iter_mut().enumerate() {
                for _ in 0..3 {
                    x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    let j = i + 1 + (x >> 33) as usize % reach;
                    if j < n && !p.contains(&j) {
                        p.push(j);
                    }
                }
                p.sort_unstable();
            }
            let mut want = vec![[0.0f64; 4]; n];
            for (i, p) in pairs.iter().enumerate() {
                for &j in p {
                    let t = ((i * 31 + j * 17) % 97) as f64 * 0.01 + 0.1;
                    want[i][0] += t;
                    want[i][1] += i as f64;
                    want[j][0] -= t;
                    want[j][2] += j as f64 - i as f64;
                    want[j][3] += 1.0;
                }
            }
            let one = sums(n, &pairs, 1);
            for k in 0..n {
                for l in 0..4 {
                    prop_assert!((one[k][l] - want[k][l]).abs() <= 1e-9 * (1.0 + want[k][l].abs()),
                        "particle {} lane {}: {} vs {}", k, l, one[k][l], want[k][l]);
                }
            }
            let two = sums(n, &pairs, 2);
            prop_assert!(one.iter().flatten().zip(two.iter().flatten()).all(|(a, b)| a.to_bits() == b.to_bits()));
        }
    }
}
