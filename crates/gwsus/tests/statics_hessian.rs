//! The exact statics and the lumped modes of a two-stage chain on
//! converging wires against an independent potential-energy Hessian (issue
//! 12 item 2; validation/statics/).
//!
//! `validation/statics/hessian_modes.json` is written by
//! `validation/statics/hessian.py`, which builds V = sum m g z + sum over the
//! wires of 1/2 k_a (l - L0)^2 + the tensioned-beam bending energy of the
//! clamps relative to the chord + the torsion energy, from the physics and
//! the model file alone (not from gwsus's assembly code), solves grad V = 0
//! by Newton and takes the Hessian there (complex-step gradient, fourth-order
//! central differences: halving the step moves the frequencies by 2e-12
//! (steel) and 1e-10 (low strain)). It also gives, as diagnostics, the same
//! energy linearised at the model geometry with the equilibrium tensions as
//! constant pulls along the chords (what docs/model.md says gwsus does), and
//! the tensions of a statics that leaves the bending out (the wires pull
//! along their chords, as docs/model.md says gwsus's statics does).
//!
//! Two models: `two_stage.toml` (steel-c85, wire strain up to 2.4e-3) and
//! `two_stage_stiff.toml` (gravity / 1000, exactly the model with E and G
//! x 1000: strain up to 2.4e-6). Two more whose equilibrium TURNS the body
//! (-6.5 mrad and -3.4 mrad in pitch): `tilted.toml` (one 4 kg box on a
//! pair of steel wires 0.2 mm off its centre of mass in x) and
//! `tilted_stiff.toml` (the same with gravity / 1000), and
//! `tilted_two_stage.toml` (a 3 kg box hung below it the same way, both
//! pitched, -6.5 and +7.7 mrad); for these the
//! script's mass matrix is J^T (R0 I R0^T) J in its coordinates (J the left
//! Jacobian of SO(3) at the turn), and it also gives the linearisation about
//! UNBENT members at the same turned pose (`modes_unbent_space_frame`: the
//! clamps' pre-bend and pre-twist at the equilibrium dropped, in space-frame
//! rotation coordinates), which is what `linearise = "equilibrium"` claims
//! to be.

use gwsus::model::assembly::load_model;
use serde::Deserialize;
use std::f64::consts::PI;

const JSON: &str = include_str!("../../../validation/statics/hessian_modes.json");
const STEEL: &str = include_str!("../../../validation/statics/two_stage.toml");
const STIFF: &str = include_str!("../../../validation/statics/two_stage_stiff.toml");
const TILTED: &str = include_str!("../../../validation/statics/tilted.toml");
const TILTED_STIFF: &str = include_str!("../../../validation/statics/tilted_stiff.toml");
const TILTED_TWO: &str = include_str!("../../../validation/statics/tilted_two_stage.toml");

/// steel-c85 Young's modulus (crates/gwsus/data/materials.toml) and the fibre
/// radius of the two-stage models, SI.
const E: f64 = 212e9;
const RADIUS: f64 = 200e-6;
/// The wire radius and length of the tilted models, SI.
const TILTED_RADIUS: f64 = 100e-6;
const TILTED_LENGTH: f64 = 0.3;

#[derive(Deserialize)]
struct Reference {
    variants: Variants,
}

#[derive(Deserialize)]
struct Variants {
    steel: Variant,
    stiff: Variant,
    tilted: Variant,
    tilted_stiff: Variant,
    tilted_two_stage: Variant,
}

#[derive(Deserialize)]
struct Variant {
    members: Vec<Member>,
    /// the Hessian at the equilibrium
    modes: Vec<Mode>,
    /// the linearisation at the model geometry, the script's tensions
    modes_model_geometry: Vec<Mode>,
    /// the same with the tensions of a statics without bending
    modes_model_geometry_chord_tensions: Vec<Mode>,
    /// turned models only: each body's rotation vector at the equilibrium
    #[serde(default)]
    rotation_vector_rad: std::collections::BTreeMap<String, [f64; 3]>,
    /// turned models only: |J_left - finite differences of R| / |J|
    #[serde(default)]
    left_jacobian_check: f64,
    /// turned models only: the linearisation about unbent members at the
    /// turned pose (space-frame rotation coordinates)
    #[serde(default)]
    modes_unbent_space_frame: Vec<Mode>,
    /// turned models only: the Hessian with M = diag(m, I) (inertia not
    /// turned)
    #[serde(default)]
    modes_mass_not_turned: Vec<Mode>,
}

