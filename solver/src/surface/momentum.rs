//! Momentum kept by the surface-tension force: each closed interface's net force set to zero.
//!
//! None of the three models' discrete forces sums to zero over a closed interface: a drop at
//! rest in a periodic box gains momentum at a rate of about 0.8 % of σ times its perimeter
//! (`solver/tests/surface_momentum.rs`). The correction, beyond the papers, groups the
//! particles that carry a force into interfaces (clusters of such particles linked by the
//! neighbour lists) and subtracts from each particle of an interface the acceleration
//! −F/M that removes the interface's net force F = Σ m_i a_i (M = Σ m_i over it). An
//! interface is every particle the model flags as on one (with or without a force: a
//! square's flat sides carry none but join its corners into one closed interface) or gives
//! a force (the zhang2022 force spread over the band), linked to those it lists as
//! neighbours. The force
//! on each interface then sums to zero to round-off, the total momentum is kept, and the
//! force's shape on the interface (what sets the pressure jump and the curvature flow) is
//! unchanged up to a uniform shift of the order of F/M.
//!
//! `momentum = "as_computed"` in `[physics.surface_tension]` keeps each paper's force as it
//! stands.

use super::{Interface, SurfaceState};
use crate::neighbours::ChunkedLists;
use crate::particles::{Fluid, V2};
use serde::{Deserialize, Serialize};

/// Whether the surface-tension force keeps momentum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Momentum {
    /// Each interface's net force removed (this module).
    #[default]
    Conserved,
    /// The model's force as its paper gives it.
    AsComputed,
}

/// Buffers reused between steps.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    /// The particles on an interface.
    members: Vec<usize>,
    /// Union-find parents, by particle (meaningful for members only).
    root: Vec<u32>,
    /// Net force and mass by representative.
    net: Vec<(V2, f64)>,
}

/// Removes each interface's net force from `state.accel` (the particles flagged on an
/// interface or given a force, linked by the neighbour lists `nb`, of `fluid` in its current
/// order).
pub fn conserve(fluid: &Fluid, nb: &ChunkedLists, state: &mut SurfaceState, scratch: &mut Scratch) {
    let on = |i: usize| state.flag[i] != Interface::Bulk || state.accel[i] != V2::zeros();
    let Scratch { members, root, net } = scratch;
    members.clear();
    members.extend((0..fluid.len()).filter(|&i| on(i)));
    if members.is_empty() {
        return;
    }
    root.resize(fluid.len(), 0);
    net.resize(fluid.len(), (V2::zeros(), 0.0));
    for &i in members.iter() {
        root[i] = i as u32;
    }
    for &i in members.iter() {
        for &j in nb.get(i) {
            if on(j as usize) {
                union(root, i as u32, j);
            }
        }
    }
    for &i in members.iter() {
        let r = find(root, i as u32) as usize;
        net[r] = (V2::zeros(), 0.0);
    }
    for &i in members.iter() {
        let r = find(root, i as u32) as usize;
        net[r].0 += fluid.mass[i] * state.accel[i];
        net[r].1 += fluid.mass[i];
    }
    for &i in members.iter() {
        let (f, m) = net[find(root, i as u32) as usize];
        state.accel[i] -= f / m;
    }
}

/// The representative of `i`'s set, halving the path on the way.
fn find(root: &mut [u32], mut i: u32) -> u32 {
    while root[i as usize] != i {
        let up = root[root[i as usize] as usize];
        root[i as usize] = up;
        i = up;
    }
    i
}

/// Joins the sets of `a` and `b` (the smaller representative becomes the root, so the
/// result does not depend on the order of the pairs).
fn union(root: &mut [u32], a: u32, b: u32) {
    let (ra, rb) = (find(root, a), find(root, b));
    if ra != rb {
        let (lo, hi) = (ra.min(rb), ra.max(rb));
        root[hi as usize] = lo;
    }
}
