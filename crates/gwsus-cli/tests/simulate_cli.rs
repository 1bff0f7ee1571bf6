//! `gwsus simulate` end to end: the example files against closed forms
//! derived here (thesis sec. 5.4.1, fig. 5.19, and a second-order closed
//! loop), the JSON schema, the CSV and plot, and bad input naming the
//! field or flag.

mod common;

use common::{fails, ok, root};

fn example(name: &str) -> String {
    root()
        .join("examples/control")
        .join(name)
        .display()
        .to_string()
}

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&ok(args)).unwrap()
}

/// The number after `label` on its line of the summary.
fn printed(text: &str, label: &str) -> f64 {
    let line = text
        .lines()
        .find(|l| l.starts_with(label))
        .unwrap_or_else(|| panic!("no line {label:?} in\n{text}"));
    line[label.len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap_or_else(|e| panic!("{line}: {e}"))
}

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol * b.abs(),
        "{what}: {a:e} vs {b:e} (rel {:e})",
        ((a - b) / b).abs()
    );
}

/// The bang stop of the thesis's numbers (4.2 kg, 2e-7 m/s, 0.27 ms, 460
/// uN): `v = v0 - F0/m (t - tau (1 - e^{-t/tau}))` vanishes at the stop
/// time (Newton here), the travel is `x(t_s)` and the peak force `F0 (1 -
/// e^{-t_s/tau})`. The summary prints 7 digits.
#[test]
fn mirror_stop_example_prints_the_closed_form_stop() {
    let (m, v0, tau, f0) = (4.2, 2e-7, 0.27e-3, 460e-6);
    let v = |t: f64| v0 - f0 / m * (t - tau * (1.0 - (-t / tau).exp()));
    let x =
        |t: f64| v0 * t - f0 / m * (t * t / 2.0 - tau * t + tau * tau * (1.0 - (-t / tau).exp()));
    let mut ts = m * v0 / f0;
    for _ in 0..50 {
        ts += v(ts) / (f0 / m * (1.0 - (-ts / tau).exp()));
    }
    let out = ok(&["simulate", &example("mirror_stop.toml")]);
    close(printed(&out, "stop time:"), ts, 1e-6, "stop time");
    close(printed(&out, "travel to the stop:"), x(ts), 1e-6, "travel");
    let fp = f0 * (1.0 - (-ts / tau).exp());
    close(printed(&out, "peak force:"), fp, 1e-6, "peak force");
    // the numbers quoted in docs/control.md
    assert!(out.contains("stop time: 2.095972e-3 s"), "{out}");
    assert!(out.contains("travel to the stop: 2.326199e-10 m"), "{out}");
    assert!(out.contains("peak force: 4.598044e-4 N"), "{out}");
    // thesis fig. 5.19: under 0.3 nm
    assert!(x(ts) < 0.3e-9);

    let v = json(&["simulate", &example("mirror_stop.toml"), "--json"]);
    assert_eq!(v["kind"], "mirror_stop");
    assert_eq!(v["law"], "bang");
    assert_eq!(v["steps"], 1000);
    for k in ["time_s", "position_m", "velocity_m_s", "force_n"] {
        assert_eq!(v["series"][k].as_array().unwrap().len(), 1001, "{k}");
    }
    let at = |k: &str| v["series"][k][1000].as_f64().unwrap();
    close(at("time_s"), 5e-3, 1e-12, "last time");
    // after the release the lagged force keeps pushing for about tau: the
    // mirror recoils at F_s tau / m
    let recoil = -fp * tau / m * (1.0 - (-(5e-3 - ts) / tau).exp());
    close(at("velocity_m_s"), recoil, 1e-8, "recoil");
    for k in [
        "mass_kg", "v0_m_s", "tau_s", "force_n", "dt_s", "t_end_s", "travel_m",
    ] {
        assert!(v[k].as_f64().is_some(), "{k}");
    }
    close(
        v["stop_time_s"].as_f64().unwrap(),
        ts,
        1e-10,
        "JSON stop time",
    );
    assert!(v["final_travel_m"].is_null());
}