#[derive(Deserialize)]
struct Member {
    name: String,
    tension_n: f64,
    tension_without_bending_n: f64,
    strain: f64,
    chord_angle_model_rad: f64,
    chord_angle_rad: f64,
}

#[derive(Deserialize)]
struct Mode {
    frequency_hz: f64,
}

fn reference() -> Reference {
    serde_json::from_str(JSON).unwrap()
}

/// The model with `[model] linearise = "equilibrium"`: the statics with
/// the clamps' bending and the dynamics linearised about the equilibrium.
fn about_equilibrium(text: &str) -> String {
    assert!(text.contains("[model]\n"));
    text.replacen("[model]\n", "[model]\nlinearise = \"equilibrium\"\n", 1)
}

/// gwsus's 6 per body lumped-model frequencies (Cholesky eigenvalues of K,
/// M), checked against the Wittrick-Williams search on D(w) to 1e-9.
fn gwsus_modes(text: &str) -> Vec<f64> {
    let a = load_model(text).unwrap().assembly;
    let lumped: Vec<f64> = a
        .lumped()
        .unwrap()
        .modes()
        .unwrap()
        .iter()
        .map(|m| m.frequency_hz)
        .collect();
    let ww = a.modes(1000.0).unwrap();
    assert_eq!(lumped.len(), 6 * a.bodies().len());
    assert_eq!(ww.len(), lumped.len());
    for (l, w) in lumped.iter().zip(&ww) {
        assert!(
            (w.frequency_hz / l - 1.0).abs() < 1e-9,
            "{l} {}",
            w.frequency_hz
        );
    }
    lumped
}

/// Largest |gwsus / reference - 1| over the 12 modes (both in frequency order).
fn worst(gwsus: &[f64], reference: &[Mode]) -> f64 {
    assert_eq!(reference.len(), gwsus.len());
    gwsus
        .iter()
        .zip(reference)
        .map(|(g, r)| (g / r.frequency_hz - 1.0).abs())
        .fold(0.0, f64::max)
}

fn max_strain(v: &Variant) -> f64 {
    v.members.iter().map(|m| m.strain).fold(0.0, f64::max)
}

/// Every mode against the three references of one variant. `equilibrium_tol`:
/// the known difference, gwsus linearising at the model geometry (the sag
/// changes the geometry by the strain): 3 x the largest wire strain (measured
/// 0.93 x for steel, 0.99 x at low strain).
fn check(text: &str, v: &Variant) {
    let f = gwsus_modes(text);
    let strain = max_strain(v);
    let eq = worst(&f, &v.modes);
    assert!(
        eq < 3.0 * strain,
        "equilibrium Hessian: {eq:e} (strain {strain:e})"
    );
    // the model-geometry linearisation with the tensions of a statics that
    // pulls along the chords: everything gwsus does; 1e-9 covers the
    // script's differences (1e-10) and gwsus's statics residual (1e-10 of
    // the weight) with margin (measured 1.2e-12 steel, 5.0e-11 low strain)
    let chord = worst(&f, &v.modes_model_geometry_chord_tensions);
    assert!(chord < 1e-9, "model geometry, chord tensions: {chord:e}");
    // with the script's own tensions (bending in the statics too) the
    // frequencies move by about half the tensions' relative difference
    // (pendulum f ~ sqrt(T)), below 1e-6 (measured 6.1e-7 steel, 2.3e-8 low
    // strain)
    let model = worst(&f, &v.modes_model_geometry);
    assert!(model < 1e-6, "model geometry: {model:e}");
    // linearise = "equilibrium": every mode to 1e-6 (issue 12's check).
    // What is left is the clamps' pre-bend at the equilibrium (the chord
    // turned by the sag against clamps fixed to the bodies), whose
    // second-order energy the reference has and a linearisation about an
    // unbent member does not: of the order (lambda / L) x the chord's turn
    // (measured 4.3e-7 steel, 1.2e-8 low strain; it was 2.19e-3 and 2.33e-6
    // at the model geometry).
    let f = gwsus_modes(&about_equilibrium(text));
    let eq = worst(&f, &v.modes);
    assert!(eq < 1e-6, "linearised about the equilibrium: {eq:e}");
}

