//! The batch and the intact paths against the general evaluation, bit for bit.
use super::*;
use crate::interface::law::CohesiveParameters;
use crate::kernel::Kernel;

/// Four elements of face size `m` along a curved, tilted line, with different penalties and
/// strengths per lane; node numbers 0.. in order (bottom face, then top face, per element).
fn elements(m: usize, reference_frame: bool) -> Vec<InterfaceElement> {
    (0..LANES)
        .map(|l| {
            let s = l as f64;
            let x: Vec<[f64; 2]> = (0..m)
                .map(|j| {
                    let xi = j as f64 / (m - 1) as f64;
                    [s + 0.9 * xi, 0.1 * s + 0.3 * xi + 0.04 * xi * (1.0 - xi)]
                })
                .collect();
            let bottom: Vec<usize> = (0..m).map(|j| 2 * m * l + j).collect();
            let top: Vec<usize> = (0..m).map(|j| 2 * m * l + m + j).collect();
            let mut p = CohesiveParameters::example(0.3, 0.0);
            p.penalty_normal *= 1.0 + 0.1 * s;
            p.penalty_shear *= 1.0 + 0.05 * s;
            p.strength_shear *= 1.0 + 0.2 * s;
            let mut e =
                InterfaceElement::new(l, &bottom, &top, &x, InterfaceLaw::Cohesive(p), 25.0)
                    .unwrap();
            if reference_frame {
                e.use_reference_frame();
            }
            e
        })
        .collect()
}

/// Global displacements: a rigid rotation by `angle` (rad) about the origin and a
/// pseudo-random perturbation of amplitude `amplitude` (mm).
fn displacements(elements: &[InterfaceElement], angle: f64, amplitude: f64) -> Vec<f64> {
    let n: usize = elements.iter().map(|e| e.nodes().len()).sum();
    let mut u = vec![0.0; 2 * n];
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let (c, s) = (angle.cos(), angle.sin());
    for e in elements {
        let m = e.point_count();
        for (a, &node) in e.nodes().iter().enumerate() {
            let x = e.x0[a % m];
            u[2 * node] = (c - 1.0) * x[0] - s * x[1] + amplitude * next();
            u[2 * node + 1] = s * x[0] + (c - 1.0) * x[1] + amplitude * next();
        }
    }
    u
}

/// Committed histories of the elements (consecutive), with the failure index of some points
/// raised so that the max(d̄_old, d̄) takes both sides.
fn committed(elements: &[InterfaceElement]) -> (Vec<f64>, Vec<usize>) {
    let mut h = Vec::new();
    let mut offsets = Vec::new();
    for e in elements {
        offsets.push(h.len());
        let mut s = vec![0.0; e.history_len()];
        e.initial_history(&mut s);
        h.extend(s);
    }
    for (k, v) in h.chunks_mut(PointState::LEN).enumerate() {
        if k % 3 == 1 {
            v[5] = 0.4;
        }
    }
    (h, offsets)
}

/// The general path of each element: (force, energies, trial).
fn general(
    elements: &[InterfaceElement],
    u: &[f64],
    committed: &[f64],
    offsets: &[usize],
) -> Vec<(Vec<f64>, Energies, Vec<f64>)> {
    elements
        .iter()
        .zip(offsets)
        .map(|(e, &o)| {
            let ue: Vec<f64> = e
                .nodes()
                .iter()
                .flat_map(|&n| [u[2 * n], u[2 * n + 1]])
                .collect();
            let len = e.history_len();
            let mut trial = vec![f64::NAN; len];
            let mut force = vec![0.0; ue.len()];
            let energies = e
                .evaluate_points(
                    1e-9,
                    &ue,
                    &committed[o..o + len],
                    &mut trial,
                    &mut force,
                    None,
                    false,
                )
                .unwrap();
            (force, energies, trial)
        })
        .collect()
}

fn bits(e: &Energies) -> [u64; 4] {
    [e.stored, e.fracture, e.friction, e.viscous].map(f64::to_bits)
}

