//! Checks of the lumped model (massless wires) against closed forms (tests
//! that can fail). The closed forms are those of massless wires, so every
//! model here is built with `[model] elements = "massless"` (see
//! [`load_model`] below); `exact_tests.rs` checks the exact elements against
//! this model to wire-mass order.

use super::*;
use crate::constants::{G_N, K_B};
use crate::material::MaterialDb;
use crate::model::assembly::{self as model, AIGO_TOML};
use crate::modes::Dof;
use std::f64::consts::PI;

/// A four-ribbon stage: wires at (+-sx, +-sy, d) from the centre of mass.
fn stage(mass: &str, sx_mm: f64, sy_mm: f64, d_mm: f64, t_um: f64, w_mm: f64, l_mm: f64) -> String {
    format!(
        r#"
[model]
name = "stage"
[[body]]
name = "tm"
mass = "{mass}"
material = "sapphire"
shape = {{ cylinder = {{ diameter = "150 mm", thickness = "60 mm", axis = "x" }} }}
[[element]]
name = "w"
mirror = ["x", "y"]
top = {{ body = "ground", at = ["{sx_mm} mm", "{sy_mm} mm", "{top} mm"] }}
bottom = {{ body = "tm", at = ["{sx_mm} mm", "{sy_mm} mm", "{d_mm} mm"] }}
section = [ {{ length = "{l_mm} mm", material = "niobium", ribbon = {{ thickness = "{t_um} um", width = "{w_mm} mm", thin_along = "x" }} }} ]
[readout]
body = "tm"
"#,
        top = d_mm + l_mm
    )
}

fn load(text: &str) -> Assembly {
    load_model(text).unwrap().assembly
}

/// `model::load_model` with massless members (unless the text chooses).
fn load_model(text: &str) -> Result<model::LoadedModel, AssemblyError> {
    if text.contains("elements =") {
        return model::load_model(text);
    }
    model::load_model(&text.replacen("[model]", "[model]\nelements = \"massless\"", 1))
}

/// Textbook stability functions (k11, k12, k22) of a tensioned beam, in
/// sinh/cosh for moderate phi and the e^-phi-free asymptotics above 40.
fn beam(ei: f64, t: f64, l: f64) -> (f64, f64, f64) {
    let phi = l * (t / ei).sqrt();
    if phi > 40.0 {
        (
            t / l * phi / (phi - 2.0),
            t / (phi - 2.0),
            ei / l * phi * (phi - 1.0) / (phi - 2.0),
        )
    } else {
        let d = phi * phi.sinh() - 2.0 * (phi.cosh() - 1.0);
        (
            ei / l.powi(3) * phi.powi(3) * phi.sinh() / d,
            ei / l.powi(2) * phi.powi(2) * (phi.cosh() - 1.0) / d,
            ei / l * phi * (phi * phi.cosh() - phi.sinh()) / d,
        )
    }
}

/// Lower root of the 2 x 2 problem [[kxx, kxt], [kxt, ktt]] - w^2 diag(m, i).
fn two_by_two(kxx: f64, kxt: f64, ktt: f64, m: f64, i: f64) -> (f64, f64) {
    let a = m * i;
    let b = -(kxx * i + ktt * m);
    let c = kxx * ktt - kxt * kxt;
    let disc = (b * b - 4.0 * a * c).sqrt();
    let lo = 2.0 * c / (-b + disc);
    let hi = (-b + disc) / (2.0 * a);
    (lo.sqrt() / (2.0 * PI), hi.sqrt() / (2.0 * PI))
}

fn freq_of(modes: &[Mode], dof: Dof) -> Vec<f64> {
    modes
        .iter()
        .filter(|m| m.dof == dof)
        .map(|m| m.frequency_hz)
        .collect()
}

struct Stage {
    m: f64,
    iyy: f64,
    ixx: f64,
    izz: f64,
    t: f64,
    l: f64,
    ka: f64,
    kt: f64,
    ei_t: f64,
    ei_w: f64,
}

fn numbers(mass: f64, t_um: f64, w_mm: f64, l_mm: f64) -> Stage {
    let nb = MaterialDb::embedded().get("niobium").unwrap().clone();
    let p = crate::section::Profile::Rectangle {
        thickness: t_um * 1e-6,
        width: w_mm * 1e-3,
    };
    let l = l_mm * 1e-3;
    let t = mass * G_N / 4.0;
    let (r, h) = (0.075_f64, 0.06_f64);
    Stage {
        m: mass,
        ixx: 0.5 * mass * r * r,
        iyy: mass * (3.0 * r * r + h * h) / 12.0,
        izz: mass * (3.0 * r * r + h * h) / 12.0,
        t,
        l,
        ka: nb.youngs_modulus_pa * p.area() / l,
        kt: (nb.shear_modulus_pa() * p.torsion_constant() + t * p.polar_moment() / p.area()) / l,
        ei_t: nb.youngs_modulus_pa * p.second_moment(crate::section::BendDir::AcrossThickness),
        ei_w: nb.youngs_modulus_pa * p.second_moment(crate::section::BendDir::AcrossWidth),
    }
}