/// Critically damped velocity feedback, `gain = m/(4 tau)`: double pole at
/// `-1/(2 tau)`, `F = -m v0 t e^{-t/(2 tau)}/(4 tau^2)`, peak `m v0/(2 tau
/// e)` at `2 tau`; final travel `m v0 / gain = 4 tau v0`.
#[test]
fn velocity_example_matches_critical_damping() {
    let (m, v0, tau) = (4.2, 2e-7, 0.27e-3);
    let (ok_, out, err) =
        common::run(&["simulate", &example("mirror_stop_velocity.toml"), "--json"]);
    assert!(ok_, "{err}");
    assert!(err.contains("does not reach zero"), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["law"], "velocity");
    assert!(v["stop_time_s"].is_null());
    close(
        v["gain_n_s_per_m"].as_f64().unwrap(),
        m / (4.0 * tau),
        1e-7,
        "gain",
    );
    close(
        v["final_travel_m"].as_f64().unwrap(),
        4.0 * tau * v0,
        1e-7,
        "final travel",
    );
    let fp = m * v0 / (2.0 * tau * std::f64::consts::E);
    close(v["peak_force_n"].as_f64().unwrap(), fp, 1e-6, "peak force");
    close(
        v["peak_force_time_s"].as_f64().unwrap(),
        2.0 * tau,
        1e-3,
        "peak time",
    );
    // the default end 10 / (1/(2 tau)) = 20 tau
    close(
        v["t_end_s"].as_f64().unwrap(),
        20.0 * tau,
        1e-9,
        "default t_end",
    );
}

/// `pendulum_pd.toml`: `P = K/(s^2 + s w0/Q + w0^2)` with `K = dc w0^2`,
/// `H = kd (s + z)`; `T = kd K (s + z)/(s^2 + a1 s + a0)`, `a1 = w0/Q + kd
/// K`, `a0 = w0^2 + kd K z`. Step `y = b0/a0 + e^{sigma t}(A cos wt + B sin
/// wt)`, `A = -b0/a0`, `B = (b1 - sigma A)/w`; impulse its derivative.
#[test]
fn pendulum_pd_step_and_impulse_match_the_closed_form() {
    let (f0, q, dc, kd, z) = (0.9099, 100.0, 0.0072846, 131.707, 30.4309);
    let w0 = std::f64::consts::TAU * f0;
    let k = dc * w0 * w0;
    let (b1, b0) = (kd * k, kd * k * z);
    let (a1, a0) = (w0 / q + kd * k, w0 * w0 + kd * k * z);
    let (sigma, w) = (-a1 / 2.0, (a0 - a1 * a1 / 4.0).sqrt());
    let ca = -b0 / a0;
    let cb = (b1 - sigma * ca) / w;
    let step = |t: f64| b0 / a0 + (sigma * t).exp() * (ca * (w * t).cos() + cb * (w * t).sin());
    let imp = |t: f64| {
        (sigma * t).exp()
            * ((sigma * ca + w * cb) * (w * t).cos() + (sigma * cb - w * ca) * (w * t).sin())
    };
    let file = example("pendulum_pd.toml");
    let out = ok(&["simulate", &file, "--response", "step"]);
    close(
        printed(&out, "final value (DC closed-loop gain):"),
        b0 / a0,
        1e-6,
        "final value",
    );
    // the peak: where the impulse response first vanishes
    let tp = ((-(sigma * ca + w * cb) / (sigma * cb - w * ca)).atan())
        .rem_euclid(std::f64::consts::PI)
        / w;
    assert!(imp(tp).abs() < 1e-9 * imp(0.0).abs());
    close(printed(&out, "peak:"), step(tp), 1e-6, "peak");
    let over = (step(tp) - b0 / a0) / (b0 / a0) * 100.0;
    close(printed(&out, "overshoot:"), over, 1e-5, "overshoot");
    // numbers quoted in docs/control.md
    assert!(out.contains("overshoot: 30.8250 %"), "{out}");
    assert!(
        out.contains("final value (DC closed-loop gain): 9.668835e-1"),
        "{out}"
    );

    let v = json(&[
        "simulate",
        &file,
        "--response",
        "step",
        "--json",
        "--dt",
        "1 ms",
        "--t-end",
        "0.5 s",
    ]);
    assert_eq!(v["kind"], "step");
    assert_eq!(v["transfer"], "complementary_sensitivity");
    assert_eq!(v["stability"], "stable");
    assert_eq!(v["steps"], 500);
    for p in v["closed_loop_poles_hz"].as_array().unwrap() {
        close(
            p[0].as_f64().unwrap(),
            sigma / std::f64::consts::TAU,
            1e-9,
            "pole re",
        );
    }
    let s = &v["series"];
    assert_eq!(
        s["time_s"].as_array().unwrap().len(),
        s["response"].as_array().unwrap().len()
    );
    for (t, y) in response_series(s) {
        assert!(
            (y - step(t)).abs() < 1e-9,
            "step at {t}: {y} vs {}",
            step(t)
        );
    }
    let v = json(&["simulate", &file, "--response", "impulse", "--json"]);
    assert_eq!(v["kind"], "impulse");
    assert!(v["final_value"].is_null());
    let peak = v["peak"].as_f64().unwrap();
    close(peak, b1, 1e-9, "impulse peak at 0+ is b1");
    let s = &v["series"];
    for (t, y) in response_series(s) {
        assert!((y - imp(t)).abs() < 1e-9 * b1, "impulse at {t}");
    }
}

