//! Pendulum-mode dilution of a multi-section element (thesis sec. 3.4.2,
//! eqs. 3.14-3.15): the static bending shape for given end slopes and the
//! split of its potential energy into elastic bending and tension.

use super::{ElementError, ElementProblem, Group};
use crate::dynamics::LossSelect;
use crate::element::chain::MAXB;
use crate::linalg::solve_dense;

/// Energies of the static pendulum bending shape, per unit chord angle^2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PendulumDilution {
    /// elastic bending energy (thesis eq. 3.15), J
    pub elastic: f64,
    /// tension energy 1/2 F_T int X'^2, J
    pub tension: f64,
    /// E_el / (E_el + E_tens)
    pub dilution: f64,
}

impl ElementProblem {
    /// The static shape X(z) of bending group `group` (BendX or BendY; the
    /// element must be aligned) solving E I X'''' - F_T X'' = 0 in each
    /// section (thesis eq. 3.14) with continuity at the interfaces, chord
    /// slope 1 (X(top) - X(bottom) = L) and end slopes `slope_top`,
    /// `slope_bottom` in the global frame (`None`: free, zero moment). A
    /// pendulum whose wire is clamped at the suspension point and at a mass
    /// that does not tilt has both slopes 0. Returns the energies.
    pub fn pendulum_dilution(
        &self,
        group: Group,
        slope_top: Option<f64>,
        slope_bottom: Option<f64>,
    ) -> Result<PendulumDilution, ElementError> {
        if !matches!(group, Group::BendX | Group::BendY) || !self.element.aligned() {
            return Err(ElementError::Invalid {
                element: self.element.name.clone(),
                field: "group".into(),
                value: f64::NAN,
                reason: "pendulum dilution needs an aligned element and a bending plane x or y"
                    .into(),
            });
        }
        let el = &self.element;
        let ns = el.sections.len();
        let pieces = vec![1usize; ns];
        let chain = self
            .chain::<f64>(group, 0.0, &pieces, LossSelect::NONE)
            .ok_or_else(|| ElementError::Numerical {
                element: el.name.clone(),
                reason: format!(
                    "static stiffness singular (from the element's values: {})",
                    el.describe_inputs(self.tension)
                ),
            })?;
        // dense static assembly, 2 DOFs (u, rotation DOF) per node
        let n = 2 * (ns + 1);
        let mut k = vec![0.0; n * n];
        for (e, m) in chain.members.iter().enumerate() {
            for r in 0..2 {
                for c in 0..2 {
                    k[(2 * e + r) * n + 2 * e + c] += m.tt[r][c];
                    k[(2 * e + 2 + r) * n + 2 * e + 2 + c] += m.bb[r][c];
                    k[(2 * e + r) * n + 2 * e + 2 + c] += m.tb[r][c];
                    k[(2 * e + 2 + c) * n + 2 * e + r] += m.tb[r][c];
                }
            }
        }
        // rotation DOF sign: BendX (ux, ry) with ry = ux'; BendY (uy, rx) with rx = -uy'
        let rs = if group == Group::BendX { 1.0 } else { -1.0 };
        let l = el.total_length();
        let mut fixed: Vec<(usize, f64)> = vec![(0, l), (n - 2, 0.0)];
        if let Some(s) = slope_top {
            fixed.push((1, rs * s));
        }
        if let Some(s) = slope_bottom {
            fixed.push((n - 1, rs * s));
        }
        let free: Vec<usize> = (0..n)
            .filter(|i| !fixed.iter().any(|f| f.0 == *i))
            .collect();
        let nf = free.len();
        let mut a = vec![0.0; nf * nf];
        let mut b = vec![0.0; nf];
        for (r, &i) in free.iter().enumerate() {
            for (c, &j) in free.iter().enumerate() {
                a[r * nf + c] = k[i * n + j];
            }
            for &(j, v) in &fixed {
                b[r] -= k[i * n + j] * v;
            }
        }
        if nf > 0 && !solve_dense(&mut a, nf, &mut b, 1) {
            return Err(ElementError::Numerical {
                element: el.name.clone(),
                reason: format!(
                    "static shape singular (from the element's values: {})",
                    el.describe_inputs(self.tension)
                ),
            });
        }
        let mut u = vec![0.0; n];
        for &(j, v) in &fixed {
            u[j] = v;
        }
        for (r, &i) in free.iter().enumerate() {
            u[i] = b[r];
        }
        let nodal: Vec<[f64; MAXB]> = (0..=ns)
            .map(|j| [u[2 * j], u[2 * j + 1], 0.0, 0.0])
            .collect();
        let (e_el, e_t) = match self.exact_energies(group, 0.0, &pieces, &nodal) {
            Some(x) => (x.e_el, x.e_t),
            None => {
                let qp = self.qpoints(group, 0.0, 0.0, &pieces, &nodal);
                let (mut e_el, mut e_t) = (0.0, 0.0);
                let slot = if group == Group::BendX { 0 } else { 1 };
                for q in &qp {
                    let p = el.props()[q.section];
                    let c = p.c;
                    let ii = match (group, c != 0.0) {
                        (Group::BendX, true) | (Group::BendY, false) => p.i_a,
                        _ => p.i_b,
                    };
                    e_el += 0.5 * q.weight * p.e * ii * q.curv[slot].powi(2);
                    e_t += 0.5 * q.weight * self.tension * q.slope[slot].powi(2);
                }
                (e_el, e_t)
            }
        };
        // per unit chord angle^2: the chord displacement was L
        let s2 = 1.0 / (l * l);
        Ok(PendulumDilution {
            elastic: e_el * s2,
            tension: e_t * s2,
            dilution: e_el / (e_el + e_t),
        })
    }
}