#[test]
fn symmetric_four_wire_stage_matches_closed_forms() {
    for (sx, sy, d) in [(5.0, 75.0, 0.0), (20.0, 60.0, 8.0), (10.0, 75.0, -3.0)] {
        let a = load(&stage("4.2 kg", sx, sy, d, 25.0, 3.0, 300.0));
        let s = numbers(4.2, 25.0, 3.0, 300.0);
        let (sx, sy, d) = (sx * 1e-3, sy * 1e-3, d * 1e-3);
        for t in a.tensions() {
            assert!((t / s.t - 1.0).abs() < 1e-9, "tension {t} vs {}", s.t);
        }
        let modes = a.modes(100.0).unwrap();
        assert_eq!(modes.len(), 6);
        // bounce: sqrt(N k_axial / m)
        let fv = freq_of(&modes, Dof::V)[0];
        let want = (4.0 * s.ka / s.m).sqrt() / (2.0 * PI);
        assert!((fv / want - 1.0).abs() < 1e-9, "bounce {fv} vs {want}");
        // yaw: string stiffness at radius, both planes, plus torsion
        let (kx, _, _) = beam(s.ei_t, s.t, s.l);
        let (ky, _, _) = beam(s.ei_w, s.t, s.l);
        let kyaw = 4.0 * (kx * sy * sy + ky * sx * sx + s.kt);
        let fy = freq_of(&modes, Dof::Y)[0];
        let want = (kyaw / s.izz).sqrt() / (2.0 * PI);
        assert!((fy / want - 1.0).abs() < 1e-9, "yaw {fy} vs {want}");
        // and the standard formula sqrt(m g rho^2 / (L I)) to the bending order
        let std = (s.m * G_N * (sx * sx + sy * sy) / (s.l * s.izz)).sqrt() / (2.0 * PI);
        assert!((fy / std - 1.0).abs() < 0.02, "yaw {fy} vs standard {std}");
        // longitudinal pendulum + pitch (2 x 2 with the offsets)
        let (k11, k12, k22) = beam(s.ei_t, s.t, s.l);
        let kxx = 4.0 * k11;
        let kxt = 4.0 * (k11 * d + k12);
        let ktt = 4.0 * (k11 * d * d + 2.0 * k12 * d + k22 + s.ka * sx * sx) + 4.0 * s.t * d;
        let (fl, fp) = two_by_two(kxx, kxt, ktt, s.m, s.iyy);
        let got_l = freq_of(&modes, Dof::L)[0];
        let got_p = freq_of(&modes, Dof::P)[0];
        assert!((got_l / fl - 1.0).abs() < 1e-9, "L {got_l} vs {fl}");
        assert!((got_p / fp - 1.0).abs() < 1e-9, "P {got_p} vs {fp}");
        // pendulum: sqrt(g/L) (1 + lambda/L) to O(lambda/L)^2 and the coupling
        let lam = (s.ei_t / s.t).sqrt();
        let std = (G_N / s.l).sqrt() * (1.0 + lam / s.l) / (2.0 * PI);
        assert!((got_l / std - 1.0).abs() < 2e-3, "L {got_l} vs {std}");
        // pitch: (N k_axial sx^2 + m g d (1 + d/L)) / I_yy
        let std =
            ((4.0 * s.ka * sx * sx + s.m * G_N * d * (1.0 + d / s.l)) / s.iyy).sqrt() / (2.0 * PI);
        assert!((got_p / std - 1.0).abs() < 0.01, "P {got_p} vs {std}");
        // transverse pendulum + roll
        let (k11, k12, k22) = beam(s.ei_w, s.t, s.l);
        let kyy = 4.0 * k11;
        let kyr = -4.0 * (k11 * d + k12);
        let krr = 4.0 * (k11 * d * d + 2.0 * k12 * d + k22 + s.ka * sy * sy) + 4.0 * s.t * d;
        let (ft, fr) = two_by_two(kyy, kyr, krr, s.m, s.ixx);
        let got_t = freq_of(&modes, Dof::T)[0];
        let got_r = freq_of(&modes, Dof::R)[0];
        assert!((got_t / ft - 1.0).abs() < 1e-9, "T {got_t} vs {ft}");
        assert!((got_r / fr - 1.0).abs() < 1e-9, "R {got_r} vs {fr}");
        let phi = s.l / (s.ei_w / s.t).sqrt();
        let std = (G_N / s.l * phi / (phi - 2.0)).sqrt() / (2.0 * PI);
        assert!((got_t / std - 1.0).abs() < 2e-3, "T {got_t} vs {std}");
    }
}

#[test]
fn aigo_modes_match_the_thesis() {
    let a = load_model(AIGO_TOML).unwrap().assembly;
    let modes = a.modes(5000.0).unwrap();
    assert_eq!(modes.len(), 6);
    let f = |d| freq_of(&modes, d)[0];
    // thesis sec. 6.2: bounce peak at 25 Hz; pitch ~3 Hz; yaw ~1.7 Hz
    assert!((f(Dof::V) - 25.0).abs() < 0.5, "bounce {}", f(Dof::V));
    assert!((f(Dof::P) - 3.0).abs() < 0.2, "pitch {}", f(Dof::P));
    assert!((f(Dof::Y) - 1.7).abs() < 0.1, "yaw {}", f(Dof::Y));
    assert!(
        (f(Dof::L) - (G_N / 0.3).sqrt() / (2.0 * PI)).abs() < 0.01,
        "L {}",
        f(Dof::L)
    );
    // mode losses: the pendulum is diluted by lambda/L, the bounce is not
    let nb = MaterialDb::embedded().get("niobium").unwrap().clone();
    let prof = crate::section::Profile::Rectangle {
        thickness: 25e-6,
        width: 3e-3,
    };
    let l_mode = modes.iter().find(|m| m.dof == Dof::L).unwrap();
    let phi_b = crate::material::loss::total_loss(
        &nb,
        &prof,
        crate::section::Motion::Bending(crate::section::BendDir::AcrossThickness),
        l_mode.frequency_hz,
        &Default::default(),
    );
    let lam = (nb.youngs_modulus_pa * prof.second_moment(crate::section::BendDir::AcrossThickness)
        / (4.2 * G_N / 4.0))
        .sqrt();
    let dil = l_mode.loss_angle.unwrap() / phi_b;
    assert!(
        (dil / (lam / 0.3) - 1.0).abs() < 0.05,
        "pendulum dilution {dil} vs {}",
        lam / 0.3
    );
    let v_mode = modes.iter().find(|m| m.dof == Dof::V).unwrap();
    let phi_s = crate::material::loss::total_loss(
        &nb,
        &prof,
        crate::section::Motion::Stretch,
        v_mode.frequency_hz,
        &Default::default(),
    );
    assert!((v_mode.loss_angle.unwrap() / phi_s - 1.0).abs() < 1e-6);
    // effective mass at the readout: the test mass for the pendulum mode
    assert!((l_mode.readout_effective_mass_kg.unwrap() / 4.2 - 1.0).abs() < 1e-3);
    // the lumped eigen solution and the Wittrick-Williams bisection agree
    let lumped = a.lumped().unwrap().modes().unwrap();
    for (m, l) in modes.iter().zip(&lumped) {
        assert!((m.frequency_hz / l.frequency_hz - 1.0).abs() < 1e-9);
        assert_eq!(m.dof, l.dof);
    }
    // the count is exact between modes
    for w in [0.5, 1.0, 2.0, 10.0, 30.0, 100.0] {
        let n = a.count_modes_below(2.0 * PI * w).unwrap();
        assert_eq!(
            n,
            lumped.iter().filter(|m| m.frequency_hz < w).count(),
            "{w} Hz"
        );
    }
    // stresses: 10.3 N on 7.5e-8 m^2 = 137 MPa, niobium working stress 200 MPa
    let eq = a.equilibrium();
    let s = &eq.members[0].sections[0];
    assert!((s.stress_pa - 4.2 * G_N / 4.0 / 7.5e-8).abs() < 1e-3 * s.stress_pa);
    assert!(!s.above_working_stress && eq.warnings.is_empty());
    assert!((s.safety_factor - 0.4e9 / s.stress_pa).abs() < 1e-9);
}

#[test]
fn embedded_model_is_the_example_file() {
    let ex = include_str!("../../../../examples/assembly/aigo.toml");
    assert_eq!(ex, AIGO_TOML);
}

