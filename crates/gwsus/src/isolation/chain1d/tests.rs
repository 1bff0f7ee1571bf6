use super::*;
use crate::constants::G_N;
use crate::model::chain::load_chain;

const QUAD: &str = include_str!("../../../../../examples/assembly/quad-1d.toml");

fn one_stage(extra: &str) -> String {
    format!(
        r#"
[chain]
name = "one"
temperature = "290 K"
[[stage]]
name = "tm"
mass = "4 kg"
length = "0.3 m"
wires = 4
material = "steel-c85"
radius = "100 um"
temperature = "300 K"
{extra}
"#
    )
}

#[test]
fn single_lumped_stage_closed_form() {
    // x/F = 1 / (k - m w^2), k = (m g / L)(1 + i phi / n_dil) (thesis eqs.
    // 2.14-2.15), phi = bulk (steel-c85 has no surface model) + TE.
    let c = load_chain(&one_stage("dilution = 50")).unwrap();
    let s = &c.stages[0];
    let k0 = 4.0 * G_N / 0.3;
    for f in [0.5, 3.0, 40.0, 700.0] {
        let w = 2.0 * PI * f;
        let phi = s.bending_loss(w, LossSelect::ALL);
        assert!(phi > 2e-4, "bulk at least");
        let k = C::new(k0, k0 * phi / 50.0);
        let want = 1.0 / (k - 4.0 * w * w);
        let got = c.response(&[f]).unwrap().h_tf[0];
        assert!(
            (got - want).norm() < 1e-12 * want.norm(),
            "{f}: {got} {want}"
        );
    }
    // dilution from the bending length when not given: L / sqrt(E I / T)
    let c = load_chain(&one_stage("")).unwrap();
    let t = 4.0 * G_N / 4.0;
    let d = (212e9 * PI * 1e-4f64.powi(4) / 4.0 / t).sqrt();
    assert!((c.stages[0].dilution_factor() - 0.3 / d).abs() < 1e-9 * 0.3 / d);
}

#[test]
fn noise_equals_fdt_of_the_driving_point_response() {
    // With one temperature the spring-by-spring dissipation sum is exactly
    // 4 kB T |Im(x/F)| / w (each direction): checks the elongations.
    let c = load_chain(QUAD).unwrap();
    let f: Vec<f64> = [7.0, 13.0, 55.0, 210.0, 1234.0].to_vec();
    let r = c.response(&f).unwrap();
    for i in 0..f.len() {
        let w = 2.0 * PI * f[i];
        let h: f64 = r.noise_h.iter().map(|v| v[i]).sum();
        let want = 4.0 * K_B * 290.0 * r.h_tf[i].im.abs() / w;
        assert!((h / want - 1.0).abs() < 1e-9, "{}: {h} vs {want}", f[i]);
        let v: f64 = r.noise_v.iter().map(|v| v[i]).sum();
        let want = 4.0 * K_B * 290.0 * c.theta.powi(2) * r.v_tf[i].im.abs() / w;
        assert!((v / want - 1.0).abs() < 1e-9, "{}: {v} vs {want}", f[i]);
    }
}

#[test]
fn blade_and_wire_in_series_give_the_bounce() {
    // x_v/F_v = 1/(k_s - m w^2), 1/k_s = 1/k_b + L/(N E A): resonance at
    // sqrt(k_s/m) (loss-free stiffness; the response below has the wire's
    // small loss).
    let c = load_chain(&one_stage(
        "blade = { stiffness = \"2000 N/m\", loss = 0.0 }\n",
    ))
    .unwrap();
    let kw = 4.0 * 212e9 * PI * 1e-8 / 0.3;
    let ks = 2000.0 * kw / (2000.0 + kw);
    let s = &c.stages[0];
    let k = s.vertical_stiffness(0.0, LossSelect::NONE);
    assert!((k.re / ks - 1.0).abs() < 1e-12, "{k} vs {ks}");
    let f0 = (ks / 4.0).sqrt() / (2.0 * PI);
    // just below and above the resonance the response changes sign
    let r = c.response(&[f0 * 0.999, f0 * 1.001]).unwrap();
    assert!(r.v_tf[0].re > 0.0 && r.v_tf[1].re < 0.0, "{:?}", r.v_tf);
}

