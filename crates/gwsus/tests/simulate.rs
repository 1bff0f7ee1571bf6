//! `gwsus simulate` in the library (thesis sec. 5.4.1, fig. 5.19; the
//! closed-loop responses of ch. 5): the mirror stop and the loop responses
//! against closed forms derived here by hand, independent of the code.
//!
//! Velocity feedback through a first-order lag on a free mass, `x' = v`,
//! `m v' = F`, `tau F' = -g v - F`, `F(0) = 0`, is the second-order system
//! `v'' + v'/tau + g/(m tau) v = 0`, `v(0) = v0`, `v'(0) = 0`, with roots
//! `r = (-1/tau +- sqrt(1/tau^2 - 4 g/(m tau)))/2`. The zero-order hold is
//! exact for this autonomous system, so the samples agree to rounding.

use gwsus::control::sim::{ForceLaw, PoleVerdict, ResponseKind};
use gwsus::model::loopfile::LoopSpec;
use gwsus::model::simulate::{
    is_mirror_stop, LoopResponseOptions, SimulationFile, TimeOverrides, Transfer,
};

const M: f64 = 4.2;
const V0: f64 = 2e-7;
const TAU: f64 = 0.27e-3;

fn no_files(p: &str) -> Result<String, gwsus::control::ControlError> {
    Err(gwsus::control::ControlError::Data {
        what: format!("no file {p} in this test"),
    })
}

fn stop_file(law: &str, dt: Option<&str>, t_end: Option<&str>) -> String {
    // M, V0 and TAU as text
    let mut s = format!(
        "name = \"test stop\"\n[mirror_stop]\nmass = \"4.2 kg\"\nv0 = \"2e-7 m/s\"\ntau = \"0.27 ms\"\n{law}\n"
    );
    if dt.is_some() || t_end.is_some() {
        s.push_str("[simulation]\n");
        if let Some(d) = dt {
            s.push_str(&format!("dt = \"{d}\"\n"));
        }
        if let Some(t) = t_end {
            s.push_str(&format!("t_end = \"{t}\"\n"));
        }
    }
    s
}

/// `|a - b| <= tol * scale`, with a message.
fn close(a: f64, b: f64, scale: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol * scale,
        "{what}: {a:e} vs {b:e} (diff {:e}, allowed {:e})",
        (a - b).abs(),
        tol * scale
    );
}

/// Overdamped velocity feedback (`4 g tau / m = 1/2`): two real roots,
/// `v = v0 (r2 e^{r1 t} - r1 e^{r2 t})/(r2 - r1)`, its integral `x`, `F = m
/// v'`; the force peaks at `ln(r2/r1)/(r1 - r2)`; the mirror never stops
/// and comes to rest at `m v0 / g`.
#[test]
fn overdamped_velocity_feedback_matches_the_closed_form() {
    let g = 0.5 * M / (4.0 * TAU);
    let text = stop_file(
        &format!("law = \"velocity\"\ngain = \"{g} N s/m\""),
        None,
        None,
    );
    let r = SimulationFile::from_toml(&text)
        .unwrap()
        .run(TimeOverrides::default())
        .unwrap();
    assert!(matches!(r.stop.law, ForceLaw::VelocityFeedback { .. }));
    let disc = (1.0 / (TAU * TAU) - 4.0 * g / (M * TAU)).sqrt();
    let (r1, r2) = (0.5 * (-1.0 / TAU + disc), 0.5 * (-1.0 / TAU - disc));
    let v = |t: f64| V0 * (r2 * (r1 * t).exp() - r1 * (r2 * t).exp()) / (r2 - r1);
    let x = |t: f64| {
        V0 * ((r2 / r1) * ((r1 * t).exp() - 1.0) - (r1 / r2) * ((r2 * t).exp() - 1.0)) / (r2 - r1)
    };
    let f = |t: f64| M * V0 * r1 * r2 * ((r1 * t).exp() - (r2 * t).exp()) / (r2 - r1);
    let tr = &r.trajectory;
    let x_inf = M * V0 / g;
    let tp = (r2 / r1).ln() / (r1 - r2);
    let fp = f(tp).abs();
    // the default end: 10 / |slowest pole| -> the mirror is at rest
    close(r.t_end_s, 10.0 / r1.abs(), r.t_end_s, 1e-9, "default t_end");
    assert!(tr.t_s.len() > 1000);
    for k in 0..tr.t_s.len() {
        let t = tr.t_s[k];
        close(tr.x_m[k], x(t), x_inf, 1e-9, &format!("x at {t}"));
        close(tr.v_m_s[k], v(t), V0, 1e-9, &format!("v at {t}"));
        close(tr.force_n[k], f(t), fp, 1e-9, &format!("F at {t}"));
    }
    assert_eq!(tr.stop_time_s, None);
    assert_eq!(r.warnings.len(), 1, "{:?}", r.warnings);
    close(r.final_travel_m.unwrap(), x_inf, x_inf, 1e-12, "m v0 / g");
    close(
        tr.travel_m,
        x_inf,
        x_inf,
        1e-4,
        "travel at t_end ~ m v0 / g",
    );
    close(tr.peak_force_n, fp, fp, 1e-9, "peak force");
    close(tr.peak_force_time_s, tp, tp, 1e-6, "peak force time");
}