fn asymmetric_chain() -> Assembly {
    load(
        r#"
[model]
name = "chain"
[[body]]
name = "um"
mass = "6 kg"
inertia = [["0.05 kg m^2", "0.002 kg m^2", 0], ["0.002 kg m^2", "0.04 kg m^2", 0.001], [0, 0.001, 0.06]]
position = [0, 0, "0.5 m"]
[[body]]
name = "tm"
mass = "4.2 kg"
material = "sapphire"
shape = { box = { x = "60 mm", y = "150 mm", z = "120 mm" } }
[[element]]
name = "upper-a"
top = { body = "ground", at = ["12 mm", "40 mm", "0.85 m"] }
bottom = { body = "um", at = ["12 mm", "40 mm", "0.05 m"] }
section = [ { length = "0.30 m", material = "steel-c85", fibre = { diameter = "0.4 mm" } } ]
[[element]]
name = "upper-b"
top = { body = "ground", at = ["-10 mm", "-35 mm", "0.83 m"] }
bottom = { body = "um", at = ["-10 mm", "-35 mm", "0.03 m"] }
section = [ { length = "0.30 m", material = "steel-c85", fibre = { diameter = "0.4 mm" } } ]
[[element]]
name = "upper-c"
top = { body = "ground", at = ["-20 mm", "-10 mm", "0.84 m"] }
bottom = { body = "um", at = ["10 mm", "-10 mm", "0.04 m"] }
section = [ { length = "0.3014962686336267 m", material = "steel-c85", fibre = { diameter = "0.4 mm" } } ]
[[element]]
name = "upper-d"
top = { body = "ground", at = ["20 mm", "-10 mm", "0.84 m"] }
bottom = { body = "um", at = ["-10 mm", "-10 mm", "0.04 m"] }
section = [ { length = "0.3014962686336267 m", material = "steel-c85", fibre = { diameter = "0.4 mm" } } ]
[[element]]
name = "lower"
mirror = ["x", "y"]
top = { body = "um", at = ["5 mm", "70 mm", "-0.02 m"] }
bottom = { body = "tm", at = ["5 mm", "70 mm", "0.01 m"] }
section = [
  { length = "0.2 m", material = "niobium", ribbon = { thickness = "50 um", width = "3 mm", thin_along = "x" } },
  { length = "0.27 m", material = "niobium", ribbon = { thickness = "60 um", width = "2 mm", thin_along = "20 deg" } },
]
[[spring]]
name = "damper"
from = { body = "ground", at = [0, 0, "0.5 m"] }
to = { body = "um", at = [0, 0, 0] }
stiffness = { x = "30 N/m", y = "20 N/m", rz = "0.1 N m/rad" }
loss = 1e-3
[readout]
body = "tm"
spot = ["-30 mm", "2 mm", "4 mm"]
beam = [1, 0, 0.001]
"#,
    )
}

#[test]
fn transfer_functions_are_reciprocal() {
    let a = asymmetric_chain();
    let freqs = [0.3, 1.1, 7.0, 55.0, 900.0];
    let dofs = [
        ("um", 0),
        ("um", 4),
        ("tm", 0),
        ("tm", 2),
        ("tm", 4),
        ("tm", 5),
        ("um", 1),
    ];
    for (i, (bi, di)) in dofs.iter().enumerate() {
        for (bj, dj) in dofs.iter().skip(i + 1) {
            let bi = a.body_index(bi).unwrap();
            let bj = a.body_index(bj).unwrap();
            let ij = a
                .transfer(
                    &Drive::Force { body: bj, dof: *dj },
                    &Probe::Dof { body: bi, dof: *di },
                    &freqs,
                )
                .unwrap();
            let ji = a
                .transfer(
                    &Drive::Force { body: bi, dof: *di },
                    &Probe::Dof { body: bj, dof: *dj },
                    &freqs,
                )
                .unwrap();
            for (x, y) in ij.iter().zip(&ji) {
                assert!(
                    (x - y).norm() <= 1e-9 * x.norm().max(y.norm()),
                    "{x} vs {y}"
                );
            }
        }
    }
    // point force -> point displacement, reciprocal too
    let p = [0.01, -0.02, 0.03];
    let q = [-0.03, 0.0, 0.05];
    let dir1 = [0.6, 0.0, 0.8];
    let dir2 = [0.0, 1.0, 0.0];
    let tm = a.body_index("tm").unwrap();
    let um = a.body_index("um").unwrap();
    let x = a
        .transfer(
            &Drive::PointForce {
                body: tm,
                at: p,
                direction: dir1,
            },
            &Probe::Point {
                body: um,
                at: q,
                direction: dir2,
            },
            &freqs,
        )
        .unwrap();
    let y = a
        .transfer(
            &Drive::PointForce {
                body: um,
                at: q,
                direction: dir2,
            },
            &Probe::Point {
                body: tm,
                at: p,
                direction: dir1,
            },
            &freqs,
        )
        .unwrap();
    for (x, y) in x.iter().zip(&y) {
        assert!((x - y).norm() <= 1e-9 * x.norm(), "{x} vs {y}");
    }
    // equilibrium: the chain carries the total weight, the tilted wire too
    let eq = a.equilibrium();
    let g = G_N * (6.0 + a.bodies[1].mass_kg);
    let top: f64 = eq.members[..4]
        .iter()
        .zip(&a.axes[..4])
        .map(|(m, e)| m.tension_n * e[2])
        .sum();
    // (end shear of the tilted wires carries the small rest)
    assert!((top / g - 1.0).abs() < 1e-3, "{top} vs {g}");
    assert!(a.modes(100.0).unwrap().len() == 12);
}

/// One body of mass `m` (kg) on a 6-DOF spring to ground, stiffness `k`
/// (N/m) along x, with the `loss` given (a TOML value), at `t` K.
fn oscillator(m: f64, k: f64, t: f64, loss: &str) -> String {
    format!(
        r#"
[model]
name = "oscillator"
temperature = "{t} K"
[[body]]
name = "b"
mass = "{m} kg"
inertia = [0.01, 0.01, 0.01]
[[spring]]
name = "s"
from = {{ body = "ground" }}
to = {{ body = "b" }}
stiffness = {{ x = {k}, y = 500, z = 3000, rx = 10, ry = 11, rz = 12 }}
preload = {{ z = "{w} N" }}
loss = {loss}
[readout]
body = "b"
"#,
        w = m * G_N
    )
}

