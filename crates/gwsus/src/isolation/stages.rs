//! Physical lumped isolation stages: the closed forms behind each
//! restoring element of [`super::Restoring`].
//!
//! Every stage is one horizontal (or, for the LaCoste and Euler stages,
//! vertical) degree of freedom per node. The element between the node above
//! (`a`, ground side) and the node below (`b`, the stage mass) is a two-port
//! of dynamic stiffness `Z(w)`: the forces the element needs at its nodes
//! are `[f_a, f_b] = Z [x_a, x_b]`. A massless spring of complex stiffness
//! `k` has `Z = k [[1, -1], [-1, 1]]`; the inverted-pendulum leg adds its
//! own inertia.

use super::IsolationError;
use crate::constants::G_N;
use crate::control::filters::positive;
use crate::control::C64;
use std::f64::consts::PI;

/// A two-port element `[f_a, f_b] = [[zaa, zab], [zab, zbb]] [x_a, x_b]`
/// (reciprocal: the matrix is symmetric).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoPort {
    /// Stiffness seen at the upper node.
    pub zaa: C64,
    /// Coupling.
    pub zab: C64,
    /// Stiffness seen at the lower node.
    pub zbb: C64,
}

impl TwoPort {
    /// A massless spring of complex stiffness `k`.
    pub fn spring(k: C64) -> Self {
        TwoPort {
            zaa: k,
            zab: -k,
            zbb: k,
        }
    }

    /// Add a spring-like term `k` (loss, dashpot) between the two nodes.
    pub fn plus_spring(self, k: C64) -> Self {
        TwoPort {
            zaa: self.zaa + k,
            zab: self.zab - k,
            zbb: self.zbb + k,
        }
    }
}

fn non_negative(name: &str, v: f64) -> Result<f64, IsolationError> {
    if v >= 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(IsolationError::Parameter {
            name: name.into(),
            value: v,
            expected: "a non-negative finite value".into(),
        })
    }
}

/// Elastic (bending) stiffness of `count` round wires of diameter `d` and
/// Young's modulus `e`, each at tension `t`, clamped at both ends of a
/// pendulum of length `l`: `k_el = N sqrt(T E I) / (2 L^2)`, `I = pi d^4 /
/// 64` (thesis eqs. 2.13-2.14, after Cagnoli et al.). The pendulum loss is
/// the wire loss diluted by `k_el / k_grav` (thesis eq. 2.12).
pub fn wire_elastic_stiffness(
    count: usize,
    diameter_m: f64,
    youngs_pa: f64,
    tension_n: f64,
    length_m: f64,
) -> f64 {
    let i = PI * diameter_m.powi(4) / 64.0;
    count as f64 * (tension_n * youngs_pa * i).sqrt() / (2.0 * length_m * length_m)
}

/// Effective length of a symmetric Roberts linkage (Garoi, Winterflood,
/// Blair et al., Rev. Sci. Instrum. 74, 3487 (2003); thesis sec. 5.3): two
/// arms of length `l` hang from frame pivots `2a` apart and carry a bar whose
/// arm joints are `2b` apart; the load hangs from a point on the bar's
/// symmetry axis a distance `d` below the bar (negative: above). With
/// `h = sqrt(l^2 - (a - b)^2)` and `kappa = (a - b)/(h b)` (bar rotation per
/// unit sideways displacement), the load point moves on a curve of radius
///
/// `L_eff = (1 - d kappa)^2 / ((1 + a b kappa^2)/h + d kappa^2)`,
///
/// derived from the exact constraint equations to second order in the
/// displacement (the bar centre satisfies `X^2 + Z^2 = l^2 - a^2 - b^2 +
/// 2 a b cos(phi)` and `X (a - b cos phi) = Z b sin phi`). The linkage is
/// massless; the load's potential `M g z(x)` gives `w0^2 = g / L_eff`. A
/// parallelogram (`a = b`) is a pendulum of length `l`; a non-positive
/// denominator means the load point sits at or above the curve's centre
/// (no stable equilibrium).
pub fn roberts_effective_length(
    arm_m: f64,
    top_sep_m: f64,
    bottom_sep_m: f64,
    drop_m: f64,
) -> Result<f64, IsolationError> {
    let l = positive("roberts_linkage arm_length", arm_m)?;
    let a = positive("roberts_linkage top_separation", top_sep_m)? / 2.0;
    let b = positive("roberts_linkage bottom_separation", bottom_sep_m)? / 2.0;
    if !drop_m.is_finite() {
        return Err(IsolationError::Parameter {
            name: "roberts_linkage drop".into(),
            value: drop_m,
            expected: "a finite length".into(),
        });
    }
    let h2 = l * l - (a - b) * (a - b);
    if !(h2 > 0.0) {
        return Err(IsolationError::Parameter {
            name: "roberts_linkage arm_length".into(),
            value: l,
            expected: format!(
                "longer than half the difference of the separations ({} m)",
                (a - b).abs()
            ),
        });
    }
    let h = h2.sqrt();
    let kappa = (a - b) / (h * b);
    let curvature = (1.0 + a * b * kappa * kappa) / h + drop_m * kappa * kappa;
    let leff = (1.0 - drop_m * kappa).powi(2) / curvature;
    if !(leff > 0.0 && leff.is_finite()) {
        return Err(IsolationError::Parameter {
            name: "roberts_linkage geometry".into(),
            value: leff,
            expected: "a load point below the centre of curvature of its path (positive effective length); reduce `drop` above the bar".into(),
        });
    }
    Ok(leff)
}

