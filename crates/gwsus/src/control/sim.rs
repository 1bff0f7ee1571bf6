//! Time-domain simulation of linear state-space systems by exact
//! (zero-order-hold) discretisation, and the initial mirror stop of thesis
//! sec. 5.4.1 (fig. 5.19).
//!
//! For `dx/dt = A x + B u` with `u` constant over a step `dt`,
//! `x(t + dt) = Phi x(t) + Gamma u` with `Phi = exp(A dt)` and
//! `Gamma = int_0^dt exp(A s) ds B`. Both come from one matrix exponential
//! of the augmented matrix `[[A, B], [0, 0]] dt` (Van Loan 1978), computed by
//! [`Matrix::expm`] (scaling and squaring, [13/13] Pade). The propagation is
//! exact for piecewise-constant inputs: no integration error accumulates.

use super::linalg::Matrix;
use super::{ControlError, StateSpace, C64};

/// A zero-order-hold discretisation.
#[derive(Clone, Debug)]
pub struct Discretised {
    /// State transition `exp(A dt)`.
    pub phi: Matrix,
    /// Input matrix `int_0^dt exp(A s) ds B`.
    pub gamma: Matrix,
    /// Step, s.
    pub dt: f64,
}

/// Exact ZOH discretisation of `(A, B)` with step `dt_s`.
pub fn discretise(a: &Matrix, b: &Matrix, dt_s: f64) -> Result<Discretised, ControlError> {
    if !(dt_s > 0.0 && dt_s.is_finite()) {
        return Err(ControlError::Parameter {
            name: "dt".into(),
            value: dt_s,
            expected: "a positive time step".into(),
        });
    }
    let (n, m) = (a.rows, b.cols);
    if a.cols != n || b.rows != n {
        return Err(ControlError::Data {
            what: format!(
                "A is {}x{}, B is {}x{}: A must be square and B have as many rows",
                a.rows, a.cols, b.rows, b.cols
            ),
        });
    }
    let mut aug = Matrix::zeros(n + m, n + m);
    for i in 0..n {
        for j in 0..n {
            aug[(i, j)] = a[(i, j)] * dt_s;
        }
        for j in 0..m {
            aug[(i, n + j)] = b[(i, j)] * dt_s;
        }
    }
    let e = aug.expm();
    let mut phi = Matrix::zeros(n, n);
    let mut gamma = Matrix::zeros(n, m);
    for i in 0..n {
        for j in 0..n {
            phi[(i, j)] = e[(i, j)];
        }
        for j in 0..m {
            gamma[(i, j)] = e[(i, n + j)];
        }
    }
    Ok(Discretised {
        phi,
        gamma,
        dt: dt_s,
    })
}

impl Discretised {
    /// One step from state `x` with input `u`.
    ///
    /// Row i is `sum_j Phi_ij x_j + sum_j Gamma_ij u_j`, each sum taken term
    /// by term in order from -0.0 (as `Iterator::sum`); four rows advance
    /// together so their chains of additions overlap, which leaves every
    /// row's rounding as it is.
    pub fn step(&self, x: &[f64], u: &[f64]) -> Vec<f64> {
        let n = self.phi.rows;
        if n == 0 {
            return Vec::new();
        }
        let x = &x[..n];
        let input = |i: usize| -> f64 {
            (0..self.gamma.cols)
                .map(|j| self.gamma[(i, j)] * u[j])
                .sum::<f64>()
        };
        let mut out = vec![0.0; n];
        let blocks = self.phi.data.chunks_exact(4 * n);
        let rest = blocks.remainder();
        for (b, rows) in blocks.enumerate() {
            let (r0, r) = rows.split_at(n);
            let (r1, r) = r.split_at(n);
            let (r2, r3) = r.split_at(n);
            let mut s = [-0.0_f64; 4];
            for j in 0..n {
                let xj = x[j];
                s[0] += r0[j] * xj;
                s[1] += r1[j] * xj;
                s[2] += r2[j] * xj;
                s[3] += r3[j] * xj;
            }
            for (k, sk) in s.into_iter().enumerate() {
                let i = 4 * b + k;
                out[i] = sk + input(i);
            }
        }
        let done = n - rest.len() / n;
        for (k, row) in rest.chunks_exact(n).enumerate() {
            let i = done + k;
            out[i] = row.iter().zip(x).map(|(p, xj)| p * xj).sum::<f64>() + input(i);
        }
        out
    }
}