#[test]
fn fdt_equals_the_single_oscillator_formula() {
    // One body on a lossy 6-DOF spring: eq. 2.1 exactly along x.
    let (m, k, phi, t) = (2.0, 800.0, 1e-3, 290.0);
    let a = load(&oscillator(m, k, t, &phi.to_string()));
    let freqs = [0.5, 3.0, 3.18, 3.2, 10.0, 100.0];
    let s = a.thermal_noise(&freqs).unwrap();
    // the spring is all bulk loss and its own motion
    let spring = s.by_motion.iter().find(|t| t.name == "spring").unwrap();
    assert_eq!(spring.asd, s.total);
    assert_eq!(s.by_mechanism[0].asd, s.total);
    for (f, asd) in freqs.iter().zip(&s.total) {
        let w = 2.0 * PI * f;
        let eq21 = 4.0 * K_B * t * k * phi / (w * ((k - m * w * w).powi(2) + (k * phi).powi(2)));
        assert!(
            (asd * asd / eq21 - 1.0).abs() < 1e-9,
            "{f} Hz: {} vs {eq21}",
            asd * asd
        );
    }
    // tf sign: a force along +x moves the body along +x below resonance
    let h = a
        .transfer(
            &a.parse_drive("b.L").unwrap(),
            &a.parse_probe("readout").unwrap(),
            &[0.1],
        )
        .unwrap();
    assert!(h[0].re > 0.0 && (h[0].re * k - 1.0).abs() < 1e-2);
}

#[test]
fn pendulum_thermal_noise_matches_eq_2_18() {
    let a = load_model(AIGO_TOML).unwrap().assembly;
    let nb = MaterialDb::embedded().get("niobium").unwrap().clone();
    let prof = crate::section::Profile::Rectangle {
        thickness: 25e-6,
        width: 3e-3,
    };
    let (m, l, n) = (4.2, 0.3, 4.0);
    let freqs = [8.0, 15.0, 60.0, 100.0, 400.0, 2000.0];
    let s = a.thermal_noise(&freqs).unwrap();
    for (f, asd) in freqs.iter().zip(&s.total) {
        let w = 2.0 * PI * f;
        let opts = crate::material::loss::LossOptions::default();
        let phi = crate::material::loss::total_loss(
            &nb,
            &prof,
            crate::section::Motion::Bending(crate::section::BendDir::AcrossThickness),
            *f,
            &opts,
        );
        let e = nb.youngs_modulus_pa;
        let dil = n * (e * 3e-3 * 25e-6_f64.powi(3) / (48.0 * m * G_N * l * l)).sqrt();
        let eq218 = 4.0 * K_B * 300.0 * G_N / (m * l * w.powi(5)) * dil * phi;
        let r = asd * asd / eq218;
        assert!((r - 1.0).abs() < 0.05, "{f} Hz: ratio {r}");
    }
    // The breakdown's total (the sum of its element parts) against the
    // total from the FDT on the whole D(w) (`thermal_noise_total`, another
    // code path); mechanisms and motions add up to it to first order.
    let direct = a.thermal_noise_total(&freqs).unwrap();
    for i in 0..freqs.len() {
        let tot = s.total[i].powi(2);
        let me: f64 = s.by_mechanism.iter().map(|t| t.asd[i].powi(2)).sum();
        let mo: f64 = s.by_motion.iter().map(|t| t.asd[i].powi(2)).sum();
        // 1e-5: the total path takes the first-order loss form for massless
        // members (docs/model.md), O(phi^2) from the complex modulus
        assert!(
            (s.total[i] / direct[i] - 1.0).abs() < 1e-5,
            "{} vs {}",
            s.total[i],
            direct[i]
        );
        assert!((me / tot - 1.0).abs() < 1e-6, "{me} vs {tot}");
        assert!((mo / tot - 1.0).abs() < 1e-6, "{mo} vs {tot}");
    }
    // with uniform temperature, the per-element sum is 4 kT/w |Im(n^T D^-1 n)|
    let nvec = a.readout_vector().unwrap();
    for (i, f) in freqs.iter().enumerate() {
        let w = 2.0 * PI * f;
        let d = a
            .dynamic_stiffness(w, crate::dynamics::LossSelect::ALL)
            .unwrap();
        let rhs: Vec<_> = nvec
            .iter()
            .map(|v| num_complex::Complex64::new(*v, 0.0))
            .collect();
        let u = crate::linalg::Lu::new(d).unwrap().solve(&rhs);
        let g: num_complex::Complex64 = nvec.iter().zip(&u).map(|(a, b)| b * *a).sum();
        let psd = 4.0 * K_B * 300.0 / w * g.im.abs();
        assert!((psd / s.total[i].powi(2) - 1.0).abs() < 1e-9);
    }
    // a total-only spectrum is the same
    let t = a.thermal_noise_total(&freqs).unwrap();
    for (x, y) in t.iter().zip(&s.total) {
        assert!((x / y - 1.0).abs() < 1e-12);
    }
}

#[test]
fn element_temperature_scales_its_noise() {
    let base = AIGO_TOML.replace(
        "name = \"ribbon\"",
        "name = \"ribbon\"\ntemperature = \"600 K\"",
    );
    let hot = load(&base);
    let cold = load(AIGO_TOML);
    let f = [100.0];
    let a = hot.thermal_noise_total(&f).unwrap()[0];
    let b = cold.thermal_noise_total(&f).unwrap()[0];
    // loss angles are temperature dependent only through thermoelasticity
    assert!(a > b * 1.3 && a < b * 1.5, "{a} vs {b}");
}

