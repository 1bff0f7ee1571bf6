use super::*;
use approx::assert_relative_eq;

const M: f64 = 4.2;
const I: f64 = 0.00717;
const F_L: f64 = 0.91;
const F_P: f64 = 3.05;
const F_Y: f64 = 1.66;

/// A single body with uncoupled springs to ground in every coordinate:
/// six independent oscillators (L at 0.91 Hz, P at 3.05 Hz, Y at 1.66 Hz).
fn toy_plant() -> LumpedModel {
    let w = |f: f64| TWO_PI * f;
    let mass = [M, M, M, I, I, I];
    let freq = [F_L, 0.99, 25.0, 35.0, F_P, F_Y];
    let mut k = vec![0.0; 36];
    let mut m = vec![0.0; 36];
    let mut kg = vec![0.0; 36];
    for i in 0..6 {
        k[i * 6 + i] = mass[i] * w(freq[i]).powi(2);
        m[i * 6 + i] = mass[i];
        // Spring to the cage: force -k (q - x_g), so k_ground = -k.
        kg[i * 6 + i] = -k[i * 6 + i];
    }
    LumpedModel {
        n: 6,
        dof_names: ["L", "T", "V", "R", "P", "Y"]
            .iter()
            .map(|d| format!("tm.{d}"))
            .collect(),
        k,
        m,
        k_ground: kg,
        readout: None,
    }
}

fn spec(loops: &str, extra_quadrants: &str, q: f64, bandwidth: &str) -> DampingSpec {
    DampingSpec::parse(&format!(
        r#"
name = "toy"
model = "none"
body = "tm"
[plant]
q = {q}
[quadrants]
radius = "55 mm"
{extra_quadrants}
[sensor]
sensitivity = "8000 V/m"
voltage_noise = 16e-6
[actuator]
bandwidth = "{bandwidth}"
[noise]
seismic_scale = 1.0
rotation_lever = "1 m"
[spectrum]
fmin = "0.1 Hz"
fmax = "100 Hz"
points = 200
[time]
step = "5 ms"
duration = "20 s"
offset_l = "10 um"
offset_p = 0
offset_y = 0
{loops}
"#
    ))
    .unwrap()
}

fn system(s: &DampingSpec) -> DampingSystem {
    DampingSystem::new(toy_plant(), 0, [0.0; 3], s).unwrap()
}

/// Velocity damping of a single-DOF pendulum: with a derivative gain kd
/// (roll-off and actuator far above the mode) the closed-loop Q is
/// m w0 / (c0 + kd), c0 = m w0 / Q0 the mechanical damping.
#[test]
fn derivative_gain_gives_velocity_damping_q() {
    let w0 = TWO_PI * F_L;
    let q0 = 1e5;
    for q_target in [30.0, 5.0, 1.0] {
        let kd = M * w0 / q_target - M * w0 / q0;
        let s = spec(
            &format!("[loop.L]\nkd = {kd}\nderivative_pole = \"10 kHz\""),
            "",
            q0,
            "20 kHz",
        );
        let sys = system(&s);
        let modes = sys.mode_q(&[1.0; 4], &[1.0; 4], 100).unwrap();
        let l = modes.iter().find(|m| m.dof == "L").unwrap();
        assert_relative_eq!(l.q_open, q0, max_relative = 1e-6);
        assert_relative_eq!(l.q_closed, q_target, max_relative = 0.01);
        // The pitch and yaw loops are open: their modes keep the plant Q.
        let p = modes.iter().find(|m| m.dof == "P").unwrap();
        assert_relative_eq!(p.q_closed, q0, max_relative = 1e-3);
        // Decay time 2 m / (c0 + kd).
        assert_relative_eq!(
            l.decay_time_closed_s,
            2.0 * q_target / w0,
            max_relative = 0.01
        );
    }
}