/// How the stopping force is commanded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ForceLaw {
    /// A constant force command opposing the velocity, held until the
    /// velocity reaches zero (the actuator lag shapes the actual force).
    Bang {
        /// Commanded force magnitude, N.
        force_n: f64,
    },
    /// Linear velocity feedback `F_cmd = -gain v` through the actuator lag.
    VelocityFeedback {
        /// Feedback gain, N s/m.
        gain_n_s_per_m: f64,
    },
}

/// The initial mirror stop of thesis sec. 5.4.1: a free mirror of mass `m`
/// with velocity `v0`, a force `F` that follows the command through a
/// first-order actuator lag `tau dF/dt = F_cmd - F`, `F(0) = 0` (eq. 5.5 with
/// the lag of the electrostatic actuator).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MirrorStop {
    /// Mirror mass, kg (thesis: 4.2 kg).
    pub mass_kg: f64,
    /// Initial velocity, m/s (thesis: 2e-7 m/s).
    pub v0_m_s: f64,
    /// Actuator time constant, s (thesis: 0.27 ms to 0.3 ms).
    pub tau_s: f64,
    /// Force law.
    pub law: ForceLaw,
}

/// A simulated stop.
#[derive(Clone, Debug)]
pub struct StopTrajectory {
    /// Time, s.
    pub t_s: Vec<f64>,
    /// Displacement, m.
    pub x_m: Vec<f64>,
    /// Velocity, m/s.
    pub v_m_s: Vec<f64>,
    /// Actuation force, N.
    pub force_n: Vec<f64>,
    /// Time at which the velocity first reaches zero (None if it does not
    /// within the simulated time), s.
    pub stop_time_s: Option<f64>,
    /// Distance travelled until the stop (or the end), m.
    pub travel_m: f64,
    /// Largest |force|, N (refined between samples).
    pub peak_force_n: f64,
    /// When the force peaks, s.
    pub peak_force_time_s: f64,
}

impl MirrorStop {
    /// The state scales `[L, V, F_s]` = `[|v0| tau, |v0|, m |v0| / tau]`:
    /// in the scaled state `[x/L, v/V, F/F_s]` every entry of `A` is of
    /// order `1/tau` (times `gain tau / m`), so the matrix exponential keeps
    /// its digits (in SI units the entries span 1 to `gain/tau` ~ 1e7).
    fn scales(&self) -> [f64; 3] {
        let v = self.v0_m_s.abs();
        [v * self.tau_s, v, self.mass_kg * v / self.tau_s]
    }

    /// `(A, B)` of the scaled state `[x/L, v/V, F/F_s]` with input
    /// `F_cmd / F_s` ([`MirrorStop::scales`]).
    fn matrices(&self) -> (Matrix, Matrix) {
        let (m, tau) = (self.mass_kg, self.tau_s);
        let r = 1.0 / tau;
        let mut a = Matrix {
            rows: 3,
            cols: 3,
            data: vec![0.0, r, 0.0, 0.0, 0.0, r, 0.0, 0.0, -r],
        };
        if let ForceLaw::VelocityFeedback { gain_n_s_per_m } = self.law {
            // tau F' = -g v - F: F_s tau F~' = -g V v~ - F_s F~
            a[(2, 1)] = -gain_n_s_per_m * tau / m * r;
        }
        let b = Matrix {
            rows: 3,
            cols: 1,
            data: vec![0.0, 0.0, r],
        };
        (a, b)
    }

    /// The poles of the stop's linear system (state `[x, v, F]`), rad/s:
    /// for the velocity law the roots of `m tau s^2 + m s + gain = 0` with
    /// the pole of the free position at 0; for the bang law 0, 0 and
    /// `-1/tau`.
    pub fn poles(&self) -> Result<Vec<C64>, ControlError> {
        self.matrices().0.eigenvalues()
    }