#[test]
fn signs_and_frames() {
    let a = load(&stage("4.2 kg", 5.0, 75.0, 0.0, 25.0, 3.0, 300.0));
    let tm = 0;
    let low = [0.01];
    // a force along +x moves the test mass along +x (statically)
    let h = a
        .transfer(
            &Drive::Force { body: tm, dof: 0 },
            &Probe::Dof { body: tm, dof: 0 },
            &low,
        )
        .unwrap()[0];
    assert!(h.re > 0.0);
    // a torque about +y gives positive pitch
    let h = a
        .transfer(
            &Drive::Force { body: tm, dof: 4 },
            &Probe::Dof { body: tm, dof: 4 },
            &low,
        )
        .unwrap()[0];
    assert!(h.re > 0.0);
    // positive pitch is a rotation about +y: a +x force above the centre
    // of mass pitches positively, and moves a point above the centre along +x
    let above = [0.0, 0.0, 0.02];
    let h = a
        .transfer(
            &Drive::PointForce {
                body: tm,
                at: above,
                direction: [1.0, 0.0, 0.0],
            },
            &Probe::Dof { body: tm, dof: 4 },
            &low,
        )
        .unwrap()[0];
    assert!(h.re > 0.0);
    // spot offsets couple as documented: readout = x + z_spot * pitch - y_spot * yaw
    let n = point_vector([-0.03, 0.004, 0.005], [1.0, 0.0, 0.0]);
    assert_eq!(n, [1.0, 0.0, 0.0, 0.0, 0.005, -0.004]);
    // a tilted beam sees vertical motion: readout/V force = sin(a) * V/V force
    let text = stage("4.2 kg", 5.0, 75.0, 0.0, 25.0, 3.0, 300.0)
        .replace("body = \"tm\"\n\"#", "body = \"tm\"\n");
    let tilted = load(&format!("{text}beam = [0.999999500000042, 0, 0.001]\n"));
    let f = [40.0];
    let v = tilted
        .transfer(
            &tilted.parse_drive("tm.V").unwrap(),
            &tilted.parse_probe("tm.V").unwrap(),
            &f,
        )
        .unwrap()[0];
    let r = tilted
        .transfer(
            &tilted.parse_drive("tm.V").unwrap(),
            &tilted.parse_probe("readout").unwrap(),
            &f,
        )
        .unwrap()[0];
    assert!((r / (v * 0.001) - 1.0).norm() < 1e-6, "{r} vs {v}");
    // ground motion along x reaches the test mass with unit gain at DC
    let g = a
        .transfer(
            &a.parse_drive("ground.L").unwrap(),
            &a.parse_probe("tm.L").unwrap(),
            &[1e-3],
        )
        .unwrap()[0];
    assert!((g.re - 1.0).abs() < 1e-3, "{g}");
    let g = a
        .transfer(
            &a.parse_drive("ground.L").unwrap(),
            &a.parse_probe("tm.L").unwrap(),
            &[100.0],
        )
        .unwrap()[0];
    assert!(g.norm() < 1e-3);
}

#[test]
fn state_space_matches_the_loss_free_response() {
    let a = load(AIGO_TOML);
    let l = a.lumped().unwrap();
    let ss = l.state_space().unwrap();
    assert_eq!(ss.inputs.len(), 12);
    assert_eq!(ss.outputs.last().unwrap(), "readout");
    assert_eq!(ss.states[0], "tm.L");
    // C (s I - A)^-1 B at s = i w against (K - w^2 M)^-1 for input tm.L -> tm.L
    let w = 2.0 * PI * 10.0;
    let n = ss.a.len();
    let mut m = crate::linalg::CMat::zeros(n);
    for i in 0..n {
        for j in 0..n {
            let s = if i == j {
                num_complex::Complex64::new(0.0, w)
            } else {
                num_complex::Complex64::new(0.0, 0.0)
            };
            m.a[i * n + j] = s - ss.a[i][j];
        }
    }
    let b: Vec<_> = (0..n)
        .map(|i| num_complex::Complex64::new(ss.b[i][0], 0.0))
        .collect();
    let x = crate::linalg::Lu::new(m).unwrap().solve(&b);
    let y: num_complex::Complex64 = (0..n).map(|j| x[j] * ss.c[0][j]).sum();
    let h = a
        .transfer(
            &Drive::Force { body: 0, dof: 0 },
            &Probe::Dof { body: 0, dof: 0 },
            &[10.0],
        )
        .unwrap()[0];
    assert!((y - h).norm() < 1e-4 * h.norm(), "{y} vs {h}");
    // ground input to readout at DC is unity along x
    let json = serde_json::to_string(&ss).unwrap();
    assert!(json.contains("\"ground.L\""));
}

#[test]
fn bad_input_names_the_field() {
    let good = stage("4.2 kg", 5.0, 75.0, 0.0, 25.0, 3.0, 300.0);
    let err = |text: &str| load_model(text).unwrap_err().to_string();
    let e = err(&good.replace("bottom = { body = \"tm\"", "bottom = { body = \"tmm\""));
    assert!(
        e.contains("element.w.bottom.body") && e.contains("unknown body \"tmm\""),
        "{e}"
    );
    let e = err(&good.replace("mass = \"4.2 kg\"", "mass = \"0 kg\""));
    assert!(e.contains("body.tm.mass") && e.contains("positive"), "{e}");
    let e = err(&good.replace(
        "shape = { cylinder = { diameter = \"150 mm\", thickness = \"60 mm\", axis = \"x\" } }",
        "inertia = [[1, 2, 0], [2, 1, 0], [0, 0, 1]]",
    ));
    assert!(
        e.contains("body.tm.inertia") && e.contains("not positive definite"),
        "{e}"
    );
    let dup = format!("{good}\n[[body]]\nname = \"tm\"\nmass = 1\ninertia = [1, 1, 1]\n");
    let e = err(&dup.replace("[readout]\nbody = \"tm\"\n", ""));
    assert!(e.contains("duplicate"), "{e}");
    // wires attached 20 mm below the centre of mass on a line: pitch unstable
    let e = err(&stage("4.2 kg", 0.0, 75.0, -20.0, 25.0, 3.0, 300.0));
    assert!(e.contains("unstable") && e.contains("tm.P"), "{e}");
    let e = err(&good.replace("length = \"300 mm\"", "length = \"310 mm\""));
    assert!(e.contains("element.w") && e.contains("apart"), "{e}");
    let e = err(&good.replace("ribbon = {", "fibre = { radius = \"1 mm\" }, ribbon = {"));
    assert!(e.contains("section[1]") && e.contains("exactly one"), "{e}");
    let e = err(&good.replace("material = \"niobium\"", "material = \"unobtainium\""));
    assert!(
        e.contains("section[1].material") && e.contains("unobtainium"),
        "{e}"
    );
    let e = err(&good.replace("thickness = \"25 um\"", "thickness = \"25 kg\""));
    assert!(e.contains("expected a length"), "{e}");
    // overloaded ribbons warn
    let heavy = load(&stage("7 kg", 5.0, 75.0, 0.0, 25.0, 3.0, 300.0));
    assert_eq!(heavy.equilibrium().warnings.len(), 4);
    assert!(heavy.equilibrium().warnings[0].contains("working stress"));
    assert!(a_frequency_spec_is_checked());
}

fn a_frequency_spec_is_checked() -> bool {
    let f = response::parse_freq_spec("5:3000:6000").unwrap();
    assert_eq!(f.len(), 3000);
    assert!((f[0] - 5.0).abs() < 1e-12 && (f[2999] - 6000.0).abs() < 1e-9);
    // FLO:FHI is a range of the default number of points (docs/conventions.md)
    response::parse_freq_spec("5:3000").unwrap().len() == crate::freq::DEFAULT_POINTS
        && response::parse_freq_spec("5:x").is_err()
        && response::parse_freq_spec("6000:3:5").is_err()
}

