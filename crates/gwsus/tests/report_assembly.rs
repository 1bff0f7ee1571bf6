//! The assembly report of the library (`gwsus::report::assembly`) on the
//! AIGO model (`examples/assembly/aigo.toml`: 4.2 kg on four niobium
//! ribbons 300 mm x 3 mm x 25 um, thin along the beam, at 300 K): its
//! chapter-2 cross-checks against closed forms computed here from the
//! model's inputs (mass, length, section and the niobium of the material
//! database), and the exact modes against the same closed forms with the
//! corrections the exact elements add, each tolerance sized from the
//! effects it leaves out.

use gwsus::assembly::builder::{BodyDesc, ElementDesc, End, ReadoutDesc, SectionDesc, Shape};
use gwsus::assembly::Assembly;
use gwsus::constants::G_N;
use gwsus::material::MaterialDb;
use gwsus::model::assembly::{load_model_with_sets, AIGO_TOML};
use gwsus::modes::Axis;
use gwsus::report::assembly::{
    compute, simple_suspension, spot_study, wire_mass_factor, AssemblyReport,
};
use std::f64::consts::PI;
use std::sync::OnceLock;

// The AIGO model's inputs.
const MASS_KG: f64 = 4.2;
const N: f64 = 4.0;
const LENGTH_M: f64 = 0.3;
const THICKNESS_M: f64 = 25e-6;
const WIDTH_M: f64 = 3e-3;

fn aigo() -> Assembly {
    load_model_with_sets(AIGO_TOML, &[]).unwrap().assembly
}

fn report() -> &'static AssemblyReport {
    static R: OnceLock<AssemblyReport> = OnceLock::new();
    R.get_or_init(|| compute(&aigo(), "embedded AIGO model").unwrap())
}

/// Niobium at 300 K: (E, rho).
fn niobium() -> (f64, f64) {
    let m = MaterialDb::embedded()
        .get_at("niobium", 300.0)
        .unwrap()
        .clone();
    (m.youngs_modulus_pa, m.density_kg_m3)
}

/// The closed forms of thesis ch. 2 from the inputs: tension per ribbon
/// T = m g / N, area A = w t, I = w t^3 / 12 (eq. 2.14, bending across the
/// thickness), linear density mu = rho A.
struct Inputs {
    e: f64,
    tension: f64,
    area: f64,
    i: f64,
    mu: f64,
}