#[test]
fn continuum_stage_static_limit_and_violin_mode() {
    // Gonzalez 2000: k_h -> N T / (L - 2 d) as w -> 0; the first violin mode
    // (loss-free pole of k_h, sin kL = 2 k d cos kL) is near
    // (1/2L) sqrt(T / rho A) (1 + 2 d / L).
    let c = load_chain(&one_stage("model = \"continuum\"\n")).unwrap();
    let s = &c.stages[0];
    let t = s.tension_n;
    let d = s.bending_length();
    let k = s.horizontal_stiffness(2.0 * PI * 1e-3, LossSelect::NONE);
    let want = 4.0 * t / (0.3 - 2.0 * d);
    assert!((k.re / want - 1.0).abs() < 1e-6, "{k} vs {want}");
    let mu = 7800.0 * PI * 1e-8;
    let fv = (t / mu).sqrt() / 0.6 * (1.0 + 2.0 * d / 0.3);
    let below = s
        .horizontal_stiffness(2.0 * PI * fv * 0.99, LossSelect::NONE)
        .re;
    let above = s
        .horizontal_stiffness(2.0 * PI * fv * 1.01, LossSelect::NONE)
        .re;
    assert!(below < 0.0 && above > 0.0, "{below} {above} around {fv} Hz");
    // and the static vertical spring is the axial stiffness N E A / L
    let kv = s.vertical_stiffness(2.0 * PI * 1e-3, LossSelect::NONE).re;
    let want = 4.0 * 212e9 * PI * 1e-8 / 0.3;
    assert!((kv / want - 1.0).abs() < 1e-6, "{kv} vs {want}");
}

#[test]
fn bad_chain_input_names_the_field() {
    let e = load_chain(&one_stage("model = \"exact\"\n")).unwrap_err();
    assert!(e.to_string().contains("stage.tm.model"), "{e}");
    let e = load_chain(&one_stage("wire_vertical = false\n")).unwrap_err();
    assert!(e.to_string().contains("stage.tm.wire_vertical"), "{e}");
    let e = load_chain(&one_stage(
        "taper = { radius = \"1 mm\", length = \"0.2 m\" }\n",
    ))
    .unwrap_err();
    assert!(e.to_string().contains("stage.tm.taper.length"), "{e}");
    let e = load_chain(&one_stage("blade = { stiffness = \"0 N/m\" }\n")).unwrap_err();
    assert!(e.to_string().contains("stage.tm.blade.stiffness"), "{e}");
    let e =
        load_chain(&QUAD.replace("pygwinc-silica\"\nradius", "unobtainium\"\nradius")).unwrap_err();
    assert!(e.to_string().contains("stage.tm.material"), "{e}");
    let e = load_chain(&one_stage(""))
        .unwrap()
        .response(&[0.0])
        .unwrap_err();
    assert!(e.to_string().contains("freq"), "{e}");
}

#[test]
fn prepared_loss_curves_match_the_loss_functions() {
    // The fast loop's Debye-peak curves against the material loss functions
    // (crate::material::loss) and the blade's own loss angle.
    use crate::material::loss::{thermoelastic_loss, LossOptions};
    let c = load_chain(QUAD).unwrap();
    for s in &c.stages {
        let end = Profile::Round {
            radius: s.taper.map(|t| t.0).unwrap_or(s.radius_m),
        };
        let motion = Motion::Bending(BendDir::AcrossThickness);
        let opts = LossOptions {
            temperature_k: Some(s.temperature_k),
            nonlinear_stress_pa: Some(s.tension_n / end.area()),
            ..LossOptions::default()
        };
        for f in [5.0, 50.0, 500.0, 3000.0] {
            let w = 2.0 * PI * f;
            let want = s.material.loss_bulk
                + surface_loss(&s.material, &end, motion, 1)
                + thermoelastic_loss(&s.material, &end, motion, f, &opts);
            let got = s.bending_loss(w, LossSelect::ALL);
            assert!(
                (got / want - 1.0).abs() < 1e-12,
                "{} {f}: {got} {want}",
                s.name
            );
            if let Some(b) = &s.blade {
                let want = b.loss_angle(w, LossSelect::ALL);
                let got = blade_curve(b, LossSelect::ALL).at(w);
                assert!((got / want - 1.0).abs() < 1e-12, "{} blade {f}", s.name);
                let kv = s.vertical_stiffness(w, LossSelect::ALL);
                let kb = b.stiffness(w, LossSelect::ALL);
                assert!((kv - kb).norm() < 1e-12 * kb.norm(), "pygwinc: blade alone");
            }
        }
    }
}