#[test]
fn steel_chain_modes_match_the_energy_hessian_to_the_wire_strain() {
    check(STEEL, &reference().variants.steel);
}

#[test]
fn low_strain_chain_modes_match_the_energy_hessian() {
    let r = reference();
    let strain = max_strain(&r.variants.stiff);
    assert!(strain < 3e-6, "{strain}");
    check(STIFF, &r.variants.stiff);
}

/// The tensions: gwsus's statics leaves the bending stiffness of the clamps
/// out (docs/model.md), which moves a tension by about 2 (lambda / L) alpha
/// (lambda = sqrt(E I / T), alpha the chord's turn from the model geometry):
/// asserted against the script's full statics below that bound per wire
/// (measured 1.9e-6 of 7.8e-6, 1.1e-7 of 1.4e-6 for steel), and against the
/// script's statics without bending to 1e-9 (its residual; measured 7e-14
/// steel, 1.0e-10 low strain).
#[test]
fn chain_tensions_match_the_energy_statics() {
    let r = reference();
    for (text, v) in [(STEEL, &r.variants.steel), (STIFF, &r.variants.stiff)] {
        let a = load_model(text).unwrap().assembly;
        let eq = a.equilibrium();
        assert_eq!(eq.members.len(), v.members.len());
        for m in &v.members {
            let g = eq.members.iter().find(|x| x.name == m.name).unwrap();
            let length = if m.name.starts_with("top") { 0.3 } else { 0.4 };
            let lambda = (E * PI * RADIUS.powi(4) / 4.0 / m.tension_n).sqrt();
            let alpha = (m.chord_angle_model_rad - m.chord_angle_rad).abs();
            let bound = 2.0 * lambda / length * alpha;
            let full = (g.tension_n / m.tension_n - 1.0).abs();
            assert!(full < bound, "{}: {full:e} (bound {bound:e})", m.name);
            let chord = (g.tension_n / m.tension_without_bending_n - 1.0).abs();
            assert!(chord < 1e-9, "{}: {chord:e}", m.name);
        }
        // with the clamps' bending in the statics (linearise =
        // "equilibrium"): the script's full statics to 1e-9 (measured 6e-11
        // steel, 2e-11 low strain; the script's bending coefficients are at
        // the stretched length, gwsus's statics at the unstretched one, a
        // difference of the strain times the bending's 2e-6 share)
        let a = load_model(&about_equilibrium(text)).unwrap().assembly;
        let eq = a.equilibrium();
        for m in &v.members {
            let g = eq.members.iter().find(|x| x.name == m.name).unwrap();
            let full = (g.tension_n / m.tension_n - 1.0).abs();
            assert!(full < 1e-9, "{} (bending in the statics): {full:e}", m.name);
        }
    }
}