    /// Simulate with step `dt_s` up to `t_end_s` (thesis sec. 5.4.1, eq.
    /// 5.5 with the actuator lag). The stop instant (the first zero of the
    /// velocity) is found to 1e-12 relative by bisection with exact
    /// sub-steps; under the bang law the command is released exactly there
    /// (the rest of that step is propagated with no command), so every
    /// sample is exact for the law "command held until v = 0". The peak
    /// force is refined between samples (golden section on exact
    /// sub-steps). At most [`MAX_STEPS`] steps.
    pub fn simulate(&self, dt_s: f64, t_end_s: f64) -> Result<StopTrajectory, ControlError> {
        for (name, v) in [
            ("mass_kg", self.mass_kg),
            ("tau_s", self.tau_s),
            ("t_end_s", t_end_s),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(ControlError::Parameter {
                    name: name.into(),
                    value: v,
                    expected: "a positive finite value".into(),
                });
            }
        }
        if !(self.v0_m_s.is_finite() && self.v0_m_s != 0.0) {
            return Err(ControlError::Parameter {
                name: "v0_m_s".into(),
                value: self.v0_m_s,
                expected: "a non-zero finite initial velocity (nothing to stop at 0)".into(),
            });
        }
        match self.law {
            ForceLaw::Bang { force_n: g } | ForceLaw::VelocityFeedback { gain_n_s_per_m: g }
                if !(g > 0.0 && g.is_finite()) =>
            {
                let name = match self.law {
                    ForceLaw::Bang { .. } => "force_n",
                    ForceLaw::VelocityFeedback { .. } => "gain_n_s_per_m",
                };
                return Err(ControlError::Parameter {
                    name: name.into(),
                    value: g,
                    expected: "a positive finite value".into(),
                });
            }
            _ => {}
        }
        let steps = step_count(dt_s, t_end_s)?;
        let (a, b) = self.matrices();
        let d = discretise(&a, &b, dt_s)?;
        let sign = self.v0_m_s.signum();
        let bang = matches!(self.law, ForceLaw::Bang { .. });
        let sc = self.scales();
        let u_on = match self.law {
            ForceLaw::Bang { force_n } => -sign * force_n / sc[2],
            ForceLaw::VelocityFeedback { .. } => 0.0,
        };
        let mut x = vec![0.0, self.v0_m_s / sc[1], 0.0];
        let mut out = StopTrajectory {
            t_s: Vec::with_capacity(steps + 1),
            x_m: Vec::with_capacity(steps + 1),
            v_m_s: Vec::with_capacity(steps + 1),
            force_n: Vec::with_capacity(steps + 1),
            stop_time_s: None,
            travel_m: 0.0,
            peak_force_n: 0.0,
            peak_force_time_s: 0.0,
        };
        let push = |out: &mut StopTrajectory, t: f64, x: &[f64]| {
            out.t_s.push(t);
            out.x_m.push(x[0] * sc[0]);
            out.v_m_s.push(x[1] * sc[1]);
            out.force_n.push(x[2] * sc[2]);
        };
        push(&mut out, 0.0, &x);
        let mut stopped = false;
        let mut stop_state: Option<Vec<f64>> = None;
        for k in 0..steps {
            let u = if bang && !stopped { u_on } else { 0.0 };
            let mut next = d.step(&x, &[u]);
            if !stopped && next[1] * sign <= 0.0 {
                // Refine the zero of v inside this step with exact sub-steps.
                let (mut lo, mut hi) = (0.0, dt_s);
                for _ in 0..80 {
                    let mid = 0.5 * (lo + hi);
                    let dm = discretise(&a, &b, mid)?;
                    if dm.step(&x, &[u])[1] * sign > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                let h = 0.5 * (lo + hi);
                let ts = k as f64 * dt_s + h;
                let xs = discretise(&a, &b, h)?.step(&x, &[u]);
                out.stop_time_s = Some(ts);
                out.travel_m = xs[0] * sc[0];
                stopped = true;
                if bang {
                    // the command is released at the stop instant
                    next = discretise(&a, &b, dt_s - h)?.step(&xs, &[0.0]);
                }
                stop_state = Some(xs);
            }
            x = next;
            push(&mut out, (k + 1) as f64 * dt_s, &x);
        }
        if out.stop_time_s.is_none() {
            out.travel_m = *out.x_m.last().expect("non-empty");
        }
        // Peak |F|: the largest sample, refined on the two steps around it
        // (the force is smooth there); the stop instant is a candidate (the
        // bang law's force peaks exactly where the command is released).
        let (kmax, fmax) = out
            .force_n
            .iter()
            .enumerate()
            .map(|(k, f)| (k, f.abs()))
            .fold((0, 0.0), |acc, kf| if kf.1 > acc.1 { kf } else { acc });
        out.peak_force_n = fmax;
        out.peak_force_time_s = out.t_s[kmax];
        if let (Some(ts), Some(xs)) = (out.stop_time_s, &stop_state) {
            if xs[2].abs() * sc[2] >= out.peak_force_n {
                out.peak_force_n = xs[2].abs() * sc[2];
                out.peak_force_time_s = ts;
            }
        }
        // Under the bang law |F| rises monotonically while the command is
        // on and decays after: its peak is the stop instant (or the last
        // sample). Under velocity feedback the force is smooth: refine.
        let interior = kmax > 0 && kmax + 1 < out.t_s.len();
        if interior && !bang {
            let x0 = [
                out.x_m[kmax - 1] / sc[0],
                out.v_m_s[kmax - 1] / sc[1],
                out.force_n[kmax - 1] / sc[2],
            ];
            let f_at = |h: f64| -> Result<f64, ControlError> {
                Ok(discretise(&a, &b, h)?.step(&x0, &[0.0])[2].abs() * sc[2])
            };
            let (h, f) = golden_max(&f_at, 0.0, 2.0 * dt_s)?;
            if f > out.peak_force_n {
                out.peak_force_n = f;
                out.peak_force_time_s = out.t_s[kmax - 1] + h;
            }
        }
        Ok(out)
    }
}