/// A LaCoste stage (LaCoste, Physics 5, 178 (1934); Winterflood, PhD
/// thesis UWA 2001, thesis ref. [101]): a boom of length `R` pivoted at one
/// end carries the load at its tip; a spring of natural length `l0` runs from
/// a point `r_s` along the boom to an anchor a height `H` above the pivot.
/// The spring constant is tuned to hold the load with the boom horizontal:
/// `k_s = M g R s0 / (H r_s (s0 - l0))`, `s0 = sqrt(H^2 + r_s^2)`. With the
/// potential `U = k_s (s - l0)^2 / 2 + M g R sin(theta)` and `s^2 = H^2 +
/// r_s^2 - 2 H r_s sin(theta)`, the vertical stiffness at the tip (`z = R
/// theta`) is `k = k_s l0 H^2 r_s^2 / (s0^3 R^2)`, i.e.
/// `w0^2 = g l0 H r_s / (R s0^2 (s0 - l0))`: zero for a zero-length spring
/// (`l0 = 0`). A spring loss angle `phi` dissipates on the whole spring
/// extension, `Im k = phi k_s H^2 r_s^2 / (s0^2 R^2)`: the stage's loss
/// angle is `phi s0 / l0`, amplified as the stage approaches zero length.
///
/// Returns `(Re k, Im k)` for load `M`.
pub fn lacoste_stiffness(
    load_kg: f64,
    boom_m: f64,
    attach_m: f64,
    anchor_m: f64,
    natural_length_m: f64,
    loss_angle: f64,
) -> Result<(f64, f64), IsolationError> {
    let r = positive("lacoste boom_length", boom_m)?;
    let rs = positive("lacoste spring_attach", attach_m)?;
    let hh = positive("lacoste spring_anchor_height", anchor_m)?;
    let l0 = positive("lacoste spring_natural_length (a zero-length spring has no finite period; give its small residual length)", natural_length_m)?;
    let phi = non_negative("lacoste spring_loss_angle", loss_angle)?;
    let s0 = (hh * hh + rs * rs).sqrt();
    if !(s0 > l0) {
        return Err(IsolationError::Parameter {
            name: "lacoste spring_natural_length".into(),
            value: l0,
            expected: format!("shorter than the stretched spring ({s0} m)"),
        });
    }
    let ks = load_kg * G_N * r * s0 / (hh * rs * (s0 - l0));
    let geo = hh * hh * rs * rs / (r * r);
    Ok((ks * l0 * geo / s0.powi(3), phi * ks * geo / (s0 * s0)))
}

