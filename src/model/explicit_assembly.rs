//! The internal force of the explicit driver: no tangent, streaming element data, a
//! deterministic parallel scatter.
//!
//! [`super::assembly::Assembly`] serves the Newton driver: per-kernel buffers with an n × n
//! tangent, the free-DOF sparsity pattern and a scatter map of every tangent entry. The
//! explicit driver asks for forces only, every step, so it has its own assembly that
//! allocates and touches none of that:
//!
//! 1. **Element forces, in parallel.** The Q9 solids are packed into SoA batches of
//!    [`LANES`] elements ([`Q9Batches`]: the inverse Jacobian and the weighted modulus at each
//!    Gauss point, 720 B an element); the interface elements too, [`LANES`] consecutive
//!    elements a batch ([`InterfaceBatches`]), when all the batch's points are intact and
//!    below onset; the other interface elements are evaluated one by one through
//!    [`Kernel::force`] (its intact path, else the general one). Each batch writes its own
//!    slot of a force buffer laid out `[batch][node][component][lane]`, so the tasks never
//!    share a write.
//! 2. **Node sums, in parallel over nodes.** The internal force of node n is the sum of the
//!    slots that name it, in a fixed order (solid batches by index, then interfaces by
//!    index) held in a compressed list built once. Every sum is thus done in the same order
//!    whatever the number of threads, and the result is bit-for-bit the same on any thread
//!    count (test `explicit_threads_bit_for_bit`).
//! 3. **Energies** are summed serially in element order from per-element values the kernels
//!    computed anyway (½ E·S w per Gauss point; the interface points' stored energy and
//!    dissipations), so the energy balance is checked every step at the cost of one pass
//!    over one number per element.
//!
//! Everything runs under [`FlushToZero`] (subnormal numbers flushed to zero, per thread and
//! per task, see its module).

use rayon::prelude::*;

use super::Model;
use super::assembly::ModelEnergies;
use super::flush_to_zero::FlushToZero;
use crate::element::Kinematics;
use crate::element::q9_batch::{BatchForce, LANES, Lane, Q9Batches};
use crate::interface::element::batch::InterfaceBatches;
use crate::kernel::{Energies, Kernel};
use crate::{Error, Result};

/// Batches (or interface elements) per parallel task.
const TASK_BATCHES: usize = 16;

/// Nodes per parallel task of the node sums.
const TASK_NODES: usize = 2048;

/// Values of one force slot (`[node][component][lane]`).
const SLOT: usize = 9 * 2 * LANES;

/// Force buffers and the node sums of a model's explicit internal force.
#[derive(Debug)]
pub struct ExplicitAssembly {
    /// Solid batches, one set per kinematics present (almost always one).
    solids: Vec<Q9Batches>,
    /// Interface batches (the lanes of the interface slots).
    interfaces: InterfaceBatches,
    /// Force slots: the solid batches (all sets, in order), then the interface elements
    /// (element e is lane e % LANES of interface slot e / LANES).
    force: Vec<BatchForce>,
    /// Number of solid slots.
    solid_slots: usize,
    /// Strain energy of each solid batch lane.
    solid_energy: Vec<Lane>,
    /// Energies of each interface element.
    interface_energy: Vec<Energies>,
    /// Node n sums the values at `sources[start[n]..start[n + 1]]` of the flattened slots
    /// (the index of the x value; y is `LANES` further).
    start: Vec<u32>,
    sources: Vec<u32>,
}