/// Every intact configuration: face sizes 2 and 3, co-rotated and reference frames, at rest
/// and under a 0.4 rad rotation with openings up to ~3e-4 mm (d̄ up to ~0.6, below onset;
/// both signs of δ_n). The batch and the scalar intact path give the general path's force,
/// energies and trial state to the last bit.
#[test]
fn batch_is_bit_identical_to_the_general_path() {
    for m in [2, 3] {
        for reference_frame in [false, true] {
            for (angle, amplitude) in [(0.0, 0.0), (0.0, 4e-4), (0.4, 4e-4), (-1.1, 2e-4)] {
                let els = elements(m, reference_frame);
                let u = displacements(&els, angle, amplitude);
                let (h, offsets) = committed(&els);
                let want = general(&els, &u, &h, &offsets);
                let batches = InterfaceBatches::new(&els);
                assert_eq!(batches.counts(), (1, 1));
                let mut trial = vec![f64::NAN; h.len()];
                let mut slot = [[[f64::NAN; LANES]; 2]; 9];
                let mut energies = [Energies::default(); LANES];
                assert!(
                    batches.force(0, &u, &h, &offsets, &mut trial, 0, &mut slot, &mut energies),
                    "intact batch declined: m {m}, reference frame {reference_frame}, angle {angle}"
                );
                for (l, (force, en, tr)) in want.iter().enumerate() {
                    for a in 0..2 * m {
                        for r in 0..2 {
                            assert_eq!(
                                slot[a][r][l].to_bits(),
                                force[2 * a + r].to_bits(),
                                "force, lane {l}, node {a}, component {r}"
                            );
                        }
                    }
                    assert_eq!(bits(&energies[l]), bits(en), "energies, lane {l}");
                    let o = offsets[l];
                    let got: Vec<u64> =
                        trial[o..o + tr.len()].iter().map(|v| v.to_bits()).collect();
                    let expected: Vec<u64> = tr.iter().map(|v| v.to_bits()).collect();
                    assert_eq!(got, expected, "trial state, lane {l}");
                    // The scalar intact path too.
                    let e = &els[l];
                    let ue: Vec<f64> = e
                        .nodes()
                        .iter()
                        .flat_map(|&n| [u[2 * n], u[2 * n + 1]])
                        .collect();
                    let mut f = vec![0.0; ue.len()];
                    let mut t = vec![f64::NAN; tr.len()];
                    let en2 = e
                        .force_intact(&ue, &h[o..o + tr.len()], &mut t, &mut f)
                        .expect("intact element");
                    assert_eq!(bits(&en2), bits(en));
                    assert_eq!(
                        f.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                        force.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
                    );
                    assert_eq!(t.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), expected);
                }
            }
        }
    }
}

/// A damaged point, an opening past onset or a non-finite displacement anywhere in the batch:
/// the batch declines and writes nothing (the caller then takes the general path).
#[test]
fn batch_declines_unless_every_point_is_intact() {
    let els = elements(3, false);
    let batches = InterfaceBatches::new(&els);
    let (h, offsets) = committed(&els);
    let mut damaged = h.clone();
    damaged[offsets[2] + PointState::LEN] = 0.25;
    let u = displacements(&els, 0.2, 1e-4);
    let mut past_onset = u.clone();
    // Top node of lane 1's middle point lifted by 0.01 mm: d̄ ≈ 15.
    past_onset[2 * (2 * 3 + 3 + 1) + 1] += 0.01;
    let mut not_finite = u.clone();
    not_finite[2 * 20] = f64::NAN;
    for (u, h) in [(&u, &damaged), (&past_onset, &h), (&not_finite, &h)] {
        let mut trial = vec![7.0; h.len()];
        let mut slot = [[[7.0; LANES]; 2]; 9];
        let mut energies = [Energies::default(); LANES];
        assert!(!batches.force(0, u, h, &offsets, &mut trial, 0, &mut slot, &mut energies));
        assert!(trial.iter().all(|&v| v == 7.0), "trial written");
        assert!(
            slot.as_flattened().as_flattened().iter().all(|&v| v == 7.0),
            "force written"
        );
    }
    // A partial batch is never packed.
    assert_eq!(InterfaceBatches::new(&els[..3]).counts(), (1, 0));
}