/// Complete elliptic integrals `K(m)`, `E(m)` by the arithmetic-geometric
/// mean (Abramowitz & Stegun 17.6), parameter `m = k^2 < 1`.
pub fn ellip_ke(m: f64) -> (f64, f64) {
    let (mut a, mut b) = (1.0f64, (1.0 - m).sqrt());
    let mut sum = m / 2.0; // sum 2^(n-1) c_n^2 with c_0^2 = m
    let mut pow = 0.5;
    for _ in 0..60 {
        let c = (a - b) / 2.0;
        let an = (a + b) / 2.0;
        let bn = (a * b).sqrt();
        pow *= 2.0;
        sum += pow * c * c;
        a = an;
        b = bn;
        if c.abs() < 1e-17 * a {
            break;
        }
    }
    let k = PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

/// How the ends of an Euler column are held.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ColumnEnds {
    /// Clamped at both ends: `P_c = 4 pi^2 E I / L^2`.
    #[default]
    Clamped,
    /// Pinned at both ends: `P_c = pi^2 E I / L^2`.
    Pinned,
}

/// Axial stiffness of one buckled (Euler) column under load `p` (Winterflood,
/// Barber & Blair, Class. Quantum Grav. 19, 1639 (2002)): the exact elastica,
/// with `m = sin^2(alpha/2)` (alpha the inflection slope),
/// `P = P_c (2 K(m)/pi)^2` and shortening `Delta = L (2 - 2 E(m)/K(m))`
/// (the same for clamped and pinned ends, whose `P_c` differ), so
/// `k = dP/dDelta`. Just above buckling `k -> P_c / (2 L)`: a column loaded
/// at `P_c` bounces like a pendulum of length `2 L`. In series with the
/// axial compliance `L / (E A)`. Below `P_c` the column is straight and
/// `k = E A / L`.
pub fn euler_column_stiffness(
    p_n: f64,
    length_m: f64,
    youngs_pa: f64,
    inertia_m4: f64,
    area_m2: f64,
    ends: ColumnEnds,
) -> f64 {
    let pc = match ends {
        ColumnEnds::Clamped => 4.0,
        ColumnEnds::Pinned => 1.0,
    } * PI
        * PI
        * youngs_pa
        * inertia_m4
        / (length_m * length_m);
    let axial = youngs_pa * area_m2 / length_m;
    if p_n <= pc {
        return axial;
    }
    // Solve P(m) = p by bisection (P increases from P_c at m = 0 to infinity).
    let pm = |m: f64| {
        let (k, _) = ellip_ke(m);
        pc * (2.0 * k / PI).powi(2)
    };
    let (mut lo, mut hi) = (0.0f64, 1.0 - 1e-15);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if pm(mid) < p_n {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-16 {
            break;
        }
    }
    let m = 0.5 * (lo + hi);
    let kb = if m < 1e-7 {
        // Series: P/P_c = 1 + m/2 + ..., Delta/L = m + ...: dP/dDelta -> P_c/(2L).
        pc / (2.0 * length_m)
    } else {
        let (k, e) = ellip_ke(m);
        let dk = (e - (1.0 - m) * k) / (2.0 * m * (1.0 - m));
        let de = (e - k) / (2.0 * m);
        let dp = pc * 8.0 * k * dk / (PI * PI);
        let dd = -2.0 * length_m * (de * k - e * dk) / (k * k);
        dp / dd
    };
    1.0 / (1.0 / kb + 1.0 / axial)
}