/// The largest number of steps of one simulation (the mirror stop of
/// thesis sec. 5.4.1 or a ch. 5 loop response): 1e7 (a longer run is a
/// typing error in `dt` or `t_end`, and its series would not fit in memory
/// as output).
pub const MAX_STEPS: f64 = 1e7;

/// The number of steps `ceil(t_end / dt)` of a simulation (thesis sec.
/// 5.4.1), checked: `dt` and `t_end`
/// positive and finite, at most [`MAX_STEPS`] steps.
pub fn step_count(dt_s: f64, t_end_s: f64) -> Result<usize, ControlError> {
    if !(dt_s > 0.0 && dt_s.is_finite()) {
        return Err(ControlError::Parameter {
            name: "dt".into(),
            value: dt_s,
            expected: "a positive time step".into(),
        });
    }
    if !(t_end_s > 0.0 && t_end_s.is_finite()) {
        return Err(ControlError::Parameter {
            name: "t_end".into(),
            value: t_end_s,
            expected: "a positive end time".into(),
        });
    }
    let ratio = t_end_s / dt_s;
    let n = (ratio * (1.0 - 1e-12)).ceil();
    if n > MAX_STEPS {
        return Err(ControlError::Parameter {
            name: "t_end".into(),
            value: t_end_s,
            expected: format!(
                "at most {MAX_STEPS:e} steps of dt = {dt_s:e} s (t_end / dt = {ratio:.3e}): give a larger dt or a shorter t_end"
            ),
        });
    }
    Ok(n.max(1.0) as usize)
}

/// Golden-section search for the maximum of `f` on `[lo, hi]` (unimodal
/// there), to 1e-13 of the bracket: `(argmax, max)`.
fn golden_max(
    f: &dyn Fn(f64) -> Result<f64, ControlError>,
    lo: f64,
    hi: f64,
) -> Result<(f64, f64), ControlError> {
    crate::numerics::golden_section_max(&mut |x| f(x), lo, hi, 1e-13 * (hi - lo))
}

/// Which input response of a linear system is simulated (the closed loops
/// of thesis ch. 5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum ResponseKind {
    /// Unit impulse `u = delta(t)`: the state starts at `B` with no input,
    /// `y(t) = C exp(A t) B` for `t > 0` (the feedthrough's `D delta(t)` is
    /// reported apart, not in the series).
    Impulse,
    /// Unit step `u = 1` for `t >= 0` from rest: `y(0) = D`.
    Step,
}

/// Where the poles of a simulated system lie (thesis ch. 5: the
/// closed-loop poles decide stability).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum PoleVerdict {
    /// Every pole in the open left half-plane.
    Stable,
    /// No pole in the right half-plane, some on the imaginary axis (within
    /// 1e-10 of their magnitude): no final value.
    Marginal,
    /// A pole in the right half-plane: the response grows.
    Unstable,
}