fn inputs() -> Inputs {
    let (e, rho) = niobium();
    let area = WIDTH_M * THICKNESS_M;
    Inputs {
        e,
        tension: MASS_KG * G_N / N,
        area,
        i: WIDTH_M * THICKNESS_M.powi(3) / 12.0,
        mu: rho * area,
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// The report's closed-form section is the chapter-2 model of the AIGO
/// inputs: these are the same formulas evaluated on the same numbers, so
/// they agree to rounding (1e-12). What the comparison checks is that the
/// report found the right suspension in the typed assembly: four elements,
/// 300 mm, the ribbon's section and niobium at 300 K, the per-ribbon
/// tension of a symmetric load.
#[test]
fn the_closed_forms_are_chapter_2_of_the_aigo_inputs() {
    let c = report()
        .closed_form
        .as_ref()
        .expect("AIGO is a simple suspension");
    let p = inputs();
    assert_eq!(c.n_elements, 4);
    assert!(rel(c.length_m, LENGTH_M) < 1e-12);
    let f0 = (G_N / LENGTH_M).sqrt() / (2.0 * PI);
    assert!(rel(c.pendulum_sqrt_g_over_l_hz, f0) < 1e-12);
    // eq. 2.13: k_el = N sqrt(T E I) / (2 L^2) on top of k_grav = m g / L
    let k_el = N * (p.tension * p.e * p.i).sqrt() / (2.0 * LENGTH_M * LENGTH_M);
    let k_grav = MASS_KG * G_N / LENGTH_M;
    let f_pend = ((k_grav + k_el) / MASS_KG).sqrt() / (2.0 * PI);
    assert!(
        rel(c.pendulum_hz, f_pend) < 1e-12,
        "{} {f_pend}",
        c.pendulum_hz
    );
    // bounce from the axial stiffness N E A / L
    let f_bounce = (N * p.e * p.area / (LENGTH_M * MASS_KG)).sqrt() / (2.0 * PI);
    assert!(
        rel(c.bounce_hz, f_bounce) < 1e-12,
        "{} {f_bounce}",
        c.bounce_hz
    );
    // eq. 2.3, n = 1
    let f_violin = (p.tension / p.mu).sqrt() / (2.0 * LENGTH_M);
    assert!(rel(c.first_violin_hz, f_violin) < 1e-12);
    let lambda = (p.e * p.i / p.tension).sqrt() / LENGTH_M;
    assert!(rel(c.bending_length_over_l, lambda) < 1e-12);
}

/// The exact modes (distributed-mass elements, Wittrick-Williams search)
/// against the closed forms with the corrections the exact elements carry.
/// Each tolerance is a few times the largest effect left out, and well
/// below the correction tested, so the test fails if the correction is
/// missing or doubled.
#[test]
fn the_exact_modes_agree_with_the_corrected_closed_forms() {
    let r = report();
    let k = &r.modes.key;
    let p = inputs();
    let lambda = (p.e * p.i / p.tension).sqrt() / LENGTH_M; // 6.65e-4
    let wire_mass = N * p.mu * LENGTH_M; // 7.7e-4 kg, eps = 1.8e-4 of the mass
    let eps = wire_mass / MASS_KG;

    // Pendulum: the body hardly turns at 0.9 Hz (pitch is at 3 Hz), so each
    // ribbon bends at both clamps, and each clamp shortens the pendulum by
    // the bending length lambda L: w^2 = g / (L (1 - 2 lambda)), f = f0 (1
    // + lambda) (the eq. 2.13 k_el, one clamp, gives only lambda / 4). Left
    // out: the ribbons' own mass, of order eps / 12 = 1.5e-5, and
    // lambda^2 = 4e-7: tolerance 5e-5, against the 6.7e-4 tested.
    let f0 = (G_N / LENGTH_M).sqrt() / (2.0 * PI);
    let f_pend = k.pendulum_x_hz.unwrap();
    let want = f0 * (1.0 + lambda);
    assert!(
        rel(f_pend, want) < 5e-5,
        "pendulum {f_pend} Hz against {want} Hz"
    );
    assert!(rel(f_pend, f0) > 5e-4, "the bending correction is seen");

    // Bounce: the ribbons' axial stiffness N E A / L against the body plus
    // a third of the ribbons' mass (Rayleigh, a rod with a heavy end mass:
    // f = f_k / sqrt(1 + eps / 3), -3.1e-5 here). Left out: terms of order
    // eps^2 = 3e-8: tolerance 1e-7.
    let k_axial = N * p.e * p.area / LENGTH_M;
    let f_bounce = k.bounce_hz.unwrap();
    let want = (k_axial / (MASS_KG + wire_mass / 3.0)).sqrt() / (2.0 * PI);
    assert!(
        rel(f_bounce, want) < 1e-7,
        "bounce {f_bounce} Hz against {want} Hz"
    );
    let bare = (k_axial / MASS_KG).sqrt() / (2.0 * PI);
    assert!(
        rel(f_bounce, bare) > 2e-5,
        "the wire-mass correction is seen"
    );
    assert!(eps < 2e-4);

    // First violin mode: the taut string of eq. 2.3, (1 / 2L) sqrt(T / mu),
    // raised by the bending stiffness of a string clamped at both ends,
    // f = f_string (1 + 2 lambda + (4 + pi^2 / 2) lambda^2) (1.33e-3 here),
    // at the ribbon's mean tension: the exact element carries half its own
    // weight on top of m g / N (the equilibrium's tension, +9e-5). Left
    // out: lambda^3 (3e-10) and the spread of the tension along the ribbon
    // (second order, 1e-8). The lowest mode of the group of four is a
    // combination that leaves the body still, so it is clamped at both
    // ends (the one that moves the 4.2 kg body is higher by about
    // N mu L / (M pi^2) = 2e-5): tolerance 1e-6.
    let t_mean = p.tension + p.mu * LENGTH_M * G_N / 2.0;
    let string = (t_mean / p.mu).sqrt() / (2.0 * LENGTH_M);
    let want = string * (1.0 + 2.0 * lambda + (4.0 + PI * PI / 2.0) * lambda * lambda);
    let f_violin = k.first_violin_hz.unwrap();
    assert!(
        rel(f_violin, want) < 1e-6,
        "violin {f_violin} Hz against {want} Hz"
    );
    assert!(
        rel(f_violin, string) > 1e-3,
        "the bending correction is seen"
    );
    assert_eq!(k.first_violin_direction, Some(gwsus::modes::Direction::X));
    assert_eq!(k.first_violin_group_size, Some(4));
    // the equilibrium carries the mean tension computed here
    for s in &r.equilibrium {
        assert!(rel(s.tension_n, t_mean) < 1e-9, "{} N", s.tension_n);
    }
}

/// The noise table's eq. 2.18 columns: both ends bending is sqrt(2) times
/// eq. 2.18 (twice the dilution), and the wire-mass column is that times
/// the square root of the string factor computed here from the eq. 2.3
/// violin mode of the inputs, (kL)^2 (1 + cos^2 kL) / (2 sin^2 kL) with kL
/// = pi f / f_1. Above 0.9 f_1 (1 kHz here) there is no closed form.
/// The exact FDT total at 100 Hz, between the pendulum and the violin
/// modes, is within 1 % of the wire-mass column (0.11 %, docs/report.md):
/// what eq. 2.18 leaves out there (stretch and torsion loss, the shape of
/// the bending near the clamps beyond the string factor) is small but not
/// rounding, so the tolerance is 1 %, against the 6 % by which the exact
/// noise exceeds `eq_2_18_both_ends` without the factor.
#[test]
fn the_noise_cross_checks_follow_the_string_factor() {
    let r = report();
    let p = inputs();
    let f1 = (p.tension / p.mu).sqrt() / (2.0 * LENGTH_M);
    let noise = r.noise.as_ref().unwrap().rows();
    assert_eq!(noise.len(), 3);
    for row in &noise {
        let f = row.frequency_hz;
        if f >= 0.9 * f1 {
            assert!(row.eq_2_18.is_none() && row.eq_2_18_with_wire_mass.is_none());
            continue;
        }
        let eq = row.eq_2_18.unwrap();
        let both = row.eq_2_18_both_ends.unwrap();
        assert!(rel(both, eq * 2f64.sqrt()) < 1e-12);
        let kl = PI * f / f1;
        let factor = kl * kl * (1.0 + kl.cos().powi(2)) / (2.0 * kl.sin().powi(2));
        let with_mass = row.eq_2_18_with_wire_mass.unwrap();
        assert!(rel(with_mass, both * factor.sqrt()) < 1e-12);
        if f == 100.0 {
            assert!(
                rel(row.total, with_mass) < 1e-2,
                "{} {with_mass}",
                row.total
            );
        }
    }
    assert!(noise.iter().any(|n| n.frequency_hz >= 0.9 * f1));
    // the factor tends to 1 as 1 - (kL)^2 / 6 at low frequency
    let x = PI * 1.0 / f1;
    let w = wire_mass_factor(1.0, f1).unwrap();
    assert!((w - (1.0 - x * x / 6.0)).abs() < x.powi(4));
    assert!(wire_mass_factor(0.96 * f1, f1).is_none());
}

/// The same model built in code (no text) gets the same report, and its
/// members' sections make it the same simple suspension; the spot study
/// takes a readout and leaves the assembly's own alone.
#[test]
fn a_model_built_in_code_gets_the_same_report() {
    let asm = Assembly::builder("AIGO test mass on four niobium ribbons")
        .temperature(300.0)
        .body(
            BodyDesc::new("tm")
                .mass(MASS_KG)
                .shape("sapphire", Shape::cylinder(0.15, 0.06, Axis::X)),
        )
        .element(
            ElementDesc::new(
                "ribbon",
                End::ground([0.005, 0.075, LENGTH_M]),
                End::body("tm", [0.005, 0.075, 0.0]),
            )
            .section(SectionDesc::ribbon(
                LENGTH_M,
                "niobium",
                THICKNESS_M,
                WIDTH_M,
                Axis::X,
            ))
            .mirror([Axis::X, Axis::Y]),
        )
        .readout(ReadoutDesc::new("tm").spot([-0.03, 0.0, 0.0]))
        .build()
        .unwrap();
    assert_eq!(simple_suspension(&asm), simple_suspension(&aigo()));
    let r = compute(&asm, "embedded AIGO model").unwrap();
    let file = report();
    assert_eq!(r.closed_form, file.closed_form);
    for (a, b) in r.modes.list.iter().zip(&file.modes.list) {
        assert!(rel(a.frequency_hz, b.frequency_hz) < 1e-12);
    }
    let before = asm.readout().cloned().unwrap();
    let moved = gwsus::report::assembly::spot_moved(&before, [0.0, 0.0, 0.005]);
    let s = spot_study(&asm, &moved).unwrap();
    assert_eq!(asm.readout(), Some(&before));
    // the study about a spot 5 mm up sees at its own centre what the
    // model's study saw at +5 mm
    let at5 = file
        .spot_study
        .as_ref()
        .unwrap()
        .vertical
        .iter()
        .find(|p| (p.offset_m - 0.005).abs() < 1e-12)
        .unwrap()
        .asd;
    assert!(rel(s.centred_asd, at5) < 1e-9);
}

/// A ribbon turned thin along y is not the chapter-2 suspension (its soft
/// direction is not the beam): no closed forms.
#[test]
fn turned_ribbons_have_no_closed_forms() {
    let turned = load_model_with_sets(
        AIGO_TOML,
        &[(
            "element.ribbon.section.1.ribbon.thin_along".into(),
            "y".into(),
        )],
    )
    .unwrap()
    .assembly;
    assert!(simple_suspension(&turned).is_none());
}