/// Underdamped velocity feedback (`4 g tau / m = 4`): roots `sigma +- i
/// omega`, `sigma = -1/(2 tau)`; `v = v0 e^{sigma t}(cos wt - sigma/w sin
/// wt)`, `F = -m v0 (sigma^2 + w^2)/w e^{sigma t} sin wt`,
/// `x = v0/(sigma^2 + w^2) [e^{sigma t}(2 sigma cos wt + (w - sigma^2/w)
/// sin wt) - 2 sigma]`. The velocity first vanishes at `(pi + atan(w/sigma))/w`, the
/// force peaks at `atan(-w/sigma)/w`.
#[test]
fn underdamped_velocity_feedback_matches_the_closed_form() {
    let g = 4.0 * M / (4.0 * TAU);
    let text = stop_file(
        &format!("law = \"velocity\"\ngain = \"{} kN s/m\"", g / 1e3),
        Some("3 us"),
        Some("8 ms"),
    );
    let r = SimulationFile::from_toml(&text)
        .unwrap()
        .run(TimeOverrides::default())
        .unwrap();
    let sigma = -1.0 / (2.0 * TAU);
    let w = (g / (M * TAU) - sigma * sigma).sqrt();
    let k2 = sigma * sigma + w * w;
    let v = |t: f64| V0 * (sigma * t).exp() * ((w * t).cos() - sigma / w * (w * t).sin());
    let f = |t: f64| -M * V0 * k2 / w * (sigma * t).exp() * (w * t).sin();
    let x = |t: f64| {
        V0 / k2
            * ((sigma * t).exp()
                * (2.0 * sigma * (w * t).cos() + (w - sigma * sigma / w) * (w * t).sin())
                - 2.0 * sigma)
    };
    let tr = &r.trajectory;
    assert_eq!((r.dt_s, r.t_end_s), (3e-6, 8e-3));
    assert_eq!(tr.t_s.len(), 2668);
    let ts = (std::f64::consts::PI + (w / sigma).atan()) / w;
    let tp = (-w / sigma).atan() / w;
    let fp = f(tp).abs();
    for k in 0..tr.t_s.len() {
        let t = tr.t_s[k];
        close(tr.x_m[k], x(t), x(ts), 1e-9, &format!("x at {t}"));
        close(tr.v_m_s[k], v(t), V0, 1e-9, &format!("v at {t}"));
        close(tr.force_n[k], f(t), fp, 1e-9, &format!("F at {t}"));
    }
    close(tr.stop_time_s.unwrap(), ts, ts, 1e-10, "stop time");
    close(tr.travel_m, x(ts), x(ts), 1e-9, "travel to the stop");
    close(tr.peak_force_n, fp, fp, 1e-9, "peak force");
    close(tr.peak_force_time_s, tp, tp, 1e-6, "peak force time");
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
}

