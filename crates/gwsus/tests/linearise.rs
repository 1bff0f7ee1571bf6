//! `[model] linearise = "equilibrium"` (issue 12 item 2): the dynamics
//! linearised about the exact static equilibrium, members stretched to
//! their chord lengths with their mass and axial stiffness E A / L0 kept.
//! Checked against closed forms of a stretched string and rod, and against
//! the default linearisation at the model geometry on every example.
//! Frame: x L, y T, z V (up).

use gwsus::assembly::Linearise;
use gwsus::model::assembly::load_model;
use gwsus::modes::{Dof, ModeMotion};

/// crates/gwsus/data/materials.toml steel-c85: Young's modulus, Pa, and
/// density, kg/m^3; the model default gravity, m/s^2.
const E: f64 = 212e9;
const RHO: f64 = 7800.0;
const G: f64 = 9.80665;

/// A 2 kg box on one vertical exact steel wire, 0.5 m, r = 100 um, fixed
/// 20 mm above the centre of mass.
fn pendulum(linearise: &str) -> String {
    format!(
        r#"
[model]
name = "one wire"
linearise = "{linearise}"
[[body]]
name = "m"
mass = "2 kg"
shape = {{ box = {{ x = "0.1 m", y = "0.08 m", z = "0.06 m" }} }}
[[element]]
name = "w"
top = {{ body = "ground", at = ["0 m", "0 m", "0.52 m"] }}
bottom = {{ body = "m", at = ["0 m", "0 m", "0.02 m"] }}
section = [ {{ length = "0.5 m", material = "steel-c85", fibre = {{ radius = "100 um" }} }} ]
"#
    )
}

fn modes(text: &str) -> Vec<gwsus::assembly::Mode> {
    load_model(text).unwrap().assembly.modes(700.0).unwrap()
}

/// The stretched wire keeps its mass: its violin modes scale as
/// sqrt(L0 / l) (f = n / 2 sqrt(T / (mu' l^2)), mu' = mu L0 / l), its
/// bounce (the body on E A / L0, the wire's axial impedance sqrt(E A mu)
/// and transit time l / c unchanged) does not move, and the tension is the
/// same in both.
#[test]
fn a_stretched_wire_keeps_its_mass_and_axial_stiffness() {
    let model = load_model(&pendulum("model")).unwrap().assembly;
    let stretched = load_model(&pendulum("equilibrium")).unwrap().assembly;
    assert_eq!(model.linearise(), Linearise::Model);
    assert_eq!(stretched.linearise(), Linearise::Equilibrium);
    // the mean tension: the body and half the wire
    let area = std::f64::consts::PI * 1e-8;
    let t = stretched.equilibrium().members[0].tension_n;
    let want = (2.0 + 0.5 * RHO * area * 0.5) * G;
    assert!((t / want - 1.0).abs() < 1e-12, "{t} vs {want}");
    assert!((model.equilibrium().members[0].tension_n / t - 1.0).abs() < 1e-12);
    let strain = t / (E * area);
    let l = stretched.equilibrium().members[0].length_m;
    assert!((l / (0.5 * (1.0 + strain)) - 1.0).abs() < 1e-12, "{l}");
    // the member's length is now the chord's
    assert!((stretched.members()[0].element.length() / l - 1.0).abs() < 1e-14);
    assert!((stretched.members()[0].element.mass() / (RHO * area * 0.5) - 1.0).abs() < 1e-12);
    let (a, b) = (modes(&pendulum("model")), modes(&pendulum("equilibrium")));
    assert_eq!(a.len(), b.len());
    let pick = |m: &[gwsus::assembly::Mode], motion: ModeMotion| -> Vec<f64> {
        m.iter()
            .filter(|x| x.motion == motion)
            .map(|x| x.frequency_hz)
            .collect()
    };
    // first violin pair: f scales as sqrt(L0 / l) times the change of the
    // clamped string's bending correction (1 + 2 lambda / L) with the
    // length (lambda = sqrt(E I / T) = 0.92 mm: 2 lambda / L x strain =
    // 1.1e-5); left: the next order (2 lambda / L)^2 strain = 4e-8 and the
    // body's participation; 1e-6
    let (va, vb) = (pick(&a, ModeMotion::Bending), pick(&b, ModeMotion::Bending));
    assert!(va.len() >= 2 && va.len() == vb.len(), "{va:?} {vb:?}");
    let lambda = (E * std::f64::consts::PI * 1e-16 / 4.0 / t).sqrt();
    let (l0, tol) = (0.5, 1e-6);
    let want = (l0 / l).sqrt() * (1.0 + 2.0 * lambda / l) / (1.0 + 2.0 * lambda / l0);
    for (x, y) in va.iter().zip(&vb).take(2) {
        let r = y / x;
        eprintln!(
            "violin {x} -> {y} Hz: ratio / closed form - 1 = {:e}",
            r / want - 1.0
        );
        assert!((r / want - 1.0).abs() < tol, "{y} / {x} = {r} vs {want}");
    }
    // a violin frequency moves by about -strain / 2 (1.5e-3 here): far
    // outside the tolerance, so the test sees the stretch
    assert!(strain / 2.0 > 50.0 * tol);
    // the body's bounce is unchanged: the same axial stiffness and the
    // same wire mass (rounding; measured below 1e-12)
    let bounce = |m: &[gwsus::assembly::Mode]| {
        m.iter()
            .find(|x| x.motion == ModeMotion::Body && x.dof == Dof::V)
            .map(|x| x.frequency_hz)
            .unwrap()
    };
    let (fa, fb) = (bounce(&a), bounce(&b));
    eprintln!("bounce {fa} -> {fb} Hz: {:e}", fb / fa - 1.0);
    assert!((fb / fa - 1.0).abs() < 1e-10, "{fa} {fb}");
}