/// The simulated decay from an initial offset falls to 1/e within half a
/// period of the e-folding time of the closed-loop pole.
#[test]
fn simulated_decay_matches_pole() {
    let w0 = TWO_PI * F_L;
    let kd = M * w0 / 5.0;
    let s = spec(
        &format!("[loop.L]\nkd = {kd}\nderivative_pole = \"1 kHz\""),
        "",
        1e5,
        "2 kHz",
    );
    let sys = system(&s);
    let d = sys.decay(&s, 0, 10e-6).unwrap();
    let tau = 2.0 * 5.0 / w0;
    let half_period = 0.5 / F_L;
    assert!(
        (d.t_1e_closed_s - tau).abs() < half_period,
        "t_1e {} vs tau {tau}",
        d.t_1e_closed_s
    );
    // Open loop (Q 1e5) barely decays in 20 s.
    assert!(d.t_1e_open_s > 19.0);
    assert_relative_eq!(d.closed[0][0], 10e-6, max_relative = 1e-12);
}

/// Pure velocity feedback on a pendulum: L(i w) = i kd w / (k - m w^2) has
/// a phase margin of 90 degrees at the crossing m w^2 - kd w - k = 0.
#[test]
fn derivative_loop_margin_closed_form() {
    let w0 = TWO_PI * F_L;
    let kd = M * w0 / 2.0;
    let s = spec(
        &format!("[loop.L]\nkd = {kd}\nderivative_pole = \"100 kHz\""),
        "",
        1e3,
        "100 kHz",
    );
    let sys = system(&s);
    let freq = crate::control::logspace_hz(0.01, 100.0, 4000).unwrap();
    let m = sys.margins(&freq).unwrap();
    assert_eq!(m.len(), 1);
    let k = M * w0 * w0;
    let wc = (kd + (kd * kd + 4.0 * M * k).sqrt()) / (2.0 * M);
    let hi = *m[0].unity_gain_hz.last().unwrap();
    assert_relative_eq!(hi, wc / TWO_PI, max_relative = 2e-3);
    assert!(
        (m[0].phase_margin_deg.unwrap() - 90.0).abs() < 1.0,
        "{:?}",
        m[0]
    );
    assert_eq!(m[0].stable, Some(true));
}

/// A quadrant sensor 1 % more sensitive reads x as pitch: sensed pitch
/// c x with c = eps z_1 / sum z_i^2 = eps / (4 a) (a = r / sqrt 2), so the
/// closed pitch loop drives a true pitch theta = -c T_P x, T_P = L_P /
/// (1 + L_P) its complementary sensitivity (first order in eps).
#[test]
fn sensing_mismatch_cross_coupling_first_order() {
    let eps = 0.01;
    let loops = "[loop.L]\nkd = 12\nkp = 20\nderivative_pole = \"5 Hz\"\n\
                 [loop.P]\nkd = 0.1\nkp = 0.5\nderivative_pole = \"15 Hz\"\n";
    let s = spec(
        loops,
        &format!("sensor_gain = [{}, 1, 1, 1]", 1.0 + eps),
        100.0,
        "50 Hz",
    );
    let sys = system(&s);
    let a = 0.055 / 2f64.sqrt();
    let c = eps / (4.0 * a);
    let cl = sys
        .closed_loop(1.0, &s.quadrants.sensor_gain, &[1.0; 4])
        .unwrap();
    let pid = s.loops.p.as_ref().unwrap();
    let wd = TWO_PI * 15.0;
    let wp = TWO_PI * F_P;
    for f in [0.3, 0.91, 2.0, 3.05, 8.0] {
        let w = TWO_PI * f;
        let r = cl.response(f).unwrap();
        // Ground x input (column 0): outputs L (0) and P (1), relative.
        let ratio = r[1][0] / r[0][0];
        let sj = Complex64::new(0.0, w);
        let h = pid.kp + pid.kd * sj / (1.0 + sj / wd);
        let lag = 1.0 / (1.0 + sj / (TWO_PI * 50.0));
        let plant = 1.0 / (I * (wp * wp - w * w) + sj * I * wp / 100.0);
        let l = h * lag * plant;
        let expect = -c * l / (1.0 + l);
        assert!(
            (ratio - expect).norm() < 0.01 * expect.norm(),
            "{f} Hz: {ratio} vs {expect}"
        );
    }
    // The static numbers of the report.
    let sp = sys.spectra(&s, &sys.grid(&s.spectrum)).unwrap();
    let cp = sys.coupling(&s, &sp).unwrap();
    assert_relative_eq!(
        cp.pitch_per_x_first_order_rad_per_m,
        c,
        max_relative = 1e-12
    );
    assert_relative_eq!(cp.yaw_per_x_first_order_rad_per_m, -c, max_relative = 1e-12);
    assert_relative_eq!(cp.sensing_matrix[1][0], c, max_relative = 1e-9);
}