/// A simulated impulse or step response with its summary (thesis ch. 5:
/// the closed-loop responses of the loops of secs. 5.3-5.4 in time).
#[derive(Clone, Debug)]
pub struct TimeResponse {
    /// Impulse or step.
    pub kind: ResponseKind,
    /// Time, s (uniform, `dt_s` apart, from 0).
    pub t_s: Vec<f64>,
    /// The output at `t_s`, in the system's output unit (per second of
    /// input for an impulse response).
    pub y: Vec<f64>,
    /// The time step, s.
    pub dt_s: f64,
    /// The output of largest magnitude (signed), refined between samples.
    pub peak: f64,
    /// When the peak occurs, s.
    pub peak_time_s: f64,
    /// The poles (eigenvalues of `A`), rad/s.
    pub poles: Vec<C64>,
    /// Stable, marginal or unstable.
    pub verdict: PoleVerdict,
    /// Step of a stable system: the DC gain `D - C A^-1 B` (the final
    /// value, exactly, not the last sample). None otherwise.
    pub final_value: Option<f64>,
    /// Step of a stable system with a non-zero final value: the largest
    /// excursion beyond the final value, per cent of it (0 if none).
    pub overshoot_percent: Option<f64>,
    /// Step of a stable system: the time after which the output stays
    /// within 2 % of the final value (of the peak when the final value is
    /// 0), found exactly between samples; None if it does not settle
    /// within the simulated time.
    pub settling_time_s: Option<f64>,
    /// Impulse: the weight `D` of the Dirac term `D delta(t)` left out of
    /// the series (0 for a strictly proper system). Step: 0.
    pub impulse_feedthrough: f64,
}

/// The poles' verdict (see [`PoleVerdict`]; thesis ch. 5).
pub fn pole_verdict(poles: &[C64]) -> PoleVerdict {
    let on_axis = |p: &C64| p.re.abs() <= 1e-10 * p.norm() || p.norm() == 0.0;
    if poles.iter().any(|p| p.re > 0.0 && !on_axis(p)) {
        PoleVerdict::Unstable
    } else if poles.iter().any(on_axis) {
        PoleVerdict::Marginal
    } else {
        PoleVerdict::Stable
    }
}

/// Default `(dt, t_end)` for the response (thesis ch. 5) of a system with `poles`
/// (rad/s): `t_end = 10 / min |Re p|` over the stable poles (the slowest
/// decays by e^-10, far inside 2 %), or `10 / max Re p` if a pole is
/// unstable; `dt = min(1/(20 max |p|), t_end/1000)`, at least `t_end/1e5`
/// (the series stays at most 1e5 samples; the samples are exact at any
/// step). An error if no pole gives a time scale (only poles at 0).
pub fn default_times(poles: &[C64]) -> Result<(f64, f64), ControlError> {
    let unstable = poles
        .iter()
        .filter(|p| p.re > 1e-10 * p.norm())
        .map(|p| p.re)
        .fold(0.0, f64::max);
    let slow = poles
        .iter()
        .filter(|p| p.re < -1e-10 * p.norm())
        .map(|p| -p.re)
        .fold(f64::INFINITY, f64::min);
    let t_end = if unstable > 0.0 {
        10.0 / unstable
    } else if slow.is_finite() {
        10.0 / slow
    } else {
        return Err(ControlError::Data {
            what:
                "no stable or unstable pole gives a time scale for a default end time: give t_end"
                    .into(),
        });
    };
    let fast = poles.iter().map(|p| p.norm()).fold(0.0, f64::max);
    let dt = (1.0 / (20.0 * fast)).min(t_end / 1000.0).max(t_end / 1e5);
    Ok((dt, t_end))
}