/// The bang law of the thesis's numbers: `F = -F0 (1 - e^{-t/tau})` until
/// the stop, `v = v0 - F0/m (t - tau (1 - e^{-t/tau}))`; the stop time is
/// solved here by Newton's method. After the stop the command is released:
/// the force decays from `F_s` and `v = F_s tau/m (1 - e^{-(t - t_s)/tau})`.
#[test]
fn bang_stop_matches_the_closed_form_and_releases_at_the_stop() {
    let f0 = 460e-6;
    let text = stop_file("law = \"bang\"\nforce = \"460 uN\"", None, None);
    assert!(is_mirror_stop(&text).unwrap());
    let r = SimulationFile::from_toml(&text)
        .unwrap()
        .run(TimeOverrides::default())
        .unwrap();
    // defaults: dt = tau/50, t_end = 2 (m v0/F0 + tau)
    close(r.dt_s, TAU / 50.0, TAU, 1e-15, "default dt");
    close(
        r.t_end_s,
        2.0 * (M * V0 / f0 + TAU),
        1e-3,
        1e-12,
        "default t_end",
    );
    let v_of = |t: f64| V0 - f0 / M * (t - TAU * (1.0 - (-t / TAU).exp()));
    let x_of =
        |t: f64| V0 * t - f0 / M * (t * t / 2.0 - TAU * t + TAU * TAU * (1.0 - (-t / TAU).exp()));
    let mut ts = M * V0 / f0;
    for _ in 0..50 {
        let dv = -f0 / M * (1.0 - (-ts / TAU).exp());
        ts -= v_of(ts) / dv;
    }
    let tr = &r.trajectory;
    close(tr.stop_time_s.unwrap(), ts, ts, 1e-11, "stop time");
    close(tr.travel_m, x_of(ts), x_of(ts), 1e-10, "travel");
    let fs = f0 * (1.0 - (-ts / TAU).exp());
    close(tr.peak_force_n, fs, f0, 1e-12, "peak force");
    close(tr.peak_force_time_s, ts, ts, 1e-11, "peak time");
    // the thesis's figures (fig. 5.19): under 0.3 nm, about 460 uN
    assert!(tr.travel_m < 0.3e-9 && fs > 0.99 * f0);
    for k in 0..tr.t_s.len() {
        let t = tr.t_s[k];
        if t < ts {
            close(tr.v_m_s[k], v_of(t), V0, 1e-10, &format!("v at {t}"));
            close(tr.x_m[k], x_of(t), x_of(ts), 1e-10, &format!("x at {t}"));
        } else {
            let e = (-(t - ts) / TAU).exp();
            close(tr.force_n[k], -fs * e, f0, 1e-9, &format!("F at {t}"));
            let v = -fs * TAU / M * (1.0 - e);
            close(tr.v_m_s[k], v, V0, 1e-9, &format!("v at {t}"));
        }
    }
}