/// Every example loads about its equilibrium, and its modes move from the
/// default linearisation by at most about the members' largest strain
/// (the geometry changes by the strain; blades are preloaded, so a blade's
/// centimetres of deflection do not move the file's geometry).
#[test]
fn every_example_about_its_equilibrium_moves_by_the_strain() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/assembly");
    let mut checked = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        // the 1-D chain file has no [model] table of an assembly
        let Ok(model) = load_model(&text) else {
            continue;
        };
        let a = model.assembly;
        let eq_text = text.replacen("[model]\n", "[model]\nlinearise = \"equilibrium\"\n", 1);
        assert_ne!(eq_text, text, "{}", path.display());
        let b = load_model(&eq_text)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            .assembly;
        // the largest strain: each member's equilibrium chord over its
        // unstretched (model) length
        let strain = a
            .equilibrium()
            .members
            .iter()
            .zip(a.members())
            .map(|(load, m)| load.length_m / m.element.length() - 1.0)
            .fold(0.0, f64::max);
        assert!(strain > 1e-4, "{}: {strain:e}", path.display());
        let fmax = 600.0;
        let (ma, mb) = (a.modes(fmax).unwrap(), b.modes(fmax).unwrap());
        assert_eq!(ma.len(), mb.len(), "{}", path.display());
        let mut fa: Vec<f64> = ma.iter().map(|m| m.frequency_hz).collect();
        let mut fb: Vec<f64> = mb.iter().map(|m| m.frequency_hz).collect();
        fa.sort_by(f64::total_cmp);
        fb.sort_by(f64::total_cmp);
        let worst = fa
            .iter()
            .zip(&fb)
            .map(|(x, y)| (y / x - 1.0).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 1.5 * strain,
            "{}: modes moved by {worst:e}, strain {strain:e}",
            path.display()
        );
        eprintln!(
            "{}: strain {strain:.3e}, modes moved by {worst:.3e}",
            path.display()
        );
        checked += 1;
    }
    assert!(checked >= 12, "{checked}");
}