#[test]
fn fast_complex_tangent_is_the_tangent() {
    for z in [
        C::new(0.3, 1e-8),
        C::new(std::f64::consts::FRAC_PI_2 - 1e-4, 2e-9),
        C::new(-2.0, 0.5),
        C::new(4.0, -1e-3),
    ] {
        // sin/cos has no cancellation near the pole (num-complex's tan,
        // (sin 2a + i sinh 2b) / (cos 2a + cosh 2b), has)
        let want = z.sin() / z.cos();
        assert!((tan_c(z) - want).norm() < 1e-12 * want.norm(), "{z}");
    }
}

#[test]
fn fast_helpers_match_num_complex() {
    for phi in [0.0, 1e-9, 3e-4, 0.2, -0.1] {
        let want = C::new(1.0, phi).sqrt();
        assert!((sqrt_1_i(phi) - want).norm() < 1e-15, "{phi}");
    }
    let z = C::new(3.0, -4e-7);
    assert!((recip(z) - 1.0 / z).norm() < 1e-16);
}

#[test]
fn two_stage_chain_against_dense_solve() {
    // [k1 + k2 - m1 w^2, -k2; -k2, k2 - m2 w^2] x = [0, 1]: x2 and the
    // elongations x1, x2 - x1, by Cramer's rule.
    let k = [C::new(700.0, 0.3), C::new(150.0, 0.02)];
    let m = [10.0, 4.0];
    for f in [0.5, 1.1, 3.0, 80.0] {
        let w: f64 = 2.0 * PI * f;
        let a11 = k[0] + k[1] - m[0] * w * w;
        let a22 = k[1] - m[1] * w * w;
        let det = a11 * a22 - k[1] * k[1];
        let x2 = a11 / det;
        let x1 = k[1] / det;
        let mut u = [C::new(0.0, 0.0); 2];
        let mut g = [C::new(0.0, 0.0); 4];
        let h = solve_chain(&k, &m, w, &mut g, &mut u);
        assert!((h - x2).norm() < 1e-12 * x2.norm(), "{f}");
        assert!((u[0] - x1).norm() < 1e-12 * x1.norm(), "{f}");
        assert!((u[1] - (x2 - x1)).norm() < 1e-12 * (x2 - x1).norm(), "{f}");
    }
}

#[test]
fn small_argument_tanh_series_is_the_tanh() {
    for x in [0.0f64, 1e-12, -3e-7, 5e-4, -9.99e-4, 1e-3, 0.3] {
        let want = x.tanh();
        assert!((tanh(x) - want).abs() <= 3e-16 * want.abs(), "{x}");
    }
}

#[test]
fn blocks_and_parallel_chunks_equal_single_frequency_solves() {
    // 1601 frequencies: three parallel chunks, the last block of the last
    // chunk padded. Every frequency is evaluated by the same operations as
    // a lone one, so the results must be identical.
    let c = load_chain(QUAD).unwrap();
    let f = crate::assembly::response::log_space(0.05, 4000.0, 1601);
    let all = c.response(&f).unwrap();
    for (i, &fi) in f.iter().enumerate() {
        let one = c.response(&[fi]).unwrap();
        assert_eq!(all.h_tf[i], one.h_tf[0], "{fi}");
        assert_eq!(all.v_tf[i], one.v_tf[0], "{fi}");
        assert_eq!(all.noise[i], one.noise[0], "{fi}");
        for j in 0..c.stages.len() {
            assert_eq!(all.noise_h[j][i], one.noise_h[j][0], "{fi} stage {j}");
            assert_eq!(all.noise_v[j][i], one.noise_v[j][0], "{fi} stage {j}");
        }
    }
}

#[test]
fn small_loss_sqrt_series_is_the_square_root() {
    for phi in [1e-12, -2e-7, 5e-5, -9.9e-5, 1e-4, 2e-3] {
        let want = C::new(1.0, phi).sqrt();
        let got = sqrt_1_i(phi);
        assert!((got.re - want.re).abs() <= 2.3e-16, "{phi}");
        assert!((got.im - want.im).abs() <= 3e-16 * want.im.abs(), "{phi}");
    }
}