impl ExplicitAssembly {
    /// Pack the model's kernels and build the node sums.
    pub fn new(model: &Model) -> Result<Self> {
        let mut solids = Vec::new();
        for kin in [Kinematics::Linear, Kinematics::TotalLagrangian] {
            let of_kind: Vec<_> = model
                .solids
                .iter()
                .filter(|s| s.kinematics() == kin)
                .cloned()
                .collect();
            if !of_kind.is_empty() {
                solids.push(Q9Batches::new(&of_kind));
            }
        }
        let solid_batches: usize = solids.iter().map(Q9Batches::len).sum();
        let interface_slots = model.interfaces.len().div_ceil(LANES);
        let too_many = || {
            Error::Computation(
                "the model is too large for the explicit force buffers (2³² values)".into(),
            )
        };
        if (solid_batches + interface_slots) * SLOT > u32::MAX as usize {
            return Err(too_many());
        }
        // (node, source) pairs in the fixed order, then grouped by node (stable sort).
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        let mut base = 0;
        for set in &solids {
            for b in 0..set.len() {
                let nodes = set.nodes(b);
                let elements = set.elements(b);
                for (a, lanes) in nodes.iter().enumerate() {
                    for (l, &n) in lanes.iter().enumerate() {
                        if elements[l] != usize::MAX {
                            let x = (base + b) * SLOT + a * 2 * LANES + l;
                            pairs.push((n, x as u32));
                        }
                    }
                }
            }
            base += set.len();
        }
        let interface_base = solid_batches * SLOT;
        for (e, k) in model.interfaces.iter().enumerate() {
            for (a, &n) in k.nodes().iter().enumerate() {
                let x = interface_base + (e / LANES) * SLOT + a * 2 * LANES + e % LANES;
                pairs.push((n as u32, x as u32));
            }
        }
        pairs.sort_by_key(|&(n, _)| n);
        let node_count = model.mesh.nodes.len();
        let mut start = vec![0u32; node_count + 1];
        for &(n, _) in &pairs {
            start[n as usize + 1] += 1;
        }
        for n in 0..node_count {
            start[n + 1] += start[n];
        }
        let sources: Vec<u32> = pairs.into_iter().map(|(_, x)| x).collect();
        // The invariant the node sums rely on (they read without bounds checks).
        let values = (solid_batches + interface_slots) * SLOT;
        assert!(sources.iter().all(|&x| x as usize + LANES < values));
        Ok(Self {
            solids,
            interfaces: InterfaceBatches::new(&model.interfaces),
            force: vec![[[[0.0; LANES]; 2]; 9]; solid_batches + interface_slots],
            solid_slots: solid_batches,
            solid_energy: vec![[0.0; LANES]; solid_batches],
            interface_energy: vec![Energies::default(); model.interfaces.len()],
            start,
            sources,
        })
    }

    /// Evaluate every kernel at the global displacement `u` with time increment `dt` (reads
    /// the committed history, writes the trial history) and write the internal force of
    /// every mesh DOF into `f_int[..2 × nodes]`.
    pub fn evaluate(
        &mut self,
        model: &mut Model,
        u: &[f64],
        dt: f64,
        f_int: &mut [f64],
    ) -> Result<ModelEnergies> {
        self.solid_forces(model, u)?;
        self.interface_forces(model, u, dt)?;
        self.node_sums(&mut f_int[..2 * model.mesh.nodes.len()]);
        let _ftz = FlushToZero::enter();
        let mut e = ModelEnergies::default();
        for lanes in &self.solid_energy {
            for v in lanes {
                e.strain += v;
            }
        }
        for v in &self.interface_energy {
            e.interface += *v;
        }
        if !(e.strain.is_finite() && e.interface.stored.is_finite()) {
            return Err(Error::Computation(
                "non-finite energy after assembly".into(),
            ));
        }
        Ok(e)
    }

    fn solid_forces(&mut self, model: &Model, u: &[f64]) -> Result<()> {
        let mut offset = 0;
        for set in &self.solids {
            let range = offset..offset + set.len();
            offset += set.len();
            let failed = self.force[range.clone()]
                .par_chunks_mut(TASK_BATCHES)
                .zip(self.solid_energy[range].par_chunks_mut(TASK_BATCHES))
                .enumerate()
                .map(|(task, (forces, energies))| {
                    let _ftz = FlushToZero::enter();
                    let mut ok = true;
                    for (i, (f, e)) in forces.iter_mut().zip(energies).enumerate() {
                        ok &= set.force(task * TASK_BATCHES + i, u, f, e);
                    }
                    ok
                })
                .any(|ok| !ok);
            if failed {
                return Err(Self::solid_error(model, set, u));
            }
        }
        Ok(())
    }

    /// The error of the first failing element of `set`, from the general kernel.
    fn solid_error(model: &Model, set: &Q9Batches, u: &[f64]) -> Error {
        let mut force = [[[0.0; LANES]; 2]; 9];
        let mut energy = [0.0; LANES];
        for b in 0..set.len() {
            if set.force(b, u, &mut force, &mut energy) {
                continue;
            }
            for &e in set.elements(b).iter().filter(|&&e| e != usize::MAX) {
                let k = &model.solids[e];
                let ue: Vec<f64> = k
                    .nodes()
                    .iter()
                    .flat_map(|&n| [u[2 * n], u[2 * n + 1]])
                    .collect();
                let mut f = [0.0; 18];
                match k.force(0.0, &ue, &[], &mut [], &mut f) {
                    Err(err) => return err,
                    Ok(en) if !en.stored.is_finite() => {
                        return Error::Computation(format!(
                            "element {}: non-finite strain energy",
                            k.id()
                        ));
                    }
                    Ok(_) => {}
                }
            }
        }
        Error::Computation("a solid element failed in the explicit force".into())
    }

