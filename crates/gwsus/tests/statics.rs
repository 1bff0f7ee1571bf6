//! Exact static equilibrium (issue 12 item 2): members pull along their
//! current chords, blades deflect, bodies turn, all balanced by Newton's
//! method. Checked against statics done by hand on the solved geometry and
//! against closed forms. Frame: x L, y T, z V (up).

use gwsus::model::assembly::load_model;

const SLOPED: &str = include_str!("../../../examples/assembly/sloped-blades.toml");
/// The example's mass, kg.
const MASS: f64 = 20.0;
/// crates/gwsus/data/materials.toml has no gravity: the model default.
const G: f64 = 9.80665;

fn without_blades(text: &str) -> String {
    text.lines()
        .filter(|l| !l.starts_with("blade ="))
        .collect::<Vec<_>>()
        .join("\n")
}

/// A mass on four symmetric sloped wires: each tension is m g / (4 cos
/// theta) with theta the chord's angle at equilibrium, with and without
/// the blades (the linear load-sharing solve gave 55.43 N instead of 55.44 N
/// here, and 52.12 N with blades acting along the wires).
#[test]
fn sloped_wires_carry_the_weight_along_their_chords() {
    for (label, text) in [
        ("blades", SLOPED.to_string()),
        ("no blades", without_blades(SLOPED)),
    ] {
        let a = load_model(&text).unwrap().assembly;
        let eq = a.equilibrium();
        assert_eq!(eq.members.len(), 4);
        let mut vertical = 0.0;
        let mut horizontal = [0.0; 2];
        for m in &eq.members {
            let want = MASS * G / (4.0 * m.direction[2]);
            // Newton converged to rounding: 1e-9 is the issue's tolerance
            assert!(
                (m.tension_n / want - 1.0).abs() < 1e-9,
                "{label}: {} N vs m g / (4 cos theta) = {want} N",
                m.tension_n
            );
            vertical += m.tension_n * m.direction[2];
            horizontal[0] += m.tension_n * m.direction[0];
            horizontal[1] += m.tension_n * m.direction[1];
        }
        assert!((vertical / (MASS * G) - 1.0).abs() < 1e-12, "{label}");
        assert!(
            horizontal.iter().all(|h| h.abs() < 1e-9 * MASS * G),
            "{label}"
        );
        // the chord's angle is the model's to the wire's strain (T / E A,
        // 1e-3 here), so the tension is the file-geometry statics to that
        let cos_file = 0.265329983228432 / 0.30;
        let t_file = MASS * G / (4.0 * cos_file);
        let t = eq.members[0].tension_n;
        assert!((t / t_file - 1.0).abs() < 2e-3, "{label}: {t} vs {t_file}");
        eprintln!(
            "{label}: tension {t:.6} N (file-geometry statics {t_file:.6} N), {} Newton steps, residual {:.1e}",
            eq.newton_iterations, eq.residual
        );
        assert!(eq.residual < 1e-10);
    }
}

/// The stretched length of each member is its unstretched length plus T /
/// (E A / L), and a blade's tip sits where its spring balances the pull:
/// k_b (d . s) = -(T n_z) for the vertical blades of the example (rigid
/// across: the tip moves along z only).
#[test]
fn stretch_and_blade_deflection_follow_the_tension() {
    let a = load_model(SLOPED).unwrap().assembly;
    let eq = a.equilibrium();
    // steel-c85: E = 212 GPa; 300 um radius; 0.30 m
    let ka = 212e9 * std::f64::consts::PI * 300e-6 * 300e-6 / 0.30;
    let kb = 789.568352087149;
    for m in &eq.members {
        let stretch = m.length_m - 0.30;
        assert!(
            (stretch / (m.tension_n / ka) - 1.0).abs() < 1e-6,
            "{stretch} m vs {} m",
            m.tension_n / ka
        );
        let s = m.blade_deflection_m.unwrap();
        assert!(s[0].abs() < 1e-15 && s[1].abs() < 1e-15, "{s:?}");
        assert!(
            (kb * s[2] + m.tension_n * m.direction[2]).abs() < 1e-9 * m.tension_n,
            "{s:?}"
        );
    }
    // the body drops by the blade deflection plus the wire's vertical stretch
    let s = eq.members[0].blade_deflection_m.unwrap()[2];
    let m = &eq.members[0];
    let drop = eq.sag[0][2];
    let chord_rise = m.length_m * m.direction[2];
    assert!(
        (drop - (s - (chord_rise - 0.265329983228432))).abs() < 1e-12,
        "{drop} vs {s} and the chord"
    );
    assert!(eq.sag[0][3..].iter().all(|r| r.abs() < 1e-12));
}