/// The typed builder and the chain file give the same chain (issue 11
/// item 2), and its errors name the field as the file spells it.
#[test]
fn builder_chain_is_the_file_chain() {
    use crate::assembly::builder::BladeDesc;
    let text = r#"
[chain]
name = "two stages"
temperature = "300 K"
vh_coupling = 1e-3

[[stage]]
name = "pum"
mass = "40 kg"
length = "0.34 m"
wires = 4
material = "steel-c85"
radius = "300 um"
blade = { stiffness = "5000 N/m", loss = 1e-4 }

[[stage]]
name = "tm"
mass = "40 kg"
length = "0.6 m"
wires = 4
material = "fused-silica"
radius = "200 um"
taper = { radius = "400 um", length = "20 mm" }
model = "continuum"
temperature = "300 K"
"#;
    let from_file = load_chain(text).unwrap();
    let mut blade = BladeDesc::new(5000.0);
    blade.loss = Some(1e-4);
    let built = Chain1d::builder("two stages")
        .temperature(300.0)
        .vh_coupling(1e-3)
        .stage(StageDesc::new("pum", 40.0, 0.34, 4, "steel-c85", 300e-6).blade(blade))
        .stage(
            StageDesc::new("tm", 40.0, 0.6, 4, "fused-silica", 200e-6)
                .taper(400e-6, 0.02)
                .continuum()
                .temperature(300.0),
        )
        .build()
        .unwrap();
    assert_eq!(built, from_file);
    // tensions from the loads below: 80 kg on the upper four wires
    assert!((built.stages[0].tension_n - 80.0 * G_N / 4.0).abs() < 1e-12);
    let e = Chain1d::builder("x")
        .stage(StageDesc::new("tm", 40.0, -0.6, 4, "fused-silica", 200e-6))
        .build()
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("stage.tm.length: -0.6"), "{e}");
    let e = Chain1d::builder("x")
        .temperature(0.0)
        .stage(StageDesc::new("tm", 40.0, 0.6, 4, "fused-silica", 200e-6))
        .build()
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("chain.temperature"), "{e}");
    let e = Chain1d::builder("x").build().unwrap_err().to_string();
    assert!(e.contains("at least one stage"), "{e}");
}

#[test]
fn ribbon_stage_geometry_and_loss_closed_form() {
    // Four fused-silica ribbons, w = 1 mm, t = 100 um, as pygwinc's
    // wireGeometry / wireTELoss write them out: area w t, I = w t^3 / 12,
    // d_bend = sqrt(E I / T); horizontal loss phi (1 + mu_h d_s) + TE with
    // mu_h = 2 (w + t) / (w t) (3 N w + t) / (N w + t) and tau = rho C
    // t^2 / (pi^2 K) (Gretarsson et al. 2000 eq. 6; thesis eqs. 2.6-2.10).
    let (w, t, n) = (1e-3, 100e-6, 4.0);
    let c = Chain1d::builder("ribbons")
        .temperature(300.0)
        .stage(StageDesc::new("tm", 10.0, 0.4, 4, "fused-silica", 1.0).ribbon(w, t))
        .build()
        .unwrap();
    let s = &c.stages[0];
    let m = &s.material;
    let tension = 10.0 * G_N / n;
    assert!((s.tension_n / tension - 1.0).abs() < 1e-15);
    let d = (m.youngs_modulus_pa * w * t.powi(3) / 12.0 / tension).sqrt();
    assert!((s.bending_length() / d - 1.0).abs() < 1e-14);
    assert!((s.dilution_factor() / (0.4 / d) - 1.0).abs() < 1e-14);
    let mu_h = 2.0 * (w + t) / (w * t) * (3.0 * n * w + t) / (n * w + t);
    let ds = m.dissipation_depth_m.unwrap_or(0.0);
    let curve = s.bending_loss_curve(LossSelect::ALL);
    let want = m.loss_bulk * (1.0 + mu_h * ds);
    assert!(
        (curve.constant / want - 1.0).abs() < 1e-12,
        "{} vs {want}",
        curve.constant
    );
    let tau = m.density_kg_m3 * m.specific_heat_j_per_kg_k * t * t
        / (PI * PI * m.thermal_conductivity_w_per_m_k);
    assert!((curve.tau / tau - 1.0).abs() < 1e-12);
    // above the pendulum mode, below the violin modes: the free mass
    let r = c.response(&[30.0]).unwrap();
    let om = 2.0 * PI * 30.0;
    assert!((r.h_tf[0].re * 10.0 * om * om + 1.0).abs() < 1e-2);
    // a ribbon stage cannot also be tapered
    let e = Chain1d::builder("bad")
        .stage(
            StageDesc::new("tm", 10.0, 0.4, 4, "fused-silica", 1.0)
                .ribbon(w, t)
                .taper(2e-4, 0.01),
        )
        .build()
        .unwrap_err();
    assert!(e.to_string().starts_with("stage.tm.taper:"), "{e}");
    let e = Chain1d::builder("bad")
        .stage(StageDesc::new("tm", 10.0, 0.4, 4, "fused-silica", 1.0).ribbon(w, -t))
        .build()
        .unwrap_err();
    assert!(
        e.to_string().starts_with("stage.tm.ribbon.thickness:"),
        "{e}"
    );
}