    fn interface_forces(&mut self, model: &mut Model, u: &[f64], dt: f64) -> Result<()> {
        if model.interfaces.is_empty() {
            return Ok(());
        }
        let (committed, trial) = model.history.split_mut();
        // The trial history of each task's elements (contiguous: element offsets increase).
        let mut trial_chunks: Vec<&mut [f64]> = Vec::new();
        let mut rest = trial;
        let per_task = TASK_BATCHES * LANES;
        for group in model.interfaces.chunks(per_task) {
            let len: usize = group.iter().map(|k| k.history_len()).sum();
            let (head, tail) = rest.split_at_mut(len);
            trial_chunks.push(head);
            rest = tail;
        }
        let interfaces = &model.interfaces;
        let offsets = &model.history_offsets;
        let batches = &self.interfaces;
        self.force[self.solid_slots..]
            .par_chunks_mut(TASK_BATCHES)
            .zip(self.interface_energy.par_chunks_mut(per_task))
            .zip(trial_chunks.into_par_iter())
            .enumerate()
            .try_for_each(|(task, ((slots, energies), trial))| {
                let _ftz = FlushToZero::enter();
                let first = task * per_task;
                let origin = offsets[first];
                let mut ue = [0.0; 12];
                let mut fe = [0.0; 12];
                // A batch whose points are all intact takes the batch kernel; the others
                // (and a batch that cannot) go element by element.
                let mut by_element = [false; TASK_BATCHES];
                for (s, slot) in slots.iter_mut().enumerate() {
                    let lanes = s * LANES..((s + 1) * LANES).min(energies.len());
                    by_element[s] = !batches.force(
                        task * TASK_BATCHES + s,
                        u,
                        committed,
                        offsets,
                        trial,
                        origin,
                        slot,
                        &mut energies[lanes],
                    );
                }
                for (i, energy) in energies.iter_mut().enumerate() {
                    if !by_element[i / LANES] {
                        continue;
                    }
                    let e = first + i;
                    let k = &interfaces[e];
                    let nodes = k.nodes();
                    for (a, &n) in nodes.iter().enumerate() {
                        ue[2 * a] = u[2 * n];
                        ue[2 * a + 1] = u[2 * n + 1];
                    }
                    let n = 2 * nodes.len();
                    fe[..n].fill(0.0);
                    let (o, len) = (offsets[e], k.history_len());
                    *energy = k.force(
                        dt,
                        &ue[..n],
                        &committed[o..o + len],
                        &mut trial[o - origin..o - origin + len],
                        &mut fe[..n],
                    )?;
                    let slot = &mut slots[i / LANES];
                    for a in 0..nodes.len() {
                        slot[a][0][i % LANES] = fe[2 * a];
                        slot[a][1][i % LANES] = fe[2 * a + 1];
                    }
                }
                Ok(())
            })
    }

    fn node_sums(&self, f_int: &mut [f64]) {
        let value = self.force.as_flattened().as_flattened().as_flattened();
        f_int
            .par_chunks_mut(2 * TASK_NODES)
            .enumerate()
            .for_each(|(task, f)| {
                let _ftz = FlushToZero::enter();
                let first = task * TASK_NODES;
                let start = &self.start[first..first + f.len() / 2 + 1];
                for (i, fx) in f.chunks_exact_mut(2).enumerate() {
                    let (mut x, mut y) = (0.0, 0.0);
                    for &s in &self.sources[start[i] as usize..start[i + 1] as usize] {
                        let s = s as usize;
                        // SAFETY: every source satisfies s + LANES < value.len(), asserted
                        // when the list was built (`new`); `value` is never resized.
                        unsafe {
                            x += *value.get_unchecked(s);
                            y += *value.get_unchecked(s + LANES);
                        }
                    }
                    fx[0] = x;
                    fx[1] = y;
                }
            });
    }
}