/// An actuator 10 % stronger turns an x force command into a pitch torque
/// eps z_1 F / 4 and a yaw torque -eps y_1 F / 4.
#[test]
fn actuator_mismatch_leaks_x_drive() {
    let eps = 0.1;
    let s = spec(
        "[loop.L]\nkd = 10\nderivative_pole = \"5 Hz\"",
        &format!("actuator_gain = [{}, 1, 1, 1]", 1.0 + eps),
        100.0,
        "50 Hz",
    );
    let sys = system(&s);
    let sp = sys.spectra(&s, &sys.grid(&s.spectrum)).unwrap();
    let cp = sys.coupling(&s, &sp).unwrap();
    let a = 0.055 / 2f64.sqrt();
    assert_relative_eq!(
        cp.actuation_matrix[0][0],
        1.0 + eps / 4.0,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        cp.actuation_matrix[1][0],
        eps * a / 4.0,
        max_relative = 1e-9
    );
    assert_relative_eq!(
        cp.actuation_matrix[2][0],
        -eps * a / 4.0,
        max_relative = 1e-9
    );
}

/// The PID filter as zeros and poles equals kp + ki/s + kd s/(1 + s/wd).
#[test]
fn pid_zpk_matches_formula() {
    let pid = Pid {
        kp: 3.0,
        ki: 0.7,
        kd: 2.0,
        derivative_pole: Frequency::new(4.0),
        lowpass: None,
        lowpass_order: 2,
    };
    let z = pid.zpk("loop.L").unwrap();
    let wd = TWO_PI * 4.0;
    for w in [0.1, 1.0, 10.0, 300.0] {
        let s = Complex64::new(0.0, w);
        let expect = 3.0 + 0.7 / s + 2.0 * s / (1.0 + s / wd);
        assert!((z.eval(s) - expect).norm() < 1e-9 * expect.norm());
    }
}

/// The AIGO example: all three loops stable with reasonable margins, and
/// every mode that a loop acts on damped.
#[test]
fn aigo_example_is_stable_and_damped() {
    let text = include_str!("../../../../../examples/electrostatic/aigo_damping.toml");
    let s = DampingSpec::parse(text).unwrap();
    let model = include_str!("../../../../../examples/assembly/aigo.toml");
    let loaded = crate::model::assembly::load_model(model).unwrap();
    let sys = DampingSystem::from_assembly(&loaded.assembly, &s).unwrap();
    let modes = sys
        .mode_q(&s.quadrants.sensor_gain, &s.quadrants.actuator_gain, 200)
        .unwrap();
    for m in &modes {
        if ["L", "P", "Y"].contains(&m.dof.as_str()) {
            assert!(m.q_closed < 0.1 * m.q_open, "{m:?}");
        }
    }
    let eig = sys
        .closed_loop(1.0, &s.quadrants.sensor_gain, &s.quadrants.actuator_gain)
        .unwrap()
        .a
        .eigenvalues()
        .unwrap();
    assert!(eig.iter().all(|z| z.re < 0.0));
    let freq = sys.grid(&s.spectrum);
    for m in sys.margins(&freq).unwrap() {
        assert_eq!(m.stable, Some(true), "{m:?}");
        assert!(m.phase_margin_deg.unwrap() > 30.0, "{m:?}");
        if let Some(g) = m.gain_margin_db {
            assert!(g > 6.0, "{m:?}");
        }
    }
}

