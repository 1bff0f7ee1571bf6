//! The assembly with exact distributed-mass elements (`[model] elements = "exact"`).

use super::response::{Drive, Probe};
use super::{Assembly, Mode};
use crate::model::assembly::{load_model, AIGO_TOML};
use crate::modes::{Direction, Dof, ModeMotion};

fn aigo(kind: &str) -> Assembly {
    let t = AIGO_TOML.replacen("[model]\n", &format!("[model]\nelements = {kind:?}\n"), 1);
    assert!(t.contains("elements ="));
    load_model(&t).unwrap().assembly
}

fn member_modes(m: &[Mode]) -> Vec<&Mode> {
    m.iter().filter(|x| x.element.is_some()).collect()
}

#[test]
fn exact_and_massless_agree_on_rigid_body_modes_to_wire_mass_order() {
    let ex = aigo("exact");
    let ml = aigo("massless");
    assert_eq!(ml.modes(150.0).unwrap().len(), 6);
    let wire: f64 = ex.members.iter().map(|m| m.element.mass()).sum();
    let ratio = wire / ex.bodies[0].mass_kg;
    assert!(ratio > 1e-4 && ratio < 3e-4, "{ratio}");
    let e = ex.modes(150.0).unwrap();
    let l = ml.modes(150.0).unwrap();
    assert_eq!(e.len(), 6, "no member mode below 150 Hz");
    let mut worst: f64 = 0.0;
    for (a, b) in e.iter().zip(&l) {
        assert_eq!(a.motion, ModeMotion::Body);
        assert_eq!(a.dof, b.dof);
        let rel = (a.frequency_hz / b.frequency_hz - 1.0).abs();
        worst = worst.max(rel);
        // of the order of m_wire / m_body, and not zero (the wire mass is in)
        assert!(
            rel <= ratio,
            "{}: {} vs {}",
            a.dof,
            a.frequency_hz,
            b.frequency_hz
        );
    }
    assert!(worst > 1e-3 * ratio, "{worst}");
}

#[test]
fn exact_aigo_has_a_violin_group_of_four_just_above_200_hz() {
    let a = aigo("exact");
    let m = a.modes(300.0).unwrap();
    let mm = member_modes(&m);
    let first: Vec<&&Mode> = mm.iter().take(4).collect();
    let g = first[0].group.expect("grouped");
    let mut names = Vec::new();
    for x in &first {
        assert_eq!(x.motion, ModeMotion::Bending);
        assert_eq!(x.direction, Direction::X);
        assert_eq!(x.group, Some(g));
        assert!(
            x.frequency_hz > 205.0 && x.frequency_hz < 215.0,
            "{}",
            x.frequency_hz
        );
        names.push(x.element.clone().unwrap());
    }
    // the next member mode is not in the group
    assert_ne!(mm[4].group, Some(g));
    let f0 = first[0].frequency_hz;
    let spread = first[3].frequency_hz / f0 - 1.0;
    assert!(spread > 0.0 && spread < 2e-4, "{spread}");
    // the four ribbons' violin modes: modes below 212 Hz are the 6 body
    // modes plus these 4 (Wittrick-Williams count with J0)
    assert_eq!(
        a.count_modes_below(2.0 * std::f64::consts::PI * 212.0)
            .unwrap(),
        10
    );
    // the single-element value (clamped ribbon at the equilibrium tension)
    let t = a.tensions()[0];
    let e = &a.members[0].element;
    let w = 2.0 * std::f64::consts::PI;
    assert_eq!(e.clamped_modes_below_by_motion(w * 211.0, t).unwrap()[0], 0);
    assert_eq!(e.clamped_modes_below_by_motion(w * 212.0, t).unwrap()[0], 1);
    names.sort();
    names.dedup();
    assert!(names.len() >= 2, "{names:?}");
}

#[test]
fn exact_transfer_functions_are_reciprocal() {
    let a = aigo("exact");
    let freqs = [0.3, 1.7, 25.0, 100.0, 211.25, 600.0];
    for i in 0..6 {
        for j in i + 1..6 {
            let ij = a
                .transfer(
                    &Drive::Force { body: 0, dof: j },
                    &Probe::Dof { body: 0, dof: i },
                    &freqs,
                )
                .unwrap();
            let ji = a
                .transfer(
                    &Drive::Force { body: 0, dof: i },
                    &Probe::Dof { body: 0, dof: j },
                    &freqs,
                )
                .unwrap();
            for (x, y) in ij.iter().zip(&ji) {
                let scale = x.norm().max(y.norm()).max(1e-300);
                assert!((x - y).norm() <= 1e-9 * scale, "{i} {j}: {x} vs {y}");
            }
        }
    }
}

