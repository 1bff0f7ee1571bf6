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
    crate::model::damping::parse(&format!(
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
    let s = crate::model::damping::parse(text).unwrap();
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
        let s = crate::model::damping::parse(&text).map_err(|e| e.to_string())?;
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
    let s = crate::model::damping::parse(&text).unwrap();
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

const CM_MODEL: &str = include_str!("../../../../../examples/assembly/aigo-control-mass.toml");
const CM_DAMPING: &str =
    include_str!("../../../../../examples/electrostatic/aigo_damping_control_mass.toml");
const G: f64 = 9.81;

fn cm_system() -> (
    DampingSpec,
    DampingSystem,
    crate::model::assembly::LoadedModel,
) {
    let s = crate::model::damping::parse(CM_DAMPING).unwrap();
    let loaded = crate::model::assembly::load_model(CM_MODEL).unwrap();
    let sys = DampingSystem::from_assembly(&loaded.assembly, &s).unwrap();
    (s, sys, loaded)
}

/// Lower root of the compound pendulum of the pitch plane: a rigid body
/// (mass `m`, inertia `i` about its centre of mass) hung by a wire of
/// length `l` whose effective pivot is `d` above the centre of mass:
/// `w^4 I l - w^2 g (I + m d (d + l)) + m g^2 d = 0` (Lagrangian of the
/// wire angle and the body angle).
fn compound_pendulum_hz(m: f64, i: f64, d: f64, l: f64) -> f64 {
    let (a, b, c) = (i * l, -G * (i + m * d * (d + l)), m * G * G * d);
    let w2 = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    w2.sqrt() / TWO_PI
}

/// The flexure length `sqrt(E I_w / T)` of the example's wire (0.6 mm
/// C85 steel, E = 212 GPa in data/materials.toml) under tension `t`.
fn wire_lambda(t: f64) -> f64 {
    let iw = PI * 0.6e-3_f64.powi(4) / 64.0;
    (212e9 * iw / t).sqrt()
}

/// The control mass of examples/assembly/aigo-control-mass.toml is a
/// compound pendulum (the example's comment derives its 4.81 mm suspension
/// height from this closed form).
///
/// - The CM alone (the example's CM and wire, the TM removed): the model's
///   pitch mode equals the two-DOF closed form with the pivot at the
///   wire's flexure point, lambda = sqrt(E I_w / T) above the clamp, and the
///   wire shortened by 2 lambda. That picture of a tensioned clamped wire is
///   exact to O(lambda / l) = 2e-3 in the bending share (~30 %) of the
///   pitch stiffness: below 1e-3 in w^2; tolerance 1e-3 on the frequency.
/// - With the TM hung from the CM: the closed form with the TM as a point
///   load at the clamp height plus its own pitch inertia (it follows the
///   slow CM quasi-statically). The TM's relative pendulum (~1 Hz) lags by
///   (0.21 / 1)^2 ~ 4 % of its 12 % share of the mass, so about 0.5 % in
///   w^2: tolerance 1 % on the frequency. And the tuned mode is the
///   thesis's 0.21 Hz (sec. 6.4.3) to 1 %.
#[test]
fn control_mass_pitch_is_the_compound_pendulum() {
    let lumped_pitch = |text: &str| -> (f64, crate::assembly::Assembly) {
        let asm = crate::model::assembly::load_model(text).unwrap().assembly;
        let modes = asm.lumped().unwrap().modes().unwrap();
        let p = modes
            .iter()
            .find(|m| m.body == "cm" && m.dof == crate::modes::Dof::P)
            .unwrap()
            .frequency_hz;
        (p, asm)
    };
    // The CM alone: drop the TM body, the ribbons and the readout.
    let section = |name: &str| -> &str {
        let i = CM_MODEL.find(name).unwrap();
        let j = CM_MODEL[i + 1..]
            .find("\n[")
            .map_or(CM_MODEL.len(), |j| i + 1 + j);
        &CM_MODEL[i..j]
    };
    let alone = format!(
        "{}\n{}\n{}\n",
        section("[model]"),
        section("[[body]]\nname = \"cm\""),
        section("[[element]]\nname = \"wire\"")
    );
    let (f_alone, asm) = lumped_pitch(&alone);
    let cm = &asm.bodies()[asm.body_index("cm").unwrap()];
    let (m, i_y) = (cm.mass_kg, cm.inertia_kg_m2[1][1]);
    assert_relative_eq!(m, 30.0, max_relative = 1e-12);
    assert_relative_eq!(i_y, 1.2, max_relative = 1e-12);
    // Clamp 4.81 mm above the centre of mass; wire 1 m.
    let (d, l) = (0.3 - cm.position_m[2], 1.0);
    assert_relative_eq!(d, 4.81e-3, max_relative = 1e-9);
    let lam = wire_lambda(m * G);
    let want = compound_pendulum_hz(m, i_y, d + lam, l - 2.0 * lam);
    assert_relative_eq!(f_alone, want, max_relative = 1e-3);
    // The same CM with a rigid pivot (no flexure, lambda = 0) is 10 %
    // lower: the closed form is not blind to the wire's bending.
    assert!(compound_pendulum_hz(m, i_y, d, l) < 0.9 * f_alone);

    // With the TM.
    let (f_full, asm) = lumped_pitch(CM_MODEL);
    let tm = &asm.bodies()[asm.body_index("tm").unwrap()];
    let (mt, it) = (tm.mass_kg, tm.inertia_kg_m2[1][1]);
    let mm = m + mt;
    let lam = wire_lambda(mm * G);
    let dp = (m * (d + lam) + mt * lam) / mm;
    let inertia = i_y + it + m * (d + lam - dp).powi(2) + mt * (lam - dp).powi(2);
    let want = compound_pendulum_hz(mm, inertia, dp, l - 2.0 * lam);
    assert_relative_eq!(f_full, want, max_relative = 0.01);
    assert_relative_eq!(f_full, 0.21, max_relative = 0.01);
}

/// With the plate on the CM, a pure CM motion (x a, pitch theta, yaw psi
/// about its centre of mass) changes the gap of quadrant q by
/// -(a + (z_q - z_cm) theta - (y_q - y_cm) psi): the lever arms from the
/// CM centre (0.29519 m above the TM centre) to the quadrant centres
/// (+-38.9 mm about the TM centre). The relative x output of the loop's
/// state space reads the same combination at the TM centre.
#[test]
fn cage_gap_is_the_lever_arm_combination() {
    let (_, sys, _) = cm_system();
    let cage = sys.cage.as_ref().unwrap();
    assert_eq!(cage.name, "cm");
    let z_cm = 0.3 - 4.81e-3;
    let a_q = 0.055 / 2f64.sqrt();
    // Quadrant order (+y +z), (-y +z), (-y -z), (+y -z).
    let yz = [(a_q, a_q), (-a_q, a_q), (-a_q, -a_q), (a_q, -a_q)];
    let (a, theta, psi) = (1e-6, 2e-6, -3e-6);
    let gc = sys.cage_geometry().unwrap();
    for (q, (y, z)) in yz.iter().enumerate() {
        let x_cm = [a, 0.0, 0.0, 0.0, theta, psi];
        let gap: f64 = -(0..6).map(|k| gc[q][k] * x_cm[k]).sum::<f64>();
        let want = -(a + (z - z_cm) * theta - y * psi);
        assert_relative_eq!(gap, want, max_relative = 1e-9);
    }
    // The relative L output for the same CM state (TM at rest).
    let lti = sys.closed_loop(0.0, &[1.0; 4], &[1.0; 4]).unwrap();
    let mut x = vec![0.0; lti.a.rows];
    x[cage.offset] = a;
    x[cage.offset + 4] = theta;
    x[cage.offset + 5] = psi;
    let out = |o: usize| (0..x.len()).map(|i| lti.c[(o, i)] * x[i]).sum::<f64>();
    assert_relative_eq!(out(0), -(a - z_cm * theta), max_relative = 1e-9);
    assert_relative_eq!(out(1), -theta, max_relative = 1e-12);
    assert_relative_eq!(out(2), -psi, max_relative = 1e-12);
    // The example's air forces act on the cage body: with the plate on
    // the ground they are refused, naming the field.
    let ground =
        crate::model::damping::parse(&CM_DAMPING.replace("cage = \"cm\"", "cage = \"ground\""))
            .unwrap();
    let loaded = crate::model::assembly::load_model(CM_MODEL).unwrap();
    let e = DampingSystem::from_assembly(&loaded.assembly, &ground).unwrap_err();
    assert!(e.to_string().contains("noise.cage_force"), "{e}");
}

/// The actuator force reacts on the cage: for a unit force of each
/// quadrant the generalised forces on TM and CM (M times the accelerations
/// the closed-loop A gives per lag state) carry no net momentum: the x
/// forces cancel, and so do the pitch and yaw moments about a common point
/// (each body's torque plus its centre's lever times its force).
#[test]
fn actuator_reaction_conserves_momentum() {
    let (_, sys, _) = cm_system();
    let n = sys.lumped.n;
    let lti = sys.closed_loop(1.0, &[1.0; 4], &[1.0; 4]).unwrap();
    let lag0 = lti.a.rows - 4;
    let (o, c) = (sys.offset, sys.cage.as_ref().unwrap().offset);
    let (pt, pc) = (sys.body_position_m, sys.cage.as_ref().unwrap().position_m);
    for q in 0..4 {
        let force: Vec<f64> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|k| sys.lumped.m[i * n + k] * lti.a[(n + k, lag0 + q)])
                    .sum()
            })
            .collect();
        // A unit quadrant force pushes the TM by +1 N along x.
        assert_relative_eq!(force[o], 1.0, max_relative = 1e-9);
        assert!((force[o] + force[c]).abs() < 1e-9, "{q}: {force:?}");
        // Moments about the origin: tau_y + z F_x, tau_z - y F_x.
        let my = force[o + 4] + pt[2] * force[o] + force[c + 4] + pc[2] * force[c];
        let mz = force[o + 5] - pt[1] * force[o] + force[c + 5] - pc[1] * force[c];
        assert!(my.abs() < 1e-9 && mz.abs() < 1e-9, "{q}: {my} {mz}");
        // The CM does feel a torque (the plate is 0.3 m below its centre).
        assert!(force[c + 4].abs() > 0.25);
        // No other coordinate is pushed.
        for (i, f) in force.iter().enumerate() {
            if ![o, o + 4, o + 5, c, c + 4, c + 5].contains(&i) {
                assert!(f.abs() < 1e-9, "{q}: coordinate {i}: {f}");
            }
        }
    }
}