#[test]
fn mirror_stop_errors_name_the_field() {
    let err = |text: &str, over: TimeOverrides| match SimulationFile::from_toml(text)
        .and_then(|f| f.run(over))
    {
        Ok(_) => panic!("no error for\n{text}"),
        Err(e) => e.to_string(),
    };
    let bang = "law = \"bang\"\nforce = \"460 uN\"";
    let none = TimeOverrides::default();
    let e = err(&stop_file(bang, Some("-1 us"), None), none);
    assert!(e.contains("simulation.dt") && e.contains("positive"), "{e}");
    let e = err(&stop_file(bang, Some("1 ps"), Some("1 s")), none);
    assert!(
        e.contains("simulation.t_end") && e.contains("1e7 steps"),
        "{e}"
    );
    let e = err(
        &stop_file(bang, None, None),
        TimeOverrides {
            dt_s: Some(0.0),
            t_end_s: None,
        },
    );
    assert!(e.contains("--dt"), "{e}");
    let e = err(
        &stop_file(bang, None, None).replace("4.2 kg", "-4.2 kg"),
        none,
    );
    assert!(e.contains("mirror_stop.mass"), "{e}");
    let e = err(
        &stop_file(bang, None, None).replace("2e-7 m/s", "0 m/s"),
        none,
    );
    assert!(e.contains("mirror_stop.v0"), "{e}");
    let e = err(
        &stop_file("law = \"wobble\"\nforce = 1e-4", None, None),
        none,
    );
    assert!(
        e.contains("law") && e.contains("bang") && e.contains("velocity"),
        "{e}"
    );
    let e = err(&stop_file("law = \"bang\"", None, None), none);
    assert!(e.contains("mirror_stop.force"), "{e}");
    let e = err(
        &stop_file("law = \"velocity\"\nforce = 1e-4", None, None),
        none,
    );
    assert!(e.contains("mirror_stop.force"), "{e}");
    let e = err(
        &stop_file("law = \"velocity\"\ngain = \"3 kg\"", None, None),
        none,
    );
    assert!(e.contains("gain"), "{e}");
    let e = err(&stop_file(bang, None, None).replace("tau", "taux"), none);
    assert!(e.contains("taux"), "{e}");
    assert!(!is_mirror_stop("name = 'x'\n[plant]\nzpk = {}\n").unwrap());
    let e = is_mirror_stop("[mirror_stop\nmass = 1")
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 1"), "{e}");
}

/// A free mass `1/(m s^2)` under PD control `H = kd (s + z)`:
/// `T = kd (s + z)/(m s^2 + kd s + kd z)`, `P/(1+L) = 1/(m s^2 + kd s + kd
/// z)`; with `s^2 + a1 s + a0` (`a1 = kd/m = 2 zeta wn`, `a0 = kd z/m =
/// wn^2`) and numerator `b1 s + b0` the step is `y = b0/a0 + e^{sigma
/// t}(A cos wt + B sin wt)`, `A = -b0/a0`, `B = (b1 - sigma A)/w` (from
/// `y(0) = 0`, `y'(0) = b1`), the impulse its derivative.
fn pd_loop() -> (LoopSpec, f64, f64, f64, f64) {
    let (wn, zeta) = (std::f64::consts::TAU * 5.0, 0.3);
    let kd = M * 2.0 * zeta * wn;
    let z = wn * wn / (2.0 * zeta * wn);
    let text = format!(
        "name = \"PD on a free mass\"\n[plant]\nzpk = {{ poles_rad_s = [0.0, 0.0], gain = {} }}\n\
         [[filter]]\ntype = \"zpk\"\nzeros_rad_s = [{}]\ngain = {kd}\n",
        1.0 / M,
        -z
    );
    (LoopSpec::from_toml(&text).unwrap(), wn, zeta, kd, z)
}

struct Second {
    b1: f64,
    b0: f64,
    a0: f64,
    sigma: f64,
    w: f64,
}

impl Second {
    fn step(&self, t: f64) -> f64 {
        let a = -self.b0 / self.a0;
        let b = (self.b1 - self.sigma * a) / self.w;
        self.b0 / self.a0
            + (self.sigma * t).exp() * (a * (self.w * t).cos() + b * (self.w * t).sin())
    }
    fn impulse(&self, t: f64) -> f64 {
        let a = -self.b0 / self.a0;
        let b = (self.b1 - self.sigma * a) / self.w;
        let (s, w) = (self.sigma, self.w);
        (s * t).exp() * ((s * a + w * b) * (w * t).cos() + (s * b - w * a) * (w * t).sin())
    }
}