/// Two stages with converging wires: the upper wires slope out, the lower
/// ones in. Each stage's tensions balance everything below it along the
/// solved chords.
#[test]
fn two_stages_on_converging_wires_balance_stage_by_stage() {
    let text = r#"
[model]
name = "two stages on converging wires"
elements = "massless"
[[body]]
name = "upper"
mass = "10 kg"
position = ["0 m", "0 m", "0 m"]
shape = { box = { x = "0.2 m", y = "0.2 m", z = "0.05 m" } }
[[body]]
name = "lower"
mass = "15 kg"
position = ["0 m", "0 m", "-0.4 m"]
shape = { box = { x = "0.15 m", y = "0.15 m", z = "0.1 m" } }
[[element]]
name = "top"
mirror = ["x", "y"]
top = { body = "ground", at = ["0.15 m", "0.08 m", "0.3 m"] }
bottom = { body = "upper", at = ["0.08 m", "0.08 m", "0.008280957083703577 m"] }
section = [ { length = "0.3 m", material = "steel-c85", fibre = { radius = "200 um" } } ]
[[element]]
name = "bottom"
mirror = ["x", "y"]
top = { body = "upper", at = ["0.05 m", "0.05 m", "0 m"] }
bottom = { body = "lower", at = ["0.02 m", "0.05 m", "0.0011265864964174477 m"] }
section = [ { length = "0.4 m", material = "steel-c85", fibre = { radius = "200 um" } } ]
"#;
    let a = match load_model(text) {
        Ok(m) => m.assembly,
        Err(e) => panic!("{e}"),
    };
    let eq = a.equilibrium();
    let vertical = |prefix: &str| -> f64 {
        eq.members
            .iter()
            .filter(|m| m.name.starts_with(prefix))
            .map(|m| m.tension_n * m.direction[2])
            .sum()
    };
    let lower = vertical("bottom");
    let upper = vertical("top");
    assert!((lower / (15.0 * G) - 1.0).abs() < 1e-12, "{lower}");
    assert!((upper / (25.0 * G) - 1.0).abs() < 1e-12, "{upper}");
    // the four wires of a stage share equally (mirror symmetry)
    for m in &eq.members {
        let mg = if m.name.starts_with("top") {
            25.0
        } else {
            15.0
        } * G;
        let want = mg / (4.0 * m.direction[2]);
        assert!(
            (m.tension_n / want - 1.0).abs() < 1e-9,
            "{}: {}",
            m.name,
            m.tension_n
        );
    }
}