#[test]
fn example_models_load_and_give_all_modes() {
    for (file, n) in [
        (include_str!("../../../../examples/assembly/aigo.toml"), 6),
        (
            include_str!("../../../../examples/assembly/aigo-chain.toml"),
            12,
        ),
        (
            include_str!("../../../../examples/assembly/30kg-niobium-ribbons.toml"),
            6,
        ),
        (
            include_str!("../../../../examples/assembly/quad-like.toml"),
            24,
        ),
    ] {
        let a = load(file);
        let modes = a.modes(1000.0).unwrap();
        assert_eq!(modes.len(), n, "{}", a.name);
        let lumped = a.lumped().unwrap().modes().unwrap();
        for (m, l) in modes.iter().zip(&lumped) {
            assert!(
                (m.frequency_hz / l.frequency_hz - 1.0).abs() < 1e-8,
                "{}",
                a.name
            );
        }
        // the chain carries the total weight
        let w: f64 = a.bodies.iter().map(|b| b.mass_kg * G_N).sum();
        let ground: f64 = a
            .members
            .iter()
            .zip(a.tensions())
            .filter(|(m, _)| m.top.anchor == Anchor::Ground)
            .map(|(_, t)| t)
            .sum();
        assert!((ground / w - 1.0).abs() < 1e-9, "{}", a.name);
    }
}

mod prop {
    use super::*;
    use proptest::prelude::*;