/// The impulse or step response of `sys` (exact zero-order-hold
/// propagation, [`discretise`]: a step input is constant, and an impulse
/// is the initial state `B`, so every sample is exact) with step `dt_s` up
/// to `t_end_s` (at most [`MAX_STEPS`] steps), with its summary. Used for
/// the closed-loop responses of the thesis ch. 5 loops (`gwsus simulate`).
pub fn simulate_response(
    sys: &StateSpace,
    kind: ResponseKind,
    dt_s: f64,
    t_end_s: f64,
) -> Result<TimeResponse, ControlError> {
    let steps = step_count(dt_s, t_end_s)?;
    let n = sys.order();
    let a = if n == 0 {
        Matrix::zeros(0, 0)
    } else {
        sys.a.clone()
    };
    let b = Matrix {
        rows: n,
        cols: 1,
        data: sys.b.clone(),
    };
    let d = discretise(&a, &b, dt_s)?;
    let poles = if n == 0 { vec![] } else { sys.poles()? };
    let verdict = pole_verdict(&poles);
    let (x0, u, dterm): (Vec<f64>, f64, f64) = match kind {
        ResponseKind::Impulse => (sys.b.clone(), 0.0, 0.0),
        ResponseKind::Step => (vec![0.0; n], 1.0, sys.d),
    };
    let out_of = |x: &[f64]| x.iter().zip(&sys.c).map(|(a, b)| a * b).sum::<f64>() + dterm;
    let mut t_s = Vec::with_capacity(steps + 1);
    let mut y = Vec::with_capacity(steps + 1);
    let mut x = x0.clone();
    t_s.push(0.0);
    y.push(out_of(&x));
    for k in 0..steps {
        x = d.step(&x, &[u]);
        t_s.push((k + 1) as f64 * dt_s);
        y.push(out_of(&x));
    }
    // The state at sample k, by the same propagation again.
    let state_at = |k: usize| -> Vec<f64> {
        let mut x = x0.clone();
        for _ in 0..k {
            x = d.step(&x, &[u]);
        }
        x
    };
    // The output a time h after sample k, exactly.
    let y_after = |xk: &[f64], h: f64| -> Result<f64, ControlError> {
        Ok(out_of(&discretise(&a, &b, h)?.step(xk, &[u])))
    };
    // The largest g(y) over the samples, refined on the two steps around it.
    let refined_max = |g: &dyn Fn(f64) -> f64| -> Result<(f64, f64), ControlError> {
        let (k, _) = y
            .iter()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |acc, (k, &v)| {
                if g(v) > acc.1 {
                    (k, g(v))
                } else {
                    acc
                }
            });
        if k == 0 || k + 1 == y.len() {
            return Ok((t_s[k], y[k]));
        }
        let xk = state_at(k - 1);
        let (h, _) = golden_max(&|h| Ok(g(y_after(&xk, h)?)), 0.0, 2.0 * dt_s)?;
        let v = y_after(&xk, h)?;
        if g(v) >= g(y[k]) {
            Ok((t_s[k - 1] + h, v))
        } else {
            Ok((t_s[k], y[k]))
        }
    };
    let (peak_time_s, peak) = refined_max(&|v: f64| v.abs())?;
    let mut r = TimeResponse {
        kind,
        t_s: Vec::new(),
        y: Vec::new(),
        dt_s,
        peak,
        peak_time_s,
        poles: poles.clone(),
        verdict,
        final_value: None,
        overshoot_percent: None,
        settling_time_s: None,
        impulse_feedthrough: if kind == ResponseKind::Impulse {
            sys.d
        } else {
            0.0
        },
    };
    if kind == ResponseKind::Step && verdict == PoleVerdict::Stable {
        let yf = sys.eval(C64::new(0.0, 0.0)).re;
        // a DC gain at rounding level of the response is a zero (S of a
        // loop with an integrator or a double one)
        let ymax = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let yf = if yf.abs() <= 1e-12 * ymax { 0.0 } else { yf };
        r.final_value = Some(yf);
        if yf != 0.0 {
            let sg = yf.signum();
            let (_, m) = refined_max(&|v: f64| v * sg)?;
            r.overshoot_percent = Some(((m * sg - yf.abs()) / yf.abs()).max(0.0) * 100.0);
        }
        let band = 0.02 * if yf != 0.0 { yf.abs() } else { peak.abs() };
        let outside = |v: f64| (v - yf).abs() > band;
        r.settling_time_s = match (0..y.len()).rev().find(|&k| outside(y[k])) {
            None => Some(0.0),
            Some(k) if k + 1 == y.len() => None,
            Some(k) => {
                let xk = state_at(k);
                let (mut lo, mut hi) = (0.0, dt_s);
                for _ in 0..80 {
                    let mid = 0.5 * (lo + hi);
                    if outside(y_after(&xk, mid)?) {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                Some(t_s[k] + 0.5 * (lo + hi))
            }
        };
    }
    r.t_s = t_s;
    r.y = y;
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The blocked step is the plain row-by-row sum, bit for bit (every
    /// row's additions in the same order), for sizes with and without a
    /// remainder block, and for no states at all.
    #[test]
    fn step_is_the_plain_sum_bit_for_bit() {
        for n in [0usize, 1, 3, 4, 7, 8, 13] {
            let mut phi = Matrix::zeros(n, n);
            let mut gamma = Matrix::zeros(n, 2);
            for i in 0..n {
                for j in 0..n {
                    phi[(i, j)] = ((i * 7 + j * 3) % 11) as f64 / 3.0 - 1.6 + 1e-9 * j as f64;
                }
                gamma[(i, 0)] = 0.1 * i as f64 - 0.3;
                gamma[(i, 1)] = -1.0 / (1.0 + i as f64);
            }
            let d = Discretised {
                phi: phi.clone(),
                gamma: gamma.clone(),
                dt: 1e-3,
            };
            let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin() * 1e3).collect();
            let u = [0.25, -3.0];
            let got = d.step(&x, &u);
            let want: Vec<f64> = (0..n)
                .map(|i| {
                    (0..n).map(|j| phi[(i, j)] * x[j]).sum::<f64>()
                        + (0..2).map(|j| gamma[(i, j)] * u[j]).sum::<f64>()
                })
                .collect();
            assert_eq!(got.len(), n);
            for (g, w) in got.iter().zip(&want) {
                assert_eq!(g.to_bits(), w.to_bits(), "n = {n}");
            }
        }
    }

    #[test]
    fn bang_stop_matches_closed_form() {
        // F = -F0 (1 - e^{-t/tau}), v = v0 - F0/m (t - tau (1 - e^{-t/tau})),
        // x = v0 t - F0/m (t^2/2 - tau t + tau^2 (1 - e^{-t/tau})).
        let p = MirrorStop {
            mass_kg: 4.2,
            v0_m_s: 2e-7,
            tau_s: 0.27e-3,
            law: ForceLaw::Bang { force_n: 460e-6 },
        };
        let tr = p.simulate(1e-5, 4e-3).unwrap();
        let (m, v0, tau, f0) = (4.2, 2e-7, 0.27e-3, 460e-6);
        let x_of = |t: f64| {
            v0 * t - f0 / m * (t * t / 2.0 - tau * t + tau * tau * (1.0 - (-t / tau).exp()))
        };
        let v_of = |t: f64| v0 - f0 / m * (t - tau * (1.0 - (-t / tau).exp()));
        for k in (0..150).step_by(7) {
            let t = tr.t_s[k];
            assert!((tr.x_m[k] - x_of(t)).abs() < 1e-12 * 3e-10, "{t}");
            assert!((tr.v_m_s[k] - v_of(t)).abs() < 1e-11 * v0);
        }
        let ts = tr.stop_time_s.unwrap();
        assert!(v_of(ts).abs() < 1e-12 * v0);
        assert!((tr.travel_m - x_of(ts)).abs() < 1e-12 * 3e-10);
    }

    #[test]
    fn critically_damped_velocity_feedback() {
        // gamma = m / (4 tau): double pole at -1/(2 tau); travel 4 tau v0,
        // peak force m v0 / (2 tau e).
        let (m, v0, tau) = (4.2, 2e-7, 0.3e-3);
        let p = MirrorStop {
            mass_kg: m,
            v0_m_s: v0,
            tau_s: tau,
            law: ForceLaw::VelocityFeedback {
                gain_n_s_per_m: m / (4.0 * tau),
            },
        };
        let tr = p.simulate(1e-6, 0.03).unwrap();
        assert!(
            (tr.travel_m - 4.0 * tau * v0).abs() < 1e-9 * 4.0 * tau * v0,
            "{}",
            tr.travel_m
        );
        let peak = m * v0 / (2.0 * tau * std::f64::consts::E);
        assert!((tr.peak_force_n - peak).abs() < 1e-6 * peak);
    }
}