#[test]
fn bad_input_is_an_error_naming_the_field() {
    let base = |loops: &str, q: &str| -> std::result::Result<DampingSystem, String> {
        let text = format!(
            "name = \"x\"\nmodel = \"m\"\nbody = \"tm\"\n[plant]\nq = {q}\n[quadrants]\nradius = \"55 mm\"\n\
             [sensor]\nsensitivity = \"8000 V/m\"\nvoltage_noise = 0\n[actuator]\nbandwidth = \"50 Hz\"\n\
             [noise]\nseismic_scale = 1\nrotation_lever = \"1 m\"\n[spectrum]\nfmin = \"0.1 Hz\"\nfmax = \"10 Hz\"\npoints = 10\n\
             [time]\nstep = \"1 ms\"\nduration = \"1 s\"\noffset_l = \"1 um\"\noffset_p = 0\noffset_y = 0\n{loops}"
        );
        let s = DampingSpec::parse(&text).map_err(|e| e.to_string())?;
        DampingSystem::new(toy_plant(), 0, [0.0; 3], &s).map_err(|e| e.to_string())
    };
    let ok = "[loop.L]\nkd = 1\nderivative_pole = \"5 Hz\"";
    assert!(base(ok, "100").is_ok());
    let e = base("", "100").err().unwrap();
    assert!(e.contains("loop"), "{e}");
    let e = base("[loop.L]\nkd = -1\nderivative_pole = \"5 Hz\"", "100")
        .err()
        .unwrap();
    assert!(e.contains("loop.L.kd"), "{e}");
    let e = base("[loop.L]\nderivative_pole = \"5 Hz\"", "100")
        .err()
        .unwrap();
    assert!(e.contains("loop.L"), "{e}");
    let e = base(ok, "0").err().unwrap();
    assert!(e.contains("plant.q"), "{e}");
    let e = base("[loop.L]\nkd = 1\nderivative_pole = \"5 kg\"", "100")
        .err()
        .unwrap();
    assert!(e.contains("frequency"), "{e}");
    let e = base("[loop.X]\nkd = 1\nderivative_pole = \"5 Hz\"", "100")
        .err()
        .unwrap();
    assert!(e.contains("X"), "{e}");
    // An unknown body in an assembly.
    let model = include_str!("../../../../../examples/assembly/aigo.toml");
    let loaded = crate::model::assembly::load_model(model).unwrap();
    let text = include_str!("../../../../../examples/electrostatic/aigo_damping.toml")
        .replace("body = \"tm\"", "body = \"nope\"");
    let s = DampingSpec::parse(&text).unwrap();
    let e = DampingSystem::from_assembly(&loaded.assembly, &s)
        .unwrap_err()
        .to_string();
    assert!(e.contains("nope") && e.contains("tm"), "{e}");
}

/// Position control (thesis figs. 6.18, 6.21, 6.24): a set-point step r
/// with a PD loop settles at k_p r / (K + k_p), K = m w0^2 (L) or I w0^2
/// (P, Y) of the uncoupled toy plant, to 1 %; the other DOFs stay put; the
/// DC quadrant forces add up to the spring force K q (L) of the new
/// position.
#[test]
fn position_step_settles_at_the_pd_static_gain() {
    let cases = [
        (0, M, F_L, 30e-6, 50.0),
        (1, I, F_P, 20e-6, 5.0),
        (2, I, F_Y, 20e-6, 1.0),
    ];
    for (j, inertia, f0, r, kp) in cases {
        let w0 = TWO_PI * f0;
        let kd = inertia * w0 / 2.0;
        let name = ["L", "P", "Y"][j];
        let s = spec(
            &format!("[loop.{name}]\nkp = {kp}\nkd = {kd}\nderivative_pole = \"1 kHz\""),
            "",
            100.0,
            "2 kHz",
        );
        let step = system(&s).position_step(&s, j, r).unwrap();
        let k = inertia * w0 * w0;
        let want = kp * r / (k + kp);
        assert_relative_eq!(step.final_value, want, max_relative = 0.01);
        for o in 0..3 {
            if o != j {
                assert!(step.response[o].iter().all(|v| v.abs() < 1e-6 * want.abs()));
            }
        }
        if j == 0 {
            let total: f64 = step.final_force_n.iter().sum();
            assert_relative_eq!(total.abs(), k * want, max_relative = 0.01);
        }
    }
    let s = spec(
        "[loop.L]\nkp = 1\nderivative_pole = \"1 kHz\"",
        "",
        100.0,
        "2 kHz",
    );
    assert!(system(&s).position_step(&s, 3, 1e-6).is_err());
}