#[test]
fn exact_noise_matches_massless_at_100_hz_and_peaks_at_the_violin_mode() {
    let ex = aigo("exact");
    let ml = aigo("massless");
    let modes = ex.modes(215.0).unwrap();
    let fv = modes
        .iter()
        .find(|m| m.element.is_some())
        .unwrap()
        .frequency_hz;
    for (f, tol) in [(10.0, 0.005), (50.0, 0.04), (100.0, 0.07)] {
        let ne = ex.thermal_noise_total(&[f]).unwrap()[0];
        let nm = ml.thermal_noise_total(&[f]).unwrap()[0];
        let r = ne / nm;
        assert!((r - 1.0).abs() < tol, "{f} Hz: {ne} vs {nm}");
        // The difference is the wire's own dynamics: bending loss sits at
        // the clamps, in proportion to the squared end slopes, which for the
        // string shape sin(kz) / sin(kL) are (kL / sin kL)^2 at the top and
        // (kL cot kL)^2 at the body, against 1 + 1 for the straight massless
        // wire (k L = pi f / f_violin).
        let kl = std::f64::consts::PI * f / fv;
        let est = (((kl / kl.sin()).powi(2) + (kl / kl.tan()).powi(2)) / 2.0).sqrt();
        assert!(
            (r / est - 1.0).abs() < 0.01,
            "{f} Hz: ratio {r} vs estimate {est}"
        );
    }
    // at the violin mode the readout sees (the coupled L one)
    let v = modes
        .into_iter()
        .find(|m| m.element.is_some() && m.readout_effective_mass_kg.is_some())
        .unwrap();
    let f = [v.frequency_hz];
    let ne = ex.thermal_noise_total(&f).unwrap()[0];
    let nm = ml.thermal_noise_total(&f).unwrap()[0];
    assert!(ne > 1e3 * nm, "{ne} vs {nm} at {} Hz", v.frequency_hz);
}

#[test]
fn bad_element_kind_is_an_error_naming_the_field() {
    let t = AIGO_TOML.replacen("[model]\n", "[model]\nelements = \"lumpy\"\n", 1);
    let e = load_model(&t).unwrap_err().to_string();
    assert!(e.contains("model.elements"), "{e}");
}