/// Bodies that turn at their equilibrium (`tilted.toml`, `tilted_stiff.toml`,
/// `tilted_two_stage.toml`):
/// gwsus's `linearise = "equilibrium"` (offsets and inertia turned, members
/// along their chords, stretched) against the Hessian.
///
/// - The statics: the turn (-6.5 mrad, -3.4 mrad) against the script's
///   within the wire strain (both include the clamps' bending, gwsus's
///   coefficients at L0, the script's at the stretched length; measured
///   2.7e-7 at strain 2.9e-3, 1.4e-7 at strain 2.9e-6), and the turn
///   warning is gwsus's only complaint.
/// - Against the linearisation about unbent members at the same pose, which
///   is what gwsus claims to do: 2e-8 (steel; measured 4.5e-9 in yaw, the
///   script's differences and gwsus's statics residual give 1e-10
///   elsewhere), 2e-6 (low strain; measured 6.2e-7, in the near-degenerate
///   T / Y pair, 0.034 and 0.037 Hz, not accounted for, 5 % of the
///   pre-bend's effect below) and 2e-7 (two stages; measured 4.9e-8, lower
///   yaw).
/// - Against the full Hessian: what is left is the clamps' pre-bend at the
///   turned pose (the bottom clamps, fixed to the body along the model
///   chord, are bent by the body's turn), whose second-order energy the
///   reference has: below (lambda / L) x turn, the largest of each (2.0e-5
///   steel, 3.3e-4 low strain, 2.7e-5 two stages; measured 1.4e-6, 1.2e-5,
///   2.5e-6); it scales with lambda (a 70 um steel wire: 7.4e-7).
/// - The turn matters: the default (model geometry) is off the unbent
///   linearisation by more than 10 x the tolerance above (measured 1.6e-3
///   steel, mostly the strain 2.9e-3; 3.1e-5 low strain, where the strain
///   is 2.9e-6, so more than 5 x the strain is asserted there: the turn,
///   not the stretch); the reference with the inertia left unturned is off
///   gwsus by more than 1e-6 (measured 1.1e-5 steel, 1.4e-5 low strain,
///   1.5e-5 two stages).
#[test]
fn turned_body_modes_match_the_energy_hessian_about_the_turned_pose() {
    let r = reference();
    for (name, text, v, unbent_tol) in [
        ("steel", TILTED, &r.variants.tilted, 2e-8),
        ("low strain", TILTED_STIFF, &r.variants.tilted_stiff, 2e-6),
        ("two stages", TILTED_TWO, &r.variants.tilted_two_stage, 2e-7),
    ] {
        // the script's left-Jacobian convention, by finite differences of R
        // (central, step 1e-6: exact to 1e-12)
        assert!(
            v.left_jacobian_check < 1e-10,
            "{name}: {}",
            v.left_jacobian_check
        );
        let text_eq = about_equilibrium(text);
        let loaded = load_model(&text_eq).unwrap();
        let a = &loaded.assembly;
        let eq = a.equilibrium();
        // one warning per body, the turn, and nothing else
        assert_eq!(
            eq.warnings.len(),
            a.bodies().len(),
            "{name}: {:?}",
            eq.warnings
        );
        assert!(
            eq.warnings.iter().all(|w| w.contains("turns it by")),
            "{:?}",
            eq.warnings
        );
        let strain = max_strain(v);
        let mut turn: f64 = 0.0;
        for (b, pose) in a.bodies().iter().zip(&eq.sag) {
            let turn_ref = v.rotation_vector_rad[&b.name];
            let t = (pose[3] * pose[3] + pose[4] * pose[4] + pose[5] * pose[5]).sqrt();
            assert!(t > 1e-3 && t < 0.1, "{name}: {t}");
            turn = turn.max(t);
            // gwsus's statics takes the bending coefficients at L0, the
            // script at the stretched length: a difference of the strain in
            // the bending moments, which hold only part of the pitch
            assert!(
                (pose[4] / turn_ref[1] - 1.0).abs() < strain,
                "{name}: pitch {} against {}",
                pose[4],
                turn_ref[1]
            );
        }
        let f_eq = gwsus_modes(&text_eq);
        let f_model = gwsus_modes(text);
        let unbent = worst(&f_eq, &v.modes_unbent_space_frame);
        assert!(unbent < unbent_tol, "{name}: unbent members: {unbent:e}");
        let lambda = v
            .members
            .iter()
            .map(|m| (E * PI * TILTED_RADIUS.powi(4) / 4.0 / m.tension_n).sqrt())
            .fold(0.0, f64::max);
        let prebend = lambda / TILTED_LENGTH * turn;
        let full = worst(&f_eq, &v.modes);
        assert!(
            full < prebend,
            "{name}: Hessian {full:e} (pre-bend {prebend:e})"
        );
        let default = worst(&f_model, &v.modes_unbent_space_frame);
        assert!(
            default > 10.0 * unbent_tol,
            "{name}: default {default:e}, equilibrium {unbent:e}"
        );
        if strain < 1e-5 {
            // at low strain the stretch cannot make the difference
            assert!(
                default > 5.0 * strain,
                "{name}: default {default:e}, strain {strain:e}"
            );
        }
        let not_turned = worst(&f_eq, &v.modes_mass_not_turned);
        assert!(
            not_turned > 1e-6,
            "{name}: inertia not turned {not_turned:e}"
        );
    }
}
