//! Neighbour lists in chunks of consecutive particles ([`ChunkedLists`]), each chunk in
//! compressed-row form ([`Csr`]) with an optional value per pair.

use super::periodic::Periodic;
use super::CHUNK;
use rayon::prelude::*;

/// One chunk's neighbour lists in compressed-row form, with an optional value per pair.
#[derive(Debug, Clone, Default)]
pub struct Csr {
    /// `idx[offsets[l]..offsets[l + 1]]` are the neighbours of the chunk's l-th particle.
    pub(crate) offsets: Vec<u32>,
    pub(crate) idx: Vec<u32>,
    /// One value per pair, or none.
    pub(crate) val: Vec<f64>,
    /// Per particle, how many of its neighbours come before it (j < i), where the builder
    /// noted it; empty otherwise.
    pub(crate) split: Vec<u32>,
}

impl Csr {
    /// Empties the chunk, keeping its buffers.
    fn clear(&mut self) {
        self.offsets.clear();
        self.idx.clear();
        self.val.clear();
        self.split.clear();
        self.offsets.push(0);
    }

    /// Ends the current particle's list.
    #[inline(always)]
    pub(crate) fn end_particle(&mut self) {
        self.offsets.push(self.idx.len() as u32);
    }
}

/// Neighbour lists for `n` particles, stored in chunks of consecutive particles (of
/// [`CHUNK`] particles, or of the blocks of a symmetric pass, see [`crate::neighbours::scatter`]).
///
/// A list holds either every neighbour j of i or, when [`ChunkedLists::later_only`], only
/// those with j > i (the fluid lists of a case without surface tension, whose passes are all
/// symmetric). Either way a list is in increasing order of j.
#[derive(Debug, Clone)]
pub struct ChunkedLists {
    n: usize,
    chunk: usize,
    later_only: bool,
    chunks: Vec<Csr>,
    /// The periodic axes the lists were built with: a pair's separation is
    /// `periodic.image(x_i − x_j)`.
    periodic: Periodic,
}

impl Default for ChunkedLists {
    fn default() -> Self {
        ChunkedLists {
            n: 0,
            chunk: CHUNK,
            later_only: false,
            chunks: Vec::new(),
            periodic: Periodic::none(),
        }
    }
}

impl ChunkedLists {
    /// Rebuilds the lists: `fill(i, out)` appends the neighbours of particle i to `out`.
    /// Buffers are reused, so after the first steps no allocation happens.
    pub fn build(&mut self, n: usize, fill: impl Fn(usize, &mut Vec<u32>) + Sync) {
        self.build_noting(n, false, fill);
    }

    /// [`ChunkedLists::build`] for lists of particles of one set, each filled in ascending
    /// order, noting where each list passes its own particle ([`ChunkedLists::later_with`]).
    pub fn build_ascending(&mut self, n: usize, fill: impl Fn(usize, &mut Vec<u32>) + Sync) {
        self.build_noting(n, true, fill);
    }

