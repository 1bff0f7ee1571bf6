//! Mirror symmetry of an assembly, and the subspace a response lives in.
//!
//! Frame: x along the beam (L), y transverse (T), z vertical (V); roll
//! (R), pitch (P) and yaw (Y) about x, y and z.
//!
//! Reflecting y -> -y maps displacements (x, y, z) to (x, -y, z) and
//! rotations, which are pseudo-vectors, (rx, ry, rz) to (-rx, ry, -rz). If
//! the assembly is unchanged by the reflection, its dynamic stiffness D(w)
//! commutes with it at every frequency, exactly, whatever the elements do
//! inside: the coordinates even under it (L, V, P of every body) and the odd
//! ones (T, R, Y) do not couple. Reflecting x -> -x likewise separates
//! (T, V, R) from (L, P, Y). With both, the four families L-P, T-R, V and Y
//! are independent: a longitudinal response of a mirror-symmetric
//! suspension needs only the L and P coordinates of each body, and of each
//! element only the motions those coordinates reach (bending in the x-z
//! plane and stretch; `EndStiffness::end_dynamic_stiffness_masked`).
//!
//! The test is on the model, not on numbers: every member has a mirror
//! image (a member with the same element, by [`Member::same_as`] and equal
//! tension, or itself) with reflected attachment offsets at both ends and
//! the reflected frame, every element is symmetric in its own frame
//! (`EndStiffness::reflection_symmetric`), every spring has a mirror image
//! with the reflected stiffness and the same loss, and the bodies' products
//! of inertia that the reflection would flip are zero. Offsets and frames
//! must mirror to 1e-12 m and 1e-12; anything else means no symmetry, and
//! the full system is solved.

use super::wire::M12;
use super::{Anchor, Assembly, Attachment, Parts};
use crate::linalg::CMat;
use num_complex::Complex64;

type C = Complex64;

/// Parity of (x, y, z, rx, ry, rz) under y -> -y.
const EVEN_Y: [bool; 6] = [true, false, true, false, true, false];
/// Parity of (x, y, z, rx, ry, rz) under x -> -x.
const EVEN_X: [bool; 6] = [false, true, true, true, false, false];

/// Element-frame motions a body coordinate family can reach: `[bending in
/// the x-z plane (ux, ry), bending in the y-z plane (uy, rx), stretch (uz),
/// torsion (rz)]`, by end DOF.
const MOTION_OF_DOF: [usize; 6] = [0, 1, 2, 1, 0, 3];

/// The body coordinates a response needs, what each member must evaluate
/// for them, and the maps that assemble D(w) on them directly.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Subspace {
    /// body coordinates, ascending
    pub(crate) idx: Vec<usize>,
    /// per member: which element-frame motions reach them
    pub(crate) motions: Vec<[bool; 4]>,
    /// per part (members then springs): the nonzero entries of the rigid
    /// map from the kept coordinates to the part's 12 end DOFs, as (end
    /// DOF, kept index, weight)
    maps: Vec<Vec<(usize, usize, f64)>>,
    /// the tension's geometric stiffness on the kept coordinates (m x m)
    k_geo: Vec<f64>,
    /// the mass matrix on the kept coordinates (m x m)
    mass: Vec<f64>,
}

impl Subspace {
    /// Whether it is every coordinate.
    pub(crate) fn is_full(&self, n: usize) -> bool {
        self.idx.len() == n
    }

    /// The member motion masks, or `None` for the full system of `n`
    /// coordinates (nothing to leave out).
    pub(crate) fn masks(&self, n: usize) -> Option<&[[bool; 4]]> {
        (!self.is_full(n)).then_some(self.motions.as_slice())
    }

    /// D(w) on the kept coordinates from the parts' end stiffnesses:
    /// sum_p G_p^T D_p G_p + K_geo - w^2 M, entry by entry through the
    /// sparse rigid maps (the same sum as `Assembly::assemble`, only over
    /// what is kept).
    pub(crate) fn assemble(&self, parts: &Parts, omega: f64) -> CMat {
        let m = self.idx.len();
        let w2 = omega * omega;
        let mut d = CMat::zeros(m);
        for (z, (k, ms)) in d.a.iter_mut().zip(self.k_geo.iter().zip(&self.mass)) {
            *z = C::new(k - w2 * ms, 0.0);
        }
        for (p, mat) in parts.iter().enumerate() {
            let map = &self.maps[p];
            for &(u, a, ga) in map {
                for &(v, b, gb) in map {
                    d.a[a * m + b] += mat[u][v] * (ga * gb);
                }
            }
        }
        d
    }