/// Static stiffness and leg inertia of an inverted pendulum (Saulson,
/// Stebbins et al., Rev. Sci. Instrum. 66, 4491 (1995); Losurdo et al.,
/// Rev. Sci. Instrum. 70, 2507 (1999)): a leg of length `L`, mass `m`, first
/// moment `S = m h_c` and moment of inertia `J` about its flexure, carrying
/// load `M` at the top. With `theta = (x - x0)/L`, the Lagrangian gives
///
/// `(M + J/L^2) x'' + (S/L - J/L^2) x0'' + K (x - x0) = 0`,
/// `K = k_flex - (M + S/L) g / L`,
///
/// so `x/x0 = (K + w^2 (S/L - J/L^2)) / (K - w^2 (M + J/L^2))`: resonance
/// `w0^2 = K / (M + J/L^2)` and a high-frequency plateau
/// `|x/x0| -> (S/L - J/L^2)/(M + J/L^2)`, zero when the leg's centre of
/// percussion `J/S` is at the top (`J = S L`). Uniform leg: `S = m L/2`,
/// `J = m L^2/3`, plateau `(m/6)/(M + m/3)`.
///
/// Returns the two-port for net complex flexure stiffness `k_flex_c`.
pub fn inverted_pendulum_port(
    k_flex_c: C64,
    load_kg: f64,
    length_m: f64,
    leg_mass_kg: f64,
    leg_first_moment: f64,
    leg_inertia: f64,
    omega: f64,
) -> TwoPort {
    let l = length_m;
    let k = k_flex_c - (load_kg + leg_first_moment / l) * G_N / l;
    let w2 = omega * omega;
    let (sl, jl) = (leg_first_moment / l, leg_inertia / (l * l));
    TwoPort {
        zaa: k - w2 * (leg_mass_kg - 2.0 * sl + jl),
        zab: -k - w2 * (sl - jl),
        zbb: k - w2 * jl,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elliptic_integrals_against_tabulated_values() {
        // A&S table 17.1 / DLMF: K(0.5) = 1.854074677301372, E(0.5) = 1.350643881047675.
        let (k, e) = ellip_ke(0.5);
        assert!((k - 1.854_074_677_301_372).abs() < 1e-14, "{k}");
        assert!((e - 1.350_643_881_047_675).abs() < 1e-14, "{e}");
        let (k0, e0) = ellip_ke(0.0);
        assert!((k0 - PI / 2.0).abs() < 1e-15 && (e0 - PI / 2.0).abs() < 1e-15);
    }

    /// Exact load-point path of the Roberts linkage, parametrised by the
    /// bar angle phi (the constraint equations solved without expansion).
    fn roberts_point(l: f64, a: f64, b: f64, d: f64, phi: f64) -> (f64, f64) {
        let c = a - b * phi.cos();
        let r2 = l * l - a * a - b * b + 2.0 * a * b * phi.cos();
        let t = b * phi.sin() / c;
        let z = -(r2 / (1.0 + t * t)).sqrt();
        let x = z * t;
        (x + d * phi.sin(), z - d * phi.cos())
    }

    #[test]
    fn roberts_effective_length_is_the_curvature_radius_of_the_exact_path() {
        for &(l, a, b, d) in &[
            (0.5, 0.3, 0.1, 0.0),
            (0.5, 0.3, 0.1, -0.17),
            (0.4, 0.1, 0.25, 0.05),
            (0.5, 0.3, 0.1, 0.1),
        ] {
            let leff = roberts_effective_length(l, 2.0 * a, 2.0 * b, d).unwrap();
            // radius of curvature (x'^3 / z'') at phi = 0 from central
            // differences of the exact path (z' = 0 by symmetry)
            let hstep = 1e-4;
            let (xp, zp) = roberts_point(l, a, b, d, hstep);
            let (xm, zm) = roberts_point(l, a, b, d, -hstep);
            let (_, z0) = roberts_point(l, a, b, d, 0.0);
            let dx = (xp - xm) / (2.0 * hstep);
            let ddz = (zp - 2.0 * z0 + zm) / (hstep * hstep);
            let radius = dx * dx / ddz;
            assert!(
                (radius - leff).abs() < 1e-5 * leff,
                "{l} {a} {b} {d}: {radius} vs {leff}"
            );
        }
        // Parallelogram: a pendulum of the arm length.
        let p = roberts_effective_length(0.5, 0.4, 0.4, 0.0).unwrap();
        assert!((p - 0.5).abs() < 1e-15);
        // The load point above the centre of curvature (d below the flat
        // point -(1 + a b kappa^2)/(h kappa^2) = -0.180 m): no equilibrium.
        assert!(roberts_effective_length(0.5, 0.6, 0.2, -0.25).is_err());
        assert!(roberts_effective_length(0.1, 0.6, 0.2, 0.0).is_err());
    }

    #[test]
    fn lacoste_frequency_closed_form_and_zero_length_limit() {
        // Numerical second derivative of the potential U(theta) against the
        // closed form (independent of the algebra of lacoste_stiffness).
        let (m, r, rs, hh, l0) = (60.0, 0.5, 0.3, 0.4, 0.01);
        let (k, _) = lacoste_stiffness(m, r, rs, hh, l0, 0.0).unwrap();
        let s0 = f64::sqrt(hh * hh + rs * rs);
        let ks = m * G_N * r * s0 / (hh * rs * (s0 - l0));
        let u = |th: f64| {
            let s = (hh * hh + rs * rs - 2.0 * hh * rs * f64::sin(th)).sqrt();
            0.5 * ks * (s - l0).powi(2) + m * G_N * r * th.sin()
        };
        let h = 1e-4;
        let upp = (u(h) - 2.0 * u(0.0) + u(-h)) / (h * h);
        let du = (u(h) - u(-h)) / (2.0 * h);
        assert!(du.abs() < 1e-6 * ks, "not balanced: {du}");
        assert!(
            (upp / (r * r) - k).abs() < 1e-4 * k,
            "{} vs {k}",
            upp / (r * r)
        );
        let w2 = G_N * l0 * hh * rs / (r * s0 * s0 * (s0 - l0));
        assert!((k / m - w2).abs() < 1e-12 * w2);
        // Loss amplified by s0/l0.
        let (kr, ki) = lacoste_stiffness(m, r, rs, hh, l0, 1e-4).unwrap();
        assert!((ki / kr - 1e-4 * s0 / l0).abs() < 1e-12);
        assert!(lacoste_stiffness(m, r, rs, hh, 0.0, 0.0).is_err());
    }

    #[test]
    fn euler_column_near_critical_is_a_pendulum_of_twice_its_length() {
        // Steel strip 0.2 m x 10 mm x 0.5 mm, clamped.
        let (l, e, w, t): (f64, f64, f64, f64) = (0.2, 200e9, 10e-3, 0.5e-3);
        let i = w * t.powi(3) / 12.0;
        let a = w * t;
        let pc = 4.0 * PI * PI * e * i / (l * l);
        // Bending part only (subtract the series axial compliance).
        let kb = |p: f64| {
            let k = euler_column_stiffness(p, l, e, i, a, ColumnEnds::Clamped);
            1.0 / (1.0 / k - l / (e * a))
        };
        for &x in &[1e-5, 1e-3] {
            let k = kb(pc * (1.0 + x));
            let want = pc / (2.0 * l);
            // first-order post-buckling: relative deviation O(x)
            assert!(
                (k - want).abs() < 4.0 * x * want + 1e-9 * want,
                "{x}: {k} vs {want}"
            );
        }
        // Second order: P/P_c = 1 + m/2 + 11 m^2/32, Delta/L = m + m^2/8,
        // so k = P_c/(2L) (1 + 9 m/8) = P_c/(2L) (1 + 9 x/4 + O(x^2)) with
        // x = P/P_c - 1: the column stiffens slowly with load.
        let x = 1e-3;
        let ratio = kb(pc * (1.0 + x)) / (pc / (2.0 * l));
        assert!((ratio - 1.0 - 2.25 * x).abs() < 10.0 * x * x, "{ratio}");
        assert!(kb(1.5 * pc) > kb(1.1 * pc));
        // A finite difference of the elastica P(Delta) at 30 % overload,
        // from the closed forms P(m), Delta(m) directly.
        let pm = |m: f64| {
            let (k, e) = ellip_ke(m);
            (pc * (2.0 * k / PI).powi(2), l * (2.0 - 2.0 * e / k))
        };
        let target = 1.3 * pc;
        let (mut lo, mut hi) = (0.0, 0.99);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if pm(mid).0 < target {
                lo = mid
            } else {
                hi = mid
            }
        }
        let m = 0.5 * (lo + hi);
        let dm_ = 1e-6;
        let (p1, d1) = pm(m + dm_);
        let (p0, d0) = pm(m - dm_);
        let fd = (p1 - p0) / (d1 - d0);
        assert!(
            (kb(target) - fd).abs() < 1e-5 * fd,
            "{} vs {fd}",
            kb(target)
        );
        // Unbuckled: axial stiffness.
        let k = euler_column_stiffness(0.5 * pc, l, e, i, a, ColumnEnds::Clamped);
        assert!((k - e * a / l).abs() < 1e-9 * k);
    }
}