/// A body hung from two vertical wires at unequal distances from its
/// centre of mass: the lever rule T1 a = T2 b, and the body pitches by the
/// difference of the wires' stretches over their separation.
#[test]
fn unequal_lever_arms_share_by_the_lever_rule_and_pitch_the_body() {
    let text = r#"
[model]
name = "off-centre pair"
elements = "massless"
[[body]]
name = "m"
mass = "5 kg"
shape = { box = { x = "0.3 m", y = "0.1 m", z = "0.1 m" } }
[[element]]
name = "near"
top = { body = "ground", at = ["-0.05 m", "0 m", "0.5 m"] }
bottom = { body = "m", at = ["-0.05 m", "0 m", "0 m"] }
section = [ { length = "0.5 m", material = "steel-c85", fibre = { radius = "100 um" } } ]
[[element]]
name = "far"
top = { body = "ground", at = ["0.1 m", "0 m", "0.5 m"] }
bottom = { body = "m", at = ["0.1 m", "0 m", "0 m"] }
section = [ { length = "0.5 m", material = "steel-c85", fibre = { radius = "100 um" } } ]
"#;
    let a = load_model(text).unwrap().assembly;
    let eq = a.equilibrium();
    let (t1, t2) = (eq.members[0].tension_n, eq.members[1].tension_n);
    let (arm1, arm2) = (0.05, 0.1);
    let mg = 5.0 * G;
    // lever rule: exact at the model geometry; the pitch (1e-3 rad) moves
    // the arms by 1e-6 relative
    assert!(
        (t1 / (mg * arm2 / (arm1 + arm2)) - 1.0).abs() < 1e-5,
        "{t1}"
    );
    assert!(
        (t2 / (mg * arm1 / (arm1 + arm2)) - 1.0).abs() < 1e-5,
        "{t2}"
    );
    assert!(((t1 + t2) / mg - 1.0).abs() < 1e-6);
    let ka = 212e9 * std::f64::consts::PI * 1e-8 / 0.5;
    // the near end drops more: pitch about +y lifts the +x end
    let pitch = eq.sag[0][4];
    let want = -(t1 / ka - t2 / ka) / (arm1 + arm2);
    assert!((pitch / want - 1.0).abs() < 1e-4, "{pitch} vs {want}");
}

fn one_offset_wire(x_offset: &str) -> String {
    format!(
        r#"
[model]
name = "one offset wire"
elements = "massless"
[[body]]
name = "m"
mass = "2 kg"
shape = {{ box = {{ x = "0.1 m", y = "0.1 m", z = "0.1 m" }} }}
[[element]]
name = "w"
top = {{ body = "ground", at = ["{x_offset}", "0 m", "0.52 m"] }}
bottom = {{ body = "m", at = ["{x_offset}", "0 m", "0.02 m"] }}
section = [ {{ length = "0.5 m", material = "steel-c85", fibre = {{ radius = "100 um" }} }} ]
"#
    )
}

/// One wire fixed 0.1 mm off the centre of mass, 20 mm above it: the body
/// turns by atan(0.1 / 20) = 5.0 mrad until its centre of mass hangs
/// straight below the suspension point, the tension is the weight, and a
/// warning says the dynamics is linearised at the model geometry.
#[test]
fn a_body_on_one_offset_wire_turns_until_it_hangs_below_it() {
    let a = match load_model(&one_offset_wire("0.1 mm")) {
        Ok(m) => m.assembly,
        Err(e) => panic!("{e}"),
    };
    let eq = a.equilibrium();
    let c = eq.positions_m[0];
    // closed form: centre of mass below the suspension point at x = 0.1 mm
    assert!((c[0] - 1e-4).abs() < 1e-12 && c[1].abs() < 1e-12, "{c:?}");
    let t = eq.members[0].tension_n;
    assert!((t / (2.0 * G) - 1.0).abs() < 1e-9, "{t}");
    // the suspension point is |r| above the centre of mass, on the wire's
    // stretched chord
    let r = (1e-4f64 * 1e-4 + 0.02 * 0.02).sqrt();
    let l = eq.members[0].length_m;
    assert!((0.52 - l - r - c[2]).abs() < 1e-12, "{c:?} {l}");
    let turn = eq.sag[0][4];
    assert!((turn.abs() - (1e-4f64).atan2(0.02)).abs() < 1e-12, "{turn}");
    assert!(
        eq.warnings.iter().any(|w| w.contains("turns it by")),
        "{:?}",
        eq.warnings
    );
}

/// The same wire 50 mm off the centre of mass: the equilibrium turns the
/// body by atan(50 / 20) = 1.19 rad, far from the model geometry where the
/// dynamics is linearised: refused, naming the body, its element and the
/// turn the statics found.
#[test]
fn a_body_turned_far_from_the_model_geometry_is_refused_by_name() {
    let msg = load_model(&one_offset_wire("50 mm"))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("body.m") && msg.contains("element.w"), "{msg}");
    let turn: f64 = msg
        .split("turns the body by ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("{msg}"));
    assert!((turn - 0.05f64.atan2(0.02)).abs() < 1e-4, "{turn}: {msg}");
}