#[test]
fn pd_step_and_impulse_match_the_second_order_closed_form() {
    let (spec, wn, zeta, kd, z) = pd_loop();
    let (sigma, w) = (-zeta * wn, wn * (1.0 - zeta * zeta).sqrt());
    let opts = |kind, transfer| LoopResponseOptions {
        kind,
        transfer,
        times: TimeOverrides::default(),
    };
    let cases = [
        (
            Transfer::ComplementarySensitivity,
            Second {
                b1: kd / M,
                b0: kd * z / M,
                a0: wn * wn,
                sigma,
                w,
            },
        ),
        (
            Transfer::ClosedLoopPlant,
            Second {
                b1: 0.0,
                b0: 1.0 / M,
                a0: wn * wn,
                sigma,
                w,
            },
        ),
    ];
    for (transfer, cf) in cases {
        let st = spec
            .simulate(&no_files, &opts(ResponseKind::Step, transfer))
            .unwrap();
        let r = &st.response;
        assert_eq!(r.verdict, PoleVerdict::Stable);
        for p in &r.poles {
            close(p.re, sigma, wn, 1e-10, "pole re");
            close(p.im.abs(), w, wn, 1e-10, "pole im");
        }
        // the default end: 10 / |Re p|
        close(st.t_end_s, 10.0 / zeta / wn, 1.0, 1e-9, "default t_end");
        let yf = cf.b0 / cf.a0;
        let scale = r.peak.abs();
        for k in 0..r.t_s.len() {
            close(
                r.y[k],
                cf.step(r.t_s[k]),
                scale,
                1e-9,
                &format!("{transfer:?} step"),
            );
        }
        // the final value is the closed loop's DC gain: 1 for T, 1/(kd z)
        // for the closed-loop plant
        let dc = match transfer {
            Transfer::ComplementarySensitivity => 1.0,
            _ => 1.0 / (kd * z),
        };
        close(yf, dc, dc, 1e-14, "closed form DC");
        close(r.final_value.unwrap(), dc, dc, 1e-12, "final value");
        // peak: the first zero of the impulse response after 0, by
        // bisection on the closed form
        let t_half = std::f64::consts::PI / w;
        let first_neg = (1..10_000)
            .map(|i| t_half * (2.0 * i as f64 + 0.5) / 10_000.0)
            .find(|&t| cf.impulse(t) < 0.0)
            .unwrap();
        let (mut lo, mut hi) = (first_neg - t_half * 2e-4, first_neg);
        assert!(
            cf.impulse(lo) > 0.0 && cf.impulse(hi) < 0.0,
            "{transfer:?} {lo} {hi} {} {}",
            cf.impulse(lo),
            cf.impulse(hi)
        );
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if cf.impulse(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let yp = cf.step(lo);
        close(r.peak, yp, yp, 1e-10, "step peak");
        close(r.peak_time_s, lo, lo, 1e-6, "step peak time");
        close(
            r.overshoot_percent.unwrap(),
            (yp - dc) / dc * 100.0,
            1.0,
            1e-8,
            "overshoot",
        );
        // 2 % settling: the last time |y - yf| = 0.02 yf, found on a fine
        // scan of the closed form and bisected
        let band = 0.02 * dc;
        let n = 200_000;
        let t_max = st.t_end_s;
        let out = |t: f64| (cf.step(t) - dc).abs() > band;
        let last = (0..n)
            .rev()
            .map(|i| t_max * i as f64 / n as f64)
            .find(|&t| out(t))
            .unwrap();
        let (mut lo, mut hi) = (last, last + t_max / n as f64);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if out(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        close(r.settling_time_s.unwrap(), lo, lo, 1e-9, "settling time");

        let im = spec
            .simulate(&no_files, &opts(ResponseKind::Impulse, transfer))
            .unwrap();
        let ri = &im.response;
        let scale = ri.peak.abs();
        for k in 0..ri.t_s.len() {
            close(ri.y[k], cf.impulse(ri.t_s[k]), scale, 1e-9, "impulse");
        }
        // and the impulse is the derivative of the simulated step (central
        // differences on the step's samples, O(dt^2))
        let dt = r.dt_s;
        assert_eq!(dt, ri.dt_s);
        for k in (1..r.t_s.len() - 1).step_by(37) {
            let d = (r.y[k + 1] - r.y[k - 1]) / (2.0 * dt);
            close(d, ri.y[k], scale, 1e-3, "impulse = d(step)/dt");
        }
        assert_eq!(ri.final_value, None);
        assert_eq!(ri.impulse_feedthrough, 0.0);
        assert!(im.warnings.is_empty(), "{:?}", im.warnings);
    }
}

/// The sensitivity `S = m s^2/(m s^2 + kd s + kd z)` of the PD loop: its
/// step starts at 1 (the feedthrough) and decays to 0; its impulse has the
/// Dirac term `1 delta(t)`, reported apart.
#[test]
fn sensitivity_step_starts_at_one_and_ends_at_zero() {
    let (spec, ..) = pd_loop();
    let o = |kind| LoopResponseOptions {
        kind,
        transfer: Transfer::Sensitivity,
        times: TimeOverrides {
            dt_s: Some(1e-4),
            t_end_s: Some(2.0),
        },
    };
    let st = spec.simulate(&no_files, &o(ResponseKind::Step)).unwrap();
    close(st.response.y[0], 1.0, 1.0, 1e-12, "S step at 0");
    close(st.response.final_value.unwrap(), 0.0, 1.0, 1e-12, "S final");
    assert_eq!(st.response.overshoot_percent, None);
    assert_eq!(st.response.t_s.len(), 20001);
    let im = spec.simulate(&no_files, &o(ResponseKind::Impulse)).unwrap();
    close(im.response.impulse_feedthrough, 1.0, 1.0, 1e-12, "D");
    assert!(
        im.warnings.iter().any(|w| w.contains("delta")),
        "{:?}",
        im.warnings
    );
}

#[test]
fn loop_simulation_errors_and_warnings() {
    let (spec, ..) = pd_loop();
    let step = LoopResponseOptions {
        kind: ResponseKind::Step,
        transfer: Transfer::ComplementarySensitivity,
        times: TimeOverrides::default(),
    };
    let e = spec
        .simulate(
            &no_files,
            &LoopResponseOptions {
                times: TimeOverrides {
                    dt_s: Some(-1.0),
                    t_end_s: None,
                },
                ..step
            },
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("--dt"), "{e}");
    let e = spec
        .simulate(
            &no_files,
            &LoopResponseOptions {
                times: TimeOverrides {
                    dt_s: Some(1e-9),
                    t_end_s: Some(100.0),
                },
                ..step
            },
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("--t-end") && e.contains("steps"), "{e}");
    // sampled plants: the field is named and a rational plant asked for
    let csv = LoopSpec::from_toml("name='c'\n[plant]\ncsv='p.csv'\n").unwrap();
    let e = csv.simulate(&no_files, &step).unwrap_err().to_string();
    assert!(e.contains("plant.csv") && e.contains("rational"), "{e}");
    let chain = LoopSpec::from_toml(
        "name='c'\n[plant]\nchain = [ { mass_kg = 4.2, q = 100, restoring = { kind = \"pendulum\", length_m = 0.3 } } ]\n",
    )
    .unwrap();
    let e = chain.simulate(&no_files, &step).unwrap_err().to_string();
    assert!(e.contains("plant.chain") && e.contains("rational"), "{e}");
    // an unstable closed loop (negative gain around a free mass) is
    // simulated and says so
    let unstable = LoopSpec::from_toml(
        "name='u'\n[plant]\nzpk = { poles_rad_s = [0.0, -1.0], gain = 1.0 }\n[[filter]]\ntype='gain'\nvalue=-1.0\n",
    )
    .unwrap();
    let r = unstable.simulate(&no_files, &step).unwrap();
    assert_eq!(r.response.verdict, PoleVerdict::Unstable);
    assert_eq!(r.response.final_value, None);
    assert!(r.warnings[0].contains("unstable"), "{:?}", r.warnings);
    // T = -1/(s^2 + s - 1): the unstable root (sqrt(5) - 1)/2 sets t_end
    let p = (5f64.sqrt() - 1.0) / 2.0;
    close(
        r.t_end_s,
        10.0 / p,
        1.0,
        1e-9,
        "t_end from the unstable pole",
    );
}