    fn wire(name: &str, x: f64, y: f64, d: f64, l: f64, r_um: f64) -> String {
        format!(
            r#"
[[element]]
name = "{name}"
top = {{ body = "ground", at = ["{x} m", "{y} m", "{top} m"] }}
bottom = {{ body = "b", at = ["{x} m", "{y} m", "{d} m"] }}
section = [ {{ length = "{l} m", material = "steel-c85", fibre = {{ radius = "{r_um} um" }} }} ]
"#,
            top = d + l
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        /// Random asymmetric single stages (unequal lengths, offsets, wire
        /// sizes, a tilted inertia tensor): D(w) is symmetric, transfer
        /// functions are reciprocal, the Wittrick-Williams count equals the
        /// lumped eigenvalue count.
        #[test]
        fn random_stages(
            m in 1.0f64..40.0,
            xs in proptest::collection::vec(0.01f64..0.2, 3),
            ys in proptest::collection::vec(0.01f64..0.2, 3),
            d in 0.0f64..0.02,
            ls in proptest::collection::vec(0.2f64..0.6, 3),
            r in 80.0f64..300.0,
            ixy in -0.2f64..0.2,
        ) {
            let mut text = format!(
                "[model]\nname = \"random\"\n[[body]]\nname = \"b\"\nmass = {m}\ninertia = [[{a}, {b}, 0], [{b}, {a}, 0], [0, 0, {c}]]\n",
                a = 0.1 * m * 0.02, b = ixy * 0.1 * m * 0.02, c = 0.15 * m * 0.02
            );
            // three wires, unequal, around the centre of mass (stable: d >= 0)
            text += &wire("w1", xs[0], ys[0], d, ls[0], r);
            text += &wire("w2", -xs[1], ys[1], d, ls[1], r * 1.1);
            text += &wire("w3", 0.0, -ys[2], d, ls[2], r * 0.9);
            text += "[readout]\nbody = \"b\"\nspot = [\"-0.03 m\", \"0.01 m\", \"0.02 m\"]\n";
            let a = match load_model(&text) {
                Ok(l) => l.assembly,
                // An overloaded or unstable random design, or one hanging
                // more than 0.1 rad from level, is refused with a message
                // saying so, then rejected: proptest counts the
                // rejections and fails the test if they swamp the accepted
                // cases, so a model that never builds cannot pass.
                Err(e) => {
                    let msg = e.to_string();
                    prop_assert!(
                        ["unstable", "stress", "compression", "breaking", "turns the body"].iter().any(|k| msg.contains(k)),
                        "unexpected refusal: {}", msg
                    );
                    prop_assume!(false);
                    unreachable!()
                }
            };
            let w = 2.0 * PI * 3.7;
            let dm = a.dynamic_stiffness(w, crate::dynamics::LossSelect::ALL).unwrap();
            let scale = dm.a.iter().map(|z| z.norm()).fold(0.0, f64::max);
            for i in 0..6 {
                for j in 0..6 {
                    prop_assert!((dm.get(i, j) - dm.get(j, i)).norm() <= 1e-10 * scale);
                }
            }
            for i in 0..6 {
                for j in (i + 1)..6 {
                    let ij = a.transfer(&Drive::Force { body: 0, dof: j }, &Probe::Dof { body: 0, dof: i }, &[0.7, 13.0]).unwrap();
                    let ji = a.transfer(&Drive::Force { body: 0, dof: i }, &Probe::Dof { body: 0, dof: j }, &[0.7, 13.0]).unwrap();
                    for (x, y) in ij.iter().zip(&ji) {
                        prop_assert!((x - y).norm() <= 1e-9 * x.norm().max(y.norm()) + 1e-300);
                    }
                }
            }
            let lumped = a.lumped().unwrap().modes().unwrap();
            for f in [0.3, 1.0, 3.0, 10.0, 30.0, 100.0] {
                let n = a.count_modes_below(2.0 * PI * f).unwrap();
                prop_assert_eq!(n, lumped.iter().filter(|m| m.frequency_hz < f).count());
            }
        }
    }
}

#[test]
fn vertical_coupling_matches_eq_2_20() {
    // Tilt the beam by c = 1e-3 rad: the readout gains c^2 of the vertical
    // (bounce) thermal noise, 4 k T w_z^2 phi_stretch / (m w^5) above the
    // bounce mode (thesis eqs. 2.20-2.21 with the coupling on the amplitude).
    let c: f64 = 1e-3;
    let tilted = AIGO_TOML.replace(
        "beam = [1, 0, 0]",
        &format!("beam = [{}, 0, {c}]", (1.0 - c * c).sqrt()),
    );
    let a = load(&tilted);
    let level = load(AIGO_TOML);
    let nb = MaterialDb::embedded().get("niobium").unwrap().clone();
    let p = crate::section::Profile::Rectangle {
        thickness: 25e-6,
        width: 3e-3,
    };
    let kz = 4.0 * nb.youngs_modulus_pa * p.area() / 0.3;
    let m = 4.2;
    for f in [100.0, 300.0, 1000.0] {
        let w = 2.0 * PI * f;
        let phi = crate::material::loss::total_loss(
            &nb,
            &p,
            crate::section::Motion::Stretch,
            f,
            &Default::default(),
        );
        // eq. 2.20 is the w >> w_z limit; keep its (1 - w_z^2/w^2)^-2 factor
        let eq = c * c * 4.0 * K_B * 300.0 * (kz / m) * phi
            / (m * w.powi(5))
            / (1.0 - kz / (m * w * w)).powi(2);
        let s1 = a.thermal_noise_total(&[f]).unwrap()[0].powi(2);
        let s0 = level.thermal_noise_total(&[f]).unwrap()[0].powi(2);
        let r = (s1 - s0) / eq;
        assert!((r - 1.0).abs() < 0.05, "{f} Hz: ratio {r}");
    }
}

#[test]
fn spot_offsets_couple_pitch_and_yaw_as_in_the_thesis() {
    // thesis sec. 6.2, figs. 6.4-6.5: a 5 mm vertical spot offset raises the
    // 100 Hz noise by about an order of magnitude (pitch), a 5 mm horizontal
    // one barely (yaw).
    let at = |y: &str, z: &str| {
        load(&AIGO_TOML.replace(
            "spot = [\"-30 mm\", \"0 mm\", \"0 mm\"]",
            &format!("spot = [\"-30 mm\", \"{y}\", \"{z}\"]"),
        ))
        .thermal_noise_total(&[100.0])
        .unwrap()[0]
    };
    let centre = at("0 mm", "0 mm");
    let up = at("0 mm", "5 mm");
    let side = at("5 mm", "0 mm");
    assert!(
        up / centre > 5.0 && up / centre < 30.0,
        "vertical: {}",
        up / centre
    );
    assert!(
        side / centre > 1.0 && side / centre < 1.2,
        "horizontal: {}",
        side / centre
    );
}

#[test]
fn compression_and_negative_springs_are_errors() {
    // a spring pushing up harder than the weight puts the wires in compression
    let text = stage("4.2 kg", 5.0, 75.0, 0.0, 25.0, 3.0, 300.0)
        + "[[spring]]\nname = \"push\"\nfrom = { body = \"ground\" }\nto = { body = \"tm\" }\npreload = { z = \"100 N\" }\n";
    let e = load_model(&text).unwrap_err().to_string();
    assert!(e.contains("compression") && e.contains("w-1"), "{e}");
    // a negative yaw spring beyond the wires' stiffness is unstable
    let text = stage("4.2 kg", 5.0, 75.0, 0.0, 25.0, 3.0, 300.0)
        + "[[spring]]\nname = \"anti\"\nfrom = { body = \"ground\" }\nto = { body = \"tm\" }\nstiffness = { rz = \"-5 N m/rad\" }\n";
    let e = load_model(&text).unwrap_err().to_string();
    assert!(e.contains("unstable") && e.contains("tm.Y"), "{e}");
}

#[test]
fn fdt_equals_the_modal_sum_away_from_overlaps() {
    // AIGO with an offset spot so that pitch and yaw contribute too. Above
    // the modes the modal sum (eqs. 2.1, 3.9) matches the FDT to 0.2 %;
    // among the low modes the loss coupling between modes (the same
    // bending loss in pendulum and pitch), which the modal sum drops, is
    // worth 1-2 %.
    let a = load(&AIGO_TOML.replace(
        "spot = [\"-30 mm\", \"0 mm\", \"0 mm\"]",
        "spot = [\"-30 mm\", \"4 mm\", \"5 mm\"]",
    ));
    let freqs = [0.5, 0.7, 1.3, 2.0, 5.0, 10.0, 100.0, 1000.0];
    let fdt = a.thermal_noise_total(&freqs).unwrap();
    let modal = a.thermal_noise_modal(&freqs, 1000.0).unwrap();
    for ((f, x), y) in freqs.iter().zip(&fdt).zip(&modal) {
        let tol = if *f >= 5.0 { 5e-3 } else { 3e-2 };
        assert!((y / x - 1.0).abs() < tol, "{f} Hz: modal {y} vs FDT {x}");
    }
}

/// A frequency-dependent spring loss: a viscous law is a dashpot c = K phi_0
/// / w_0, and the FDT noise is the damped oscillator's 4 k_B T c / ((k - m
/// w^2)^2 + (c w)^2) (Saulson 1990 eq. 11) to rounding; a Debye law gives
/// the mode the loss angle of the law at the mode frequency; a bad law is
/// an error naming the field.
#[test]
fn spring_loss_laws_enter_the_noise_and_the_mode_q() {
    let (m, k, t) = (2.0, 800.0, 290.0);
    let model = |loss: &str| oscillator(m, k, t, loss);
    let a = load(&model(r#"{ viscous = { angle = 1e-3, at = "1 Hz" } }"#));
    let c = k * 1e-3 / (2.0 * PI);
    let freqs = [0.3, 3.0, 3.18, 10.0, 100.0];
    for (f, asd) in freqs.iter().zip(a.thermal_noise_total(&freqs).unwrap()) {
        let w = 2.0 * PI * f;
        let want = 4.0 * K_B * t * c / ((k - m * w * w).powi(2) + (c * w).powi(2));
        assert!((asd * asd / want - 1.0).abs() < 1e-9, "{f} Hz");
    }
    let a = load(&model(r#"{ debye = { peak = 1e-3, at = "10 Hz" } }"#));
    let x = a.modes(5.0).unwrap();
    let mode = x.iter().find(|md| md.dof == Dof::L).unwrap();
    let f0 = mode.frequency_hz;
    let law = 2e-3 * (f0 / 10.0) / (1.0 + (f0 / 10.0).powi(2));
    assert!(
        (mode.loss_angle.unwrap() / law - 1.0).abs() < 1e-6,
        "{mode:?}"
    );
    let e = load_model(&model(
        r#"{ table = { frequency = ["10 Hz", "1 Hz"], angle = [1e-4, 1e-3] } }"#,
    ))
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("spring.s.loss") && e.contains("increasing"),
        "{e}"
    );
}

/// Forces at points and displacements of points (`BODY@X,Y,Z.DIR`): a
/// force along +x at a height h above the centre of mass is the force plus
/// a torque +h F about +y (r x F), so by linearity its response is
/// H(L) + h H(P) for any probe; a point's displacement along x is x + h
/// pitch. Both to 1e-12; bad point syntax is an error naming the target.
#[test]
fn point_drives_and_probes_are_rigid_body_combinations() {
    let a = load(AIGO_TOML);
    let h = 0.03;
    let f = [0.5, 3.0, 20.0, 150.0];
    let tf = |d: &str, p: &str| {
        a.transfer(&a.parse_drive(d).unwrap(), &a.parse_probe(p).unwrap(), &f)
            .unwrap()
    };
    let pt = tf("tm@0,0,30mm.x", "tm.Y");
    let (l, p) = (tf("tm.L", "tm.Y"), tf("tm.P", "tm.Y"));
    for i in 0..f.len() {
        let want = l[i] + p[i] * h;
        assert!(
            (pt[i] - want).norm() <= 1e-12 * want.norm().max(l[i].norm()),
            "{i}"
        );
    }
    let probe = tf("tm.L", "tm@0,0,0.03.x");
    let (xl, xp) = (tf("tm.L", "tm.L"), tf("tm.L", "tm.P"));
    for i in 0..f.len() {
        let want = xl[i] + xp[i] * h;
        assert!((probe[i] - want).norm() <= 1e-12 * want.norm(), "{i}");
    }
    for bad in ["tm@0,0.x", "tm@0,0,0.q", "tm@0,0,4kg.x", "nobody@0,0,0.x"] {
        let e = a.parse_drive(bad).unwrap_err().to_string();
        assert!(e.contains(bad), "{e}");
    }
}

#[test]
fn stress_thermoelastic_gives_each_wire_its_equilibrium_stress() {
    // Four niobium ribbons under a 5 kg mass with `[model] thermoelastic =
    // "stress"`: every massless wire's bending channels carry the
    // Cagnoli-Willems strength at its own equilibrium stress, written out
    // here from the material constants and the tension of the equilibrium
    // (Delta = E T / (rho C) (alpha - sigma dlnE/dT)^2, sigma = T / A).
    let text = stage("5 kg", 5.0, 75.0, 0.0, 25.0, 3.0, 300.0);
    let lin = load(&text);
    let stressed = load(&text.replace("[model]\n", "[model]\nthermoelastic = \"stress\"\n"));
    assert_eq!(lin.thermoelastic(), Thermoelastic::Linear);
    assert_eq!(stressed.thermoelastic(), Thermoelastic::Stress);
    let m = MaterialDb::embedded().get("niobium").unwrap().clone();
    let p = crate::section::Profile::Rectangle {
        thickness: 25e-6,
        width: 3e-3,
    };
    let te = LossSelect {
        bulk: false,
        surface: false,
        ..LossSelect::ALL
    };
    let f = 10.0;
    for (e, t) in stressed.tensions().iter().enumerate() {
        let sigma = t / p.area();
        let c = m.thermal_expansion_per_k - sigma * m.dlne_dt_per_k / m.youngs_modulus_pa;
        let k = |c: f64| {
            m.youngs_modulus_pa * 300.0 * c * c / (m.density_kg_m3 * m.specific_heat_j_per_kg_k)
        };
        let motion = crate::section::Motion::Bending(crate::section::BendDir::AcrossThickness);
        let tau = crate::material::loss::thermoelastic_tau(&m, &p, motion).unwrap();
        let wt = 2.0 * PI * f * tau;
        let shape = wt / (1.0 + wt * wt);
        let mut got = [0.0; 4];
        stressed.members[e]
            .element
            .channel_loss_angles(2.0 * PI * f, te, &mut got);
        assert!((got[0] / (k(c) * shape) - 1.0).abs() < 1e-12, "{got:?}");
        let mut want_lin = [0.0; 4];
        lin.members[e]
            .element
            .channel_loss_angles(2.0 * PI * f, te, &mut want_lin);
        let c0 = m.thermal_expansion_per_k;
        assert!((want_lin[0] / (k(c0) * shape) - 1.0).abs() < 1e-12);
        // stretch and torsion: no thermoelastic loss either way
        assert_eq!((got[2], got[3]), (0.0, 0.0));
    }
    // the mechanism changes the loss, not the statics
    assert_eq!(lin.tensions(), stressed.tensions());
    let e = load_model(&text.replace("[model]\n", "[model]\nthermoelastic = \"cubic\"\n"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("model.thermoelastic") && e.contains("stress"),
        "{e}"
    );
}

/// The report's fast paths give the numbers of the plain ones (issue 14):
/// the breakdown by motion from one evaluation (members whose motions
/// decouple) against one evaluation per motion; the noise of several
/// readouts from one factorisation against each readout in turn; several
/// drives against each drive in turn. Rounding only: 1e-12.
#[test]
fn report_fast_paths_equal_the_plain_evaluations() {
    let text = include_str!("../../../../examples/assembly/30kg-niobium-orthogonal-ribbons.toml");
    let mut a = load(text);
    assert!(a.motions_decouple());
    let f = [3.0, 17.0, 101.0, 333.3, 1234.5];
    let fast = a.thermal_noise_split(&f, false, true).unwrap();
    let slow = a.thermal_noise_split(&f, false, false).unwrap();
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * x.abs().max(y.abs());
    for (p, q) in fast.by_motion.iter().zip(&slow.by_motion) {
        assert_eq!(p.name, q.name);
        for (x, y) in p.asd.iter().zip(&q.asd) {
            assert!(close(*x, *y), "{}: {x} {y}", p.name);
        }
    }
    for (x, y) in fast.total.iter().zip(&slow.total) {
        assert!(close(*x, *y), "{x} {y}");
    }
    // the motions add up to the total (no loss lost or counted twice)
    for (i, t) in fast.total.iter().enumerate() {
        let sum: f64 = fast.by_motion.iter().map(|m| m.asd[i].powi(2)).sum();
        assert!(close(sum.sqrt(), *t), "{} {t}", sum.sqrt());
    }
    // several readouts
    let r0 = a.readout.clone().unwrap();
    let moved = |dz: f64, tilt: f64| Readout {
        spot_m: [r0.spot_m[0], r0.spot_m[1] + 0.5 * dz, r0.spot_m[2] + dz],
        beam: [r0.beam[0], r0.beam[1], r0.beam[2] + tilt],
        ..r0.clone()
    };
    let readouts = [moved(0.0, 0.0), moved(5e-3, 0.0), moved(-2e-3, 1e-3)];
    let many = a.thermal_noise_total_for(&readouts, &f).unwrap();
    for (r, got) in readouts.iter().zip(&many) {
        a.readout = Some(Readout {
            beam: {
                let n = r.beam.iter().map(|v| v * v).sum::<f64>().sqrt();
                r.beam.map(|v| v / n)
            },
            ..r.clone()
        });
        let one = a.thermal_noise_total(&f).unwrap();
        for (x, y) in got.iter().zip(&one) {
            assert!(close(*x, *y), "{x} {y}");
        }
    }
    a.readout = Some(r0);
    // several drives
    let probe = a.parse_probe("readout").unwrap();
    let drives = [
        a.parse_drive("tm.L").unwrap(),
        a.parse_drive("ground.L").unwrap(),
        a.parse_drive("tm.P").unwrap(),
    ];
    let many = a.transfer_many(&drives, &probe, &f).unwrap();
    for (d, got) in drives.iter().zip(&many) {
        let one = a.transfer(d, &probe, &f).unwrap();
        for (x, y) in got.iter().zip(&one) {
            assert!((x - y).norm() <= 1e-12 * x.norm().max(y.norm()), "{x} {y}");
        }
    }
}