    fn build_noting(&mut self, n: usize, split: bool, fill: impl Fn(usize, &mut Vec<u32>) + Sync) {
        self.chunks_for(n, CHUNK, false)
            .par_iter_mut()
            .enumerate()
            .for_each(|(c, csr)| {
                for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                    let start = csr.idx.len();
                    fill(i, &mut csr.idx);
                    if split {
                        let k = csr.idx[start..].partition_point(|&j| (j as usize) < i);
                        csr.split.push(k as u32);
                    }
                    csr.end_particle();
                }
            });
    }

    /// The chunks for `n` particles in chunks of `chunk`, emptied (kept from earlier
    /// builds, so no allocation after the first steps). Chunk c holds particles
    /// `c·chunk..(c + 1)·chunk`, each ended by [`Csr::end_particle`]; `later_only` says
    /// whether the lists will hold only the neighbours j > i.
    pub(crate) fn chunks_for(&mut self, n: usize, chunk: usize, later_only: bool) -> &mut [Csr] {
        assert!(chunk > 0, "chunk of 0 particles");
        self.n = n;
        self.chunk = chunk;
        self.later_only = later_only;
        let nchunks = n.div_ceil(chunk);
        if self.chunks.len() < nchunks {
            self.chunks.resize_with(nchunks, Csr::default);
        }
        let chunks = &mut self.chunks[..nchunks];
        for c in chunks.iter_mut() {
            c.clear();
        }
        chunks
    }

    /// The periodic axes the lists were built with ([`crate::neighbours::periodic`]): every stage takes
    /// the separation of a listed pair as `periodic().image(x_i − x_j)`.
    #[inline(always)]
    pub fn periodic(&self) -> Periodic {
        self.periodic
    }

    /// Sets the periodic axes of the lists (the search does, as it builds them).
    pub fn set_periodic(&mut self, periodic: Periodic) {
        self.periodic = periodic;
    }

    /// Whether each list holds only the neighbours j > i (see the type's doc).
    pub fn later_only(&self) -> bool {
        self.later_only
    }

    /// Neighbours of particle i.
    #[inline(always)]
    pub fn get(&self, i: usize) -> &[u32] {
        let csr = &self.chunks[i / self.chunk];
        let l = i % self.chunk;
        &csr.idx[csr.offsets[l] as usize..csr.offsets[l + 1] as usize]
    }

    /// Neighbours of particle i and their values (one per pair when the builder stored
    /// them, as the fluid search does; empty otherwise).
    #[inline(always)]
    pub fn get_with(&self, i: usize) -> (&[u32], &[f64]) {
        let csr = &self.chunks[i / self.chunk];
        let l = i % self.chunk;
        let r = csr.offsets[l] as usize..csr.offsets[l + 1] as usize;
        (&csr.idx[r.clone()], csr.val.get(r).unwrap_or(&[]))
    }

    /// The neighbours j > i of particle i (a list is ascending, so they are its suffix) and
    /// their values, as [`ChunkedLists::get_with`] gives them: from the split the builder
    /// noted, else found by bisection.
    #[inline(always)]
    pub fn later_with(&self, i: usize) -> (&[u32], &[f64]) {
        let (csr, a, b, k) = self.located(i);
        (&csr.idx[a + k..b], csr.val.get(a + k..b).unwrap_or(&[]))
    }

    /// The neighbours of particle i split into those before it (j < i) and after it (j > i),
    /// with the split the builder noted, else found by bisection.
    #[inline(always)]
    pub fn split_at_self(&self, i: usize) -> (&[u32], &[u32]) {
        let (csr, a, b, k) = self.located(i);
        csr.idx[a..b].split_at(k)
    }

    /// Particle i's chunk, its list's range there, and how many of its neighbours come
    /// before it.
    #[inline(always)]
    fn located(&self, i: usize) -> (&Csr, usize, usize, usize) {
        let csr = &self.chunks[i / self.chunk];
        let l = i % self.chunk;
        let (a, b) = (csr.offsets[l] as usize, csr.offsets[l + 1] as usize);
        let k = if self.later_only {
            0
        } else {
            match csr.split.get(l) {
                Some(&k) => k as usize,
                None => csr.idx[a..b].partition_point(|&j| (j as usize) < i),
            }
        };
        (csr, a, b, k)
    }

    /// Number of particles the lists were built for.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether the lists are empty.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Total number of directed pairs (i, j) and (j, i) counted apart, whether the lists
    /// hold both or only the later one.
    pub fn pairs(&self) -> usize {
        if self.n == 0 {
            return 0;
        }
        let stored: usize = self.chunks[..self.n.div_ceil(self.chunk)]
            .iter()
            .map(|c| c.idx.len())
            .sum();
        if self.later_only {
            2 * stored
        } else {
            stored
        }
    }
}