#[test]
fn simulate_writes_csv_and_plots() {
    let dir = common::temp_dir("simulate-out");
    let d = dir.display().to_string();
    let svg = dir.join("stop.svg").display().to_string();
    ok(&[
        "simulate",
        &example("mirror_stop.toml"),
        "--out",
        &d,
        "--plot",
        &svg,
    ]);
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    assert!(
        csv.starts_with("time_s,position_m,velocity_m_s,force_n\n"),
        "{csv}"
    );
    assert_eq!(csv.lines().count(), 1002);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    let dir2 = common::temp_dir("simulate-loop-out");
    let png = dir2.join("step.png").display().to_string();
    ok(&[
        "simulate",
        &example("pendulum_pd.toml"),
        "--response",
        "step",
        "--transfer",
        "closed_loop_plant",
        "--out",
        &dir2.display().to_string(),
        "--plot",
        &png,
    ]);
    let csv = std::fs::read_to_string(dir2.join("response.csv")).unwrap();
    assert!(csv.starts_with("time_s,response\n"), "{csv}");
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&dir2);
}

#[test]
fn simulate_bad_input_names_the_field_or_flag() {
    let stop = example("mirror_stop.toml");
    let pd = example("pendulum_pd.toml");
    let e = fails(&["simulate", &pd]);
    assert!(e.contains("--response"), "{e}");
    let e = fails(&["simulate", &stop, "--response", "step"]);
    assert!(e.contains("--response") && e.contains("mirror_stop"), "{e}");
    let e = fails(&["simulate", &stop, "--dt", "-1 us"]);
    assert!(e.contains("--dt"), "{e}");
    let e = fails(&["simulate", &stop, "--dt", "3 kg"]);
    assert!(e.contains("--dt") && e.contains("time"), "{e}");
    let e = fails(&["simulate", &stop, "--dt", "1 ps", "--t-end", "1 s"]);
    assert!(e.contains("--t-end") && e.contains("steps"), "{e}");
    let e = fails(&["simulate", &stop, "--set", "simulation.dt=\"0 s\""]);
    assert!(
        e.contains("simulation.dt") && e.contains("mirror_stop.toml"),
        "{e}"
    );
    let e = fails(&["simulate", &stop, "--set", "mirror_stop.mass=\"-1 kg\""]);
    assert!(e.contains("mirror_stop.mass"), "{e}");
    let e = fails(&["simulate", &stop, "--set", "mirror_stop.law=wobble"]);
    assert!(e.contains("--set") && e.contains("bang"), "{e}");
    let e = fails(&["simulate", &stop, "--plot", "x.pdf"]);
    assert!(e.contains("--plot"), "{e}");
    let e = fails(&["simulate", &pd, "--response", "step", "--transfer", "nope"]);
    assert!(e.contains("--transfer") && e.contains("sensitivity"), "{e}");
    let e = fails(&[
        "simulate",
        &example("aigo-suspension-loop.toml"),
        "--response",
        "step",
    ]);
    assert!(
        e.contains("plant.suspension.form") && e.contains("rational"),
        "{e}"
    );
    // a file that is not TOML: the reader's error with its line, not a
    // request for --response
    let dir = common::temp_dir("simulate-bad-toml");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[mirror_stop\nmass = 1\n").unwrap();
    let e = fails(&["simulate", &bad.display().to_string()]);
    assert!(e.contains("bad.toml") && e.contains("line 1"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
    // an improper closed-loop controller H/(1+L) of a PD is refused, named
    let e = fails(&[
        "simulate",
        &pd,
        "--response",
        "step",
        "--transfer",
        "closed_loop_controller",
    ]);
    assert!(e.contains("[[filter]]") && e.contains("proper"), "{e}");
}

/// The `(time_s, response)` pairs of a `simulate --response` series (column
/// arrays).
fn response_series(s: &serde_json::Value) -> Vec<(f64, f64)> {
    s["time_s"]
        .as_array()
        .unwrap()
        .iter()
        .zip(s["response"].as_array().unwrap())
        .map(|(t, y)| (t.as_f64().unwrap(), y.as_f64().unwrap()))
        .collect()
}