    /// The 12 end motions G_p x of part `p` (global axes) for `x` on the
    /// kept coordinates.
    pub(crate) fn end_motion(&self, p: usize, x: &[C]) -> [C; 12] {
        let mut e = [C::new(0.0, 0.0); 12];
        for &(u, a, ga) in &self.maps[p] {
            e[u] += x[a] * ga;
        }
        e
    }

    /// x^H G_p^T Im(D_p) G_p x for part `p` with end stiffness `mat` and
    /// `x` on the kept coordinates: the part's dissipation.
    pub(crate) fn dissipation(&self, p: usize, mat: &M12, x: &[C]) -> f64 {
        let map = &self.maps[p];
        let mut s = C::new(0.0, 0.0);
        for &(u, a, ga) in map {
            let mut acc = C::new(0.0, 0.0);
            for &(v, b, gb) in map {
                acc += x[b] * (mat[u][v].im * gb);
            }
            s += x[a].conj() * ga * acc;
        }
        s.re
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12
}

/// `p` with axis `axis` reflected, for a translation-like vector.
fn mirrored(p: [f64; 3], axis: usize) -> [f64; 3] {
    let mut q = p;
    q[axis] = -q[axis];
    q
}

fn same_point(a: &Attachment, b: &Attachment, axis: usize) -> bool {
    a.anchor == b.anchor
        && mirrored(a.offset_m, axis)
            .iter()
            .zip(&b.offset_m)
            .all(|(x, y)| close(*x, *y))
}

impl Assembly {
    /// Whether the assembly is unchanged by reflecting `axis` (0: x, 1: y).
    pub(crate) fn mirror_symmetric(&self, axis: usize) -> bool {
        let flip = |r: &[[f64; 3]; 3]| {
            // P R P with P = diag(.., -1 at axis, ..)
            let mut q = *r;
            for (i, row) in q.iter_mut().enumerate() {
                for (j, v) in row.iter_mut().enumerate() {
                    if (i == axis) != (j == axis) {
                        *v = -*v;
                    }
                }
            }
            q
        };
        let frame = |e: usize| {
            self.frames[e].unwrap_or([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
        };
        let members = (0..self.members.len()).all(|e| {
            let m = &self.members[e];
            if !m.element.reflection_symmetric() {
                return false;
            }
            let want = flip(&frame(e));
            (0..self.members.len()).any(|k| {
                let o = &self.members[k];
                self.canonical_member(k) == self.canonical_member(e)
                    && same_point(&m.top, &o.top, axis)
                    && same_point(&m.bottom, &o.bottom, axis)
                    && frame(k)
                        .iter()
                        .flatten()
                        .zip(want.iter().flatten())
                        .all(|(a, b)| close(*a, *b))
            })
        });
        let even = if axis == 0 { EVEN_X } else { EVEN_Y };
        let sign = |i: usize| if even[i] { 1.0 } else { -1.0 };
        let springs = self.springs.iter().all(|s| {
            self.springs.iter().any(|o| {
                same_point(&s.from, &o.from, axis)
                    && same_point(&s.to, &o.to, axis)
                    && s.loss == o.loss
                    && (0..6).all(|i| {
                        (0..6).all(|j| {
                            let want = sign(i) * sign(j) * s.stiffness[i][j];
                            (o.stiffness[i][j] - want).abs()
                                <= 1e-12
                                    * (s.stiffness[i][i].abs() * s.stiffness[j][j].abs()).sqrt()
                        })
                    })
                    && (0..6).all(|i| close(o.preload[i], sign(i) * s.preload[i]))
            })
        });
        // the products of inertia that couple the axis to the other two
        let bodies = self.bodies.iter().all(|b| {
            let i = &b.inertia_kg_m2;
            let tol = 1e-12 * (i[0][0] + i[1][1] + i[2][2]);
            (0..3).all(|k| k == axis || (i[axis][k].abs() <= tol && i[k][axis].abs() <= tol))
        });
        members && springs && bodies
    }

    /// The subspace of the responses to the vectors `seeds` (over body
    /// coordinates): the parity classes of the model's mirror symmetries
    /// that the seeds touch (module documentation), or every coordinate.
    pub(crate) fn subspace(&self, seeds: &[&[f64]]) -> Subspace {
        let n = self.n_dof();
        let sym = [self.mirror_symmetric(0), self.mirror_symmetric(1)];
        let class = |i: usize| {
            let d = i % 6;
            (sym[0] && EVEN_X[d], sym[1] && EVEN_Y[d])
        };
        let mut touched: Vec<(bool, bool)> = Vec::new();
        for v in seeds {
            for (i, x) in v.iter().enumerate() {
                if *x != 0.0 && !touched.contains(&class(i)) {
                    touched.push(class(i));
                }
            }
        }
        let idx: Vec<usize> = (0..n).filter(|&i| touched.contains(&class(i))).collect();
        let mut motions: Vec<[bool; 4]> = self
            .members
            .iter()
            .enumerate()
            .map(|(e, m)| self.member_motions(e, [&m.top, &m.bottom], &idx))
            .collect();
        // members sharing one evaluation (same_as) evaluate what any needs
        for e in 0..motions.len() {
            let r = self.canonical_member(e);
            for k in 0..4 {
                motions[r][k] |= motions[e][k];
            }
        }
        for e in 0..motions.len() {
            motions[e] = motions[self.canonical_member(e)];
        }
        self.subspace_on(idx, motions)
    }

    /// Every coordinate and every motion (no reduction), for quantities
    /// taken on full body shapes (the modes' dilution).
    pub(crate) fn full_subspace(&self) -> Subspace {
        self.subspace_on(
            (0..self.n_dof()).collect(),
            vec![[true; 4]; self.members.len()],
        )
    }

    /// The subspace on coordinates `idx` with member motions `motions`: its
    /// rigid maps, geometric stiffness and mass.
    fn subspace_on(&self, idx: Vec<usize>, motions: Vec<[bool; 4]>) -> Subspace {
        let np = self.members.len() + self.springs.len();
        let maps = (0..np)
            .map(|p| {
                let mut map = Vec::new();
                for (k, end) in self.part_ends(p).iter().enumerate() {
                    let Anchor::Body(b) = end.anchor else {
                        continue;
                    };
                    let g = super::rigid_map(end.offset_m);
                    for (s, &i) in idx.iter().enumerate().filter(|x| *x.1 / 6 == b) {
                        for (u, row) in g.iter().enumerate() {
                            if row[i % 6] != 0.0 {
                                map.push((6 * k + u, s, row[i % 6]));
                            }
                        }
                    }
                }
                map
            })
            .collect();
        let (n, m) = (self.n_dof(), idx.len());
        let full_mass = self.mass_matrix();
        let mass = idx
            .iter()
            .flat_map(|&i| idx.iter().map(move |&j| (i, j)))
            .map(|(i, j)| full_mass[i * n + j])
            .collect();
        // the tension's geometric stiffness acts on each body's rotations
        let mut k_geo = vec![0.0; m * m];
        for (s, &i) in idx.iter().enumerate() {
            for (t, &j) in idx.iter().enumerate() {
                if i / 6 == j / 6 && i % 6 >= 3 && j % 6 >= 3 {
                    k_geo[s * m + t] = self
                        .k_geo
                        .get(i / 6)
                        .map_or(0.0, |k| k[i % 6 - 3][j % 6 - 3]);
                }
            }
        }
        Subspace {
            idx,
            motions,
            maps,
            k_geo,
            mass,
        }
    }

    /// The element-frame motions of member `e` that body coordinates `idx`
    /// move (through the attachment offsets and the member frame).
    fn member_motions(&self, e: usize, ends: [&Attachment; 2], idx: &[usize]) -> [bool; 4] {
        let mut on = [false; 4];
        let r = self.frames[e];
        for a in ends {
            let Anchor::Body(b) = a.anchor else { continue };
            let g = super::rigid_map(a.offset_m);
            // end DOFs (global) reached by the kept coordinates of body b
            let mut reached = [false; 6];
            for &j in idx.iter().filter(|&&j| j / 6 == b) {
                for (k, row) in g.iter().enumerate() {
                    if row[j % 6] != 0.0 {
                        reached[k] = true;
                    }
                }
            }
            // to element-frame DOFs: local l is global R[.][l]
            for (l, motion) in MOTION_OF_DOF.iter().enumerate() {
                let (block, axis) = (l / 3, l % 3);
                let hit = (0..3).any(|i| {
                    let w = match r {
                        None => f64::from(u8::from(i == axis)),
                        Some(r) => r[i][axis],
                    };
                    w != 0.0 && reached[3 * block + i]
                });
                on[*motion] |= hit;
            }
        }
        on
    }
}

#[cfg(test)]
mod tests {
    use crate::assembly::response::log_space;
    use crate::assembly::Assembly;
    use crate::constants::K_B;
    use crate::dynamics::LossSelect;
    use crate::linalg::Lu;
    use crate::model::assembly::{apply_overrides, load_model, AIGO_TOML};
    use num_complex::Complex64 as C;

    fn quad(elements: &str) -> Assembly {
        let text = apply_overrides(
            include_str!("../../../../examples/assembly/aligo-quad.toml"),
            &[("model.elements".into(), elements.into())],
        )
        .unwrap();
        load_model(&text).unwrap().assembly
    }

    /// The response by a full solve over all coordinates, with every
    /// motion of every member: c^T D^-1 v and the FDT noise of the
    /// readout at one temperature.
    fn full_solve(a: &Assembly, v: &[f64], c: &[f64], f: f64) -> (C, f64) {
        let w = 2.0 * std::f64::consts::PI * f;
        let d = a.dynamic_stiffness(w, LossSelect::ALL).unwrap();
        let lu = Lu::new(d.clone()).unwrap();
        let x = lu.solve(&v.iter().map(|x| C::new(*x, 0.0)).collect::<Vec<_>>());
        let tf = c.iter().zip(&x).map(|(c, x)| x * *c).sum();
        (tf, 4.0 * K_B * a.temperature_k / w * d.im_form(&x))
    }

    #[test]
    fn reduced_exact_responses_match_the_full_solve() {
        // exact elements: the direct path on the mirror-symmetric subspace
        // with masked members, against a full 6 N solve with everything
        for a in [load_model(AIGO_TOML).unwrap().assembly, quad("exact")] {
            let n = a.readout_vector().unwrap();
            let f = log_space(0.7, 3000.0, 150);
            let probe = a.parse_probe("readout").unwrap();
            let tm = a.readout.as_ref().unwrap().body;
            let drive = a.parse_drive(&format!("{}.L", a.bodies[tm].name)).unwrap();
            let tf = a.transfer(&drive, &probe, &f).unwrap();
            let noise = a.thermal_noise_total(&f).unwrap();
            for (k, &fk) in f.iter().enumerate() {
                let (tf_full, psd_full) = full_solve(&a, &n, &n, fk);
                assert!(
                    (tf[k] - tf_full).norm() <= 1e-9 * tf_full.norm(),
                    "{}: {fk} Hz",
                    a.name
                );
                let asd = psd_full.sqrt();
                assert!((noise[k] - asd).abs() <= 1e-9 * asd, "{}: {fk} Hz", a.name);
            }
        }
    }

    #[test]
    fn reduced_breakdown_matches_the_full_solve() {
        // by mechanism and by motion: 4 k_B T / w u^H Im(D_sel) u with u
        // from the full solve and D_sel the full matrix with only the
        // selected losses
        let sel = |f: &dyn Fn(&mut LossSelect)| {
            let mut s = LossSelect::ALL;
            f(&mut s);
            s
        };
        let mech = [
            sel(&|s| (s.surface, s.thermoelastic) = (false, false)),
            sel(&|s| (s.bulk, s.thermoelastic) = (false, false)),
            sel(&|s| (s.bulk, s.surface) = (false, false)),
        ];
        let motion = [
            sel(&|s| (s.stretch, s.torsion) = (false, false)),
            sel(&|s| (s.bending, s.torsion) = (false, false)),
            sel(&|s| (s.bending, s.stretch) = (false, false)),
        ];
        for a in [load_model(AIGO_TOML).unwrap().assembly, quad("exact")] {
            let n = a.readout_vector().unwrap();
            let f = log_space(0.7, 3000.0, 60);
            let spec = a.thermal_noise(&f).unwrap();
            for (k, &fk) in f.iter().enumerate() {
                let w = 2.0 * std::f64::consts::PI * fk;
                let d = a.dynamic_stiffness(w, LossSelect::ALL).unwrap();
                let u = Lu::new(d)
                    .unwrap()
                    .solve(&n.iter().map(|x| C::new(*x, 0.0)).collect::<Vec<_>>());
                let total = spec.total[k].powi(2);
                let traces = spec
                    .by_mechanism
                    .iter()
                    .zip(&mech)
                    .chain(spec.by_motion.iter().zip(&motion));
                for (trace, s) in traces {
                    let ds = a.dynamic_stiffness(w, *s).unwrap();
                    let want = 4.0 * K_B * a.temperature_k / w * ds.im_form(&u);
                    let got = trace.asd[k].powi(2);
                    assert!(
                        (got - want).abs() <= 1e-8 * want.abs() + 1e-12 * total,
                        "{} {} at {fk} Hz: {got:e} vs {want:e}",
                        a.name,
                        trace.name
                    );
                }
            }
        }
    }

    #[test]
    fn transfer_and_noise_together_equal_the_two_calls() {
        // lumped (first-order form), exact with symmetry, a drive that is
        // and one that is not the readout, and a ground drive (fallback)
        let f = log_space(0.7, 3000.0, 120);
        for a in [
            quad("massless"),
            quad("exact"),
            load_model(AIGO_TOML).unwrap().assembly,
        ] {
            let probe = a.parse_probe("readout").unwrap();
            let tm = &a.bodies[a.readout.as_ref().unwrap().body].name;
            for what in [
                format!("{tm}.L"),
                format!("{tm}.P"),
                format!("{tm}.V"),
                "ground.x".into(),
            ] {
                let d = a.parse_drive(&what).unwrap();
                let (tf, noise) = a.transfer_and_noise(&d, &probe, &f).unwrap();
                let tf1 = a.transfer(&d, &probe, &f).unwrap();
                let noise1 = a.thermal_noise_total(&f).unwrap();
                for k in 0..f.len() {
                    assert!(
                        (tf[k] - tf1[k]).norm() <= 1e-10 * tf1[k].norm().max(1e-30),
                        "{} {what}: {} vs {}",
                        a.name,
                        tf[k],
                        tf1[k]
                    );
                    assert!(
                        (noise[k] / noise1[k] - 1.0).abs() <= 1e-10,
                        "{} {what}",
                        a.name
                    );
                }
            }
        }
    }

    #[test]
    fn symmetric_models_are_found_symmetric_and_offsets_break_it() {
        let a = quad("exact");
        assert!(a.mirror_symmetric(0) && a.mirror_symmetric(1));
        let aigo = load_model(AIGO_TOML).unwrap().assembly;
        assert!(aigo.mirror_symmetric(0) && aigo.mirror_symmetric(1));
        // the readout's subspace: L and P of every body; the ribbons need
        // bending in x-z and stretch only
        let n = aigo.readout_vector().unwrap();
        let s = aigo.subspace(&[&n]);
        assert_eq!(s.idx, vec![0, 4]);
        assert!(s.motions.iter().all(|m| *m == [true, false, true, false]));
        // the two fibres on the +x side moved 1 mm further out at the test
        // mass: no x symmetry left, y symmetry kept; one of them alone
        // breaks both
        let mut b = quad("exact");
        let plus_x: Vec<usize> = (0..b.members.len())
            .filter(|&e| {
                b.members[e].name.starts_with("fibre") && b.members[e].bottom.offset_m[0] > 0.0
            })
            .collect();
        assert_eq!(plus_x.len(), 2);
        b.members[plus_x[0]].bottom.offset_m[0] += 1e-3;
        assert!(!b.mirror_symmetric(0) && !b.mirror_symmetric(1));
        b.members[plus_x[1]].bottom.offset_m[0] += 1e-3;
        assert!(!b.mirror_symmetric(0));
        assert!(b.mirror_symmetric(1));
        // then the readout needs L, P and Y of every body (x parity is gone)
        let n = b.readout_vector().unwrap();
        let names = b.dof_names();
        let s = b.subspace(&[&n]);
        let kept: Vec<&str> = s
            .idx
            .iter()
            .map(|&i| names[i].as_str())
            .filter(|d| d.starts_with("tm."))
            .collect();
        assert_eq!(kept, ["tm.L", "tm.V", "tm.P"]);
    }
}