/// Fig. 6.16: with the CM free, the largest peak of the undamped TM x
/// spectrum (relative to the CM) is the CM pitch mode, here 0.210 Hz, to
/// 2 % (the grid resolves each peak to a quarter of its bandwidth,
/// f / (4 Q) = 0.25 %). The closed loop is stable, damps every mode the
/// sensors see (CM pitch, TM x, pitch and yaw) to under a tenth of its Q,
/// and lowers the spectrum at the CM pitch peak by over 10x.
#[test]
fn control_mass_example_peaks_at_cm_pitch_and_is_damped() {
    let (s, sys, _) = cm_system();
    let modes = sys
        .mode_q(&s.quadrants.sensor_gain, &s.quadrants.actuator_gain, 200)
        .unwrap();
    let cm_p = modes.iter().find(|m| m.dof == "cm.P").unwrap();
    let freq = sys.grid(&s.spectrum);
    let sp = sys.spectra(&s, &freq).unwrap();
    let (k, _) = sp.open[0]
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap();
    assert_relative_eq!(freq[k], cm_p.frequency_open_hz, max_relative = 0.02);
    assert!(sp.closed[0][k] < 0.1 * sp.open[0][k]);
    for m in &modes {
        if ["cm.P", "L", "P", "Y"].contains(&m.dof.as_str()) {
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
    for m in sys.margins(&freq).unwrap() {
        assert_eq!(m.stable, Some(true), "{m:?}");
    }
}

/// The LRC circuit of thesis sec. 6.3.1 at resonance with series loss only
/// gives S = g k V^2 Q^2 |C'| / (2 C) (the closed form of sensor.rs's
/// `sensitivity_at_resonance_matches_closed_form`, to the same 1e-4 of its
/// numeric dV/dC); with the thesis's circuit (3 mH, 5 Vpp, MPY634,
/// 5.4 Mohm, 25 pF, -6e-10 F/m at 3 mm) and the example's assumed coil
/// loss, S lies in the measured 8000-20000 V/m (sec. 6.3.3), and the damping
/// system uses it.
#[test]
fn lrc_sensitivity_matches_closed_form_and_thesis_range() {
    let (s, sys, _) = cm_system();
    let lrc = s.sensor.lrc.clone().unwrap();
    let s_ex = lrc.sensitivity().unwrap();
    assert!((8000.0..=20000.0).contains(&s_ex), "{s_ex}");
    assert_eq!(sys.sensitivity, s_ex);
    let mut bare = lrc.clone();
    bare.load_resistance = None;
    let c: f64 = 25e-12;
    let w0 = 1.0 / (3e-3 * c).sqrt();
    let q = 1.0 / (w0 * 250.0 * c);
    let want = 0.1 * 2.5 * 2.5 * q * q / (2.0 * c) * 6e-10;
    assert_relative_eq!(bare.sensitivity().unwrap(), want, max_relative = 1e-4);
    // Detuned by 1 % the sensitivity drops (the pump sits at resonance).
    bare.pump_frequency = Some(Frequency::new(1.01 * w0 / TWO_PI));
    assert!(bare.sensitivity().unwrap() < 0.5 * want);
    // Exactly one of sensitivity and [sensor.lrc].
    let both = CM_DAMPING.replace("[sensor]\n", "[sensor]\nsensitivity = \"8000 V/m\"\n");
    let e = crate::model::damping::parse(&both)
        .unwrap()
        .sensor
        .nominal_sensitivity()
        .unwrap_err()
        .to_string();
    assert!(e.contains("sensor.sensitivity") && e.contains("lrc"), "{e}");
    let i = CM_DAMPING.find("\n[sensor.lrc]\n").unwrap();
    let j = CM_DAMPING.find("\n[actuator]\n").unwrap();
    let neither = format!("{}{}", &CM_DAMPING[..i], &CM_DAMPING[j..]);
    let e = crate::model::damping::parse(&neither)
        .unwrap()
        .sensor
        .nominal_sensitivity()
        .unwrap_err()
        .to_string();
    assert!(e.contains("sensor.sensitivity"), "{e}");
    let bad = CM_DAMPING.replace("inductance = \"3 mH\"", "inductance = \"0 mH\"");
    let e = crate::model::damping::parse(&bad)
        .unwrap()
        .sensor
        .nominal_sensitivity()
        .unwrap_err()
        .to_string();
    assert!(e.contains("sensor.lrc.inductance"), "{e}");
}

/// `cage = "ground"` is the default: the AIGO example gives the same
/// report, bit for bit, with it and without it; an unknown cage body or the
/// damped body itself is an error naming `cage`.
#[test]
fn cage_ground_is_the_default_and_bad_cages_are_errors() {
    let text = include_str!("../../../../../examples/electrostatic/aigo_damping.toml");
    let model = include_str!("../../../../../examples/assembly/aigo.toml");
    let asm = crate::model::assembly::load_model(model).unwrap().assembly;
    let run = |t: &str| {
        let s = crate::model::damping::parse(t).unwrap();
        DampingSystem::from_assembly(&asm, &s)
            .unwrap()
            .analyse(&s)
            .unwrap()
    };
    let with = text.replace("body = \"tm\"", "body = \"tm\"\ncage = \"ground\"");
    assert!(with.contains("cage = \"ground\""));
    assert_eq!(run(text), run(&with));
    let (_, _, loaded) = cm_system();
    for (cage, msg) in [("nope", "no such body"), ("tm", "another body")] {
        let s = crate::model::damping::parse(
            &CM_DAMPING.replace("cage = \"cm\"", &format!("cage = \"{cage}\"")),
        )
        .unwrap();
        let e = DampingSystem::from_assembly(&loaded.assembly, &s)
            .unwrap_err()
            .to_string();
        assert!(e.contains("cage") && e.contains(msg), "{e}");
    }
    // A cage body needs the assembly (or new_with_cage).
    let s = crate::model::damping::parse(CM_DAMPING).unwrap();
    assert!(DampingSystem::new(toy_plant(), 0, [0.0; 3], &s)
        .unwrap_err()
        .to_string()
        .contains("cage"));
}