#[test]
fn sections_are_top_first_in_both_member_models() {
    // a thick 50 mm piece at the bottom (at the test mass): if one of the two
    // member models took the sections bottom first, the pitch and roll
    // stiffness at the clamp would differ far beyond the wire-mass order
    let two = r#"section = [
  { length = "250 mm", material = "niobium", ribbon = { thickness = "25 um", width = "3 mm", thin_along = "x" } },
  { length = "50 mm", material = "niobium", ribbon = { thickness = "200 um", width = "3 mm", thin_along = "x" } },
]"#;
    let start = AIGO_TOML.find("section = [").unwrap();
    let end = start + AIGO_TOML[start..].find("]\n").unwrap() + 1;
    let base = format!("{}{}{}", &AIGO_TOML[..start], two, &AIGO_TOML[end..]);
    let load = |kind: &str| {
        let t = base.replacen("[model]\n", &format!("[model]\nelements = {kind:?}\n"), 1);
        load_model(&t).unwrap().assembly
    };
    let (ex, ml) = (load("exact"), load("massless"));
    let wire: f64 = ex.members.iter().map(|m| m.element.mass()).sum();
    let ratio = wire / ex.bodies[0].mass_kg;
    let e = ex.modes(20.0).unwrap();
    let l = ml.modes(20.0).unwrap();
    assert_eq!(e.len(), l.len());
    for (a, b) in e.iter().zip(&l) {
        let rel = (a.frequency_hz / b.frequency_hz - 1.0).abs();
        assert!(
            rel <= 2.0 * ratio,
            "{}: {} vs {}",
            a.dof,
            a.frequency_hz,
            b.frequency_hz
        );
    }
    // and the reversed order is measurably different (the check has teeth)
    let rev = base.replacen("\"250 mm\"", "\"TMP\"", 1);
    let rev = rev
        .replacen("\"50 mm\"", "\"250 mm\"", 1)
        .replacen("\"TMP\"", "\"50 mm\"", 1);
    let rev = rev.replacen("\"25 um\"", "\"TMPU\"", 1);
    let rev = rev
        .replacen("\"200 um\"", "\"25 um\"", 1)
        .replacen("\"TMPU\"", "\"200 um\"", 1);
    let r = load_model(&rev).unwrap().assembly.modes(20.0).unwrap();
    let worst = r
        .iter()
        .zip(&l)
        .map(|(a, b)| (a.frequency_hz / b.frequency_hz - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(worst > 10.0 * ratio, "{worst}");
}

/// Dilution factors and losses in the assembly's mode table against the
/// closed forms of a tensioned ribbon clamped at both ends (thesis eq. 3.6;
/// Gonzalez and Saulson 1994; Cagnoli et al. 2000): with lambda =
/// sqrt(E I / T), the pendulum mode D = lambda / L (bending at both ends,
/// the mirror does not turn), violin mode n D_n = (2 lambda / L)(1 +
/// (n pi)^2 lambda / (2 L)), the bounce mode D = 1 (stretch is all elastic).
/// lambda / L = 3.3e-4, so the neglected terms are O(lambda / L): 0.2 %.
#[test]
fn mode_dilution_matches_the_ribbon_closed_forms() {
    let a = aigo("exact");
    let modes = a.modes(700.0).unwrap();
    let nb = crate::material::MaterialDb::embedded()
        .get("niobium")
        .unwrap()
        .clone();
    let (t_rib, w_rib, l): (f64, f64, f64) = (25e-6, 3e-3, 0.3);
    let ei = nb.youngs_modulus_pa * w_rib * t_rib.powi(3) / 12.0;
    let tension = a.tensions()[0];
    let lam = (ei / tension).sqrt();
    let pend = modes
        .iter()
        .find(|m| m.dof == Dof::L && m.motion == ModeMotion::Body)
        .unwrap();
    let d = pend.dilution.unwrap();
    assert!(
        (d / (lam / l) - 1.0).abs() < 3e-3,
        "pendulum {d} vs {}",
        lam / l
    );
    let bounce = modes
        .iter()
        .find(|m| m.dof == Dof::V && m.motion == ModeMotion::Body)
        .unwrap();
    assert!((bounce.dilution.unwrap() - 1.0).abs() < 1e-3, "{bounce:?}");
    // violin groups in x (thin direction): every mode of a group has the
    // same dilution and loss, whether the mirror sees it or not
    let violins: Vec<&Mode> = modes
        .iter()
        .filter(|m| m.motion == ModeMotion::Bending && m.direction == Direction::X)
        .collect();
    assert_eq!(violins.len() % 4, 0);
    for (n, group) in violins.chunks(4).enumerate() {
        let n = (n + 1) as f64;
        let want = 2.0 * lam / l * (1.0 + (n * std::f64::consts::PI).powi(2) * lam / (2.0 * l));
        for m in group {
            let d = m.dilution.unwrap();
            assert!((d / want - 1.0).abs() < 3e-3, "violin {n}: {d} vs {want}");
            let q = m.q.unwrap();
            assert!((q / group[0].q.unwrap() - 1.0).abs() < 1e-3, "{m:?}");
        }
    }
    // the loss is the diluted bending loss of niobium: phi = D phi_bend
    let phi_bend = bounce.loss_angle.unwrap(); // stretch loss, D = 1
    for m in &violins {
        let r = m.loss_angle.unwrap() / (m.dilution.unwrap() * phi_bend);
        assert!(r > 0.5 && r < 2.0, "{m:?}: ratio {r}");
    }
}

/// Round fibres: the x and y violin modes of four identical fibres are one
/// near-degenerate group of 8, at the clamped fibre's violin frequency
/// f_1 = (1 / 2L) sqrt(T / rho_l) (1 + 2 lambda / L) to O((lambda/L)^2).
#[test]
fn round_fibre_violin_modes_form_one_group_of_eight() {
    let t = AIGO_TOML.replace(
        r#"{ length = "300 mm", material = "niobium", ribbon = { thickness = "25 um", width = "3 mm", thin_along = "x" } },"#,
        r#"{ length = "300 mm", material = "fused-silica", fibre = { radius = "100 um" } },"#,
    );
    assert!(t.contains("fused-silica"));
    let a = load_model(&t).unwrap().assembly;
    let modes = a.modes(800.0).unwrap();
    let v: Vec<&Mode> = modes
        .iter()
        .filter(|m| m.motion == ModeMotion::Bending)
        .collect();
    assert_eq!(v.len(), 8);
    assert!(v.iter().all(|m| m.group.is_some() && m.group == v[0].group));
    let fs = crate::material::MaterialDb::embedded()
        .get("fused-silica")
        .unwrap()
        .clone();
    let (r, l): (f64, f64) = (100e-6, 0.3);
    let area = std::f64::consts::PI * r * r;
    let tension = a.tensions()[0];
    let ei = fs.youngs_modulus_pa * std::f64::consts::PI * r.powi(4) / 4.0;
    let lam = (ei / tension).sqrt();
    let f1 = (tension / (fs.density_kg_m3 * area)).sqrt() / (2.0 * l) * (1.0 + 2.0 * lam / l);
    for m in &v {
        assert!(
            (m.frequency_hz / f1 - 1.0).abs() < 1e-4,
            "{} vs {f1}",
            m.frequency_hz
        );
    }
}

#[test]
fn mode_search_is_the_same_on_any_number_of_threads_and_sits_on_the_count() {
    // The isolation and the per-mode post-processing run on rayon; the
    // result must not depend on the pool. Every frequency must sit on the
    // Wittrick-Williams count's step to 1e-13 (the count is the arbiter,
    // independent of the refinement on det D): J(f (1 - 1e-13)) < index
    // <= J(f (1 + 1e-13)).
    let a = aigo("exact");
    let run = |n: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| a.modes(2000.0).unwrap())
    };
    let one = run(1);
    assert!(one.len() > 80, "{}", one.len());
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
    for m in &one {
        let w = 2.0 * std::f64::consts::PI * m.frequency_hz;
        let below = a.count_modes_below(w * (1.0 - 1e-13)).unwrap();
        let above = a.count_modes_below(w * (1.0 + 1e-13)).unwrap();
        assert!(
            below < m.index && m.index <= above,
            "mode {} at {} Hz: J = {below}, {above}",
            m.index,
            m.frequency_hz
        );
    }
}
