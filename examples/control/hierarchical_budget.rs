//! Thesis secs. 5.4.3, 5.5 and Table 5.4: hierarchical hold of the AIGO test
//! mass on a physical isolation chain, per-stage force spectra and RMS,
//! the actuation-noise budget (figs. 5.42-5.43) and a force table in the
//! shape of Table 5.4.
//!
//!     cargo run --release -p gwsus --example hierarchical_budget [model_error]
//!
//! The thesis gives neither the IP/CM/TM mechanical transfer functions nor
//! the split filters; everything below marked ASSUMPTION is ours (see
//! docs/control.md, "Hierarchical budget").
//!
//! Chain (ground first), horizontal (x, along the beam):
//! - IP: physical inverted pendulum, legs 0.5 m, 6 kg uniform legs; net
//!   stiffness 43.5 N/m = 1/0.023 (sec. 5.3.4: x_in/F_IP DC gain 0.023 m/N)
//!   at 0.03 Hz (Table 5.2) fixes the load carried, 1224 kg (ASSUMPTION:
//!   distributed IP top 820 kg, RL 250 kg, 3 x 40 kg, CM 30 kg, TM 4.2 kg);
//!   flexure loss angle 0.1 (Q ~ 10 as Table 5.2's 0.03 Hz mode).
//! - Roberts linkage: arms 0.5 m, pivots 0.6 m apart, bar joints 0.2 m,
//!   load point 0.1735 m above the bar: L_eff = 24.8 m, 0.1 Hz (Table 5.2),
//!   Q 10 (ASSUMPTION).
//! - three self-damped pendulums, 0.35 m, Maxwell coupling k_c = 0.1 M g/L
//!   with tau = 1/(2 pi 0.84 Hz) (Q ~ 20, as Table 5.2's low-Q modes;
//!   ASSUMPTION).
//! - CM: 30 kg on 0.4 m (examples/assembly/aigo-chain.toml), Q 300.
//! - TM: 4.2 kg on 0.3 m (examples/assembly/aigo.toml), Q 200.
//!
//! Split (sec. 5.4.3, crossovers 0.3 Hz and 5 Hz from fig. 5.36):
//! `hp1`, `hp2` Butterworth high-passes (4th order at 0.3 Hz, 2nd order at
//! 5 Hz), `l1 = 1 - hp1`... with LP = l1 l2, BP = hp1 l2, HP = hp2, l2 = 1 -
//! hp2, and l1 a Butterworth low-pass at 0.3 Hz steep enough for the IP path
//! to be proper. The IP and CM paths contain the inverse of their
//! mechanical ratio `(x_TM/F_k)/(x_TM/F_TM)` from a nominal model with
//! relative error `model_error` (default 0) on the CM and TM lengths and
//! the IP flexure.

use gwsus::control::filters::{butterworth_lowpass, lowpass_poles, zeros_term};
use gwsus::control::margins::analyse_sampled;
use gwsus::control::rms::{cumulative_rms, urban_seismic_asd};
use gwsus::control::{logspace_hz, Response, Zpk, C64, TWO_PI};
use gwsus::isolation::{Chain, Damping, Restoring, Stage};

const G: f64 = 9.80665;

fn chain(e: f64) -> Chain {
    let masses = [820.0, 250.0, 40.0, 40.0, 40.0, 30.0, 4.2];
    let load = |i: usize| masses[i..].iter().sum::<f64>();
    let (l_ip, leg) = (0.5, 6.0);
    // K = k_flex - (M + m/2) g / L = 43.5 N/m
    let k_flex = (43.5 + (load(0) + leg / 2.0) * G / l_ip) * (1.0 + e);
    let sdp = |i: usize| {
        let l = 0.35;
        Stage {
            name: format!("SDP{}", i - 1),
            mass_kg: masses[i],
            restoring: Restoring::SelfDamped {
                length_m: l,
                coupling_stiffness: 0.1 * load(i) * G / l,
                relaxation_time: 1.0 / (TWO_PI * 0.84),
            },
            q: None,
            damping: Damping::Structural,
        }
    };
    let pend = |name: &str, m: f64, l: f64, q: f64| Stage {
        name: name.into(),
        mass_kg: m,
        restoring: Restoring::Pendulum {
            length_m: l,
            wires: None,
        },
        q: Some(q),
        damping: Damping::Viscous,
    };
    Chain {
        stages: vec![
            Stage {
                name: "IP".into(),
                mass_kg: masses[0],
                restoring: Restoring::InvertedPendulum {
                    length_m: l_ip,
                    flexure_n_per_m: Some(k_flex),
                    flexure_angular: None,
                    flexure_loss_angle: 0.1 * 43.5 / k_flex,
                    leg_mass: Some(leg),
                    leg_cm: None,
                    leg_inertia: None,
                },
                q: None,
                damping: Damping::Structural,
            },
            Stage {
                name: "RL".into(),
                mass_kg: masses[1],
                restoring: Restoring::RobertsLinkage {
                    arm_length: 0.5,
                    top_separation: 0.6,
                    bottom_separation: 0.2,
                    drop: Some(-0.1735),
                },
                q: Some(10.0),
                damping: Damping::Viscous,
            },
            sdp(2),
            sdp(3),
            sdp(4),
            pend("CM", masses[5], 0.4 * (1.0 + e), 300.0),
            pend("TM", masses[6], 0.3 * (1.0 + e), 200.0),
        ],
    }
}

fn hp_butter(order: usize, f: f64) -> Result<Zpk, Box<dyn std::error::Error>> {
    let lp = butterworth_lowpass(order, f)?;
    // s^n / B(s): zeros at the origin, same poles, unit high-frequency gain
    Ok(Zpk::new(vec![C64::new(0.0, 0.0); order], lp.poles, 1.0)?)
}

fn rms(f: &[f64], a: &[f64]) -> f64 {
    cumulative_rms(f, a).map(|r| r[0]).unwrap_or(f64::NAN)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let e: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(0.0);
    let truth = chain(0.0);
    let nominal = chain(e);
    println!("# Hierarchical budget (model error {e})\n");
    // Chain modes (poles of the TM force response) vs Table 5.2.
    let g_tm = truth.force_state_space(6, 6)?;
    let mut modes: Vec<(f64, f64)> = g_tm
        .poles()?
        .iter()
        .filter(|p| p.im > 0.0)
        .map(|p| (p.norm() / TWO_PI, p.norm() / (-2.0 * p.re)))
        .collect();
    modes.sort_by(|a, b| a.0.total_cmp(&b.0));
    println!(
        "stage resonances alone (Hz): {:?}",
        truth
            .stage_frequencies_hz()?
            .iter()
            .map(|f| format!("{f:.3}"))
            .collect::<Vec<_>>()
    );
    println!(
        "chain modes (Hz, Q): {}",
        modes
            .iter()
            .map(|(f, q)| format!("{f:.3} ({q:.0})"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!("Table 5.2:           0.03 (10), 0.10 (10), 0.62 (22), 0.94 (289), 1.35 (21), 1.98 (23), 2.25 (195)\n");

    // Mechanical responses x_TM / F_k evaluated from the state spaces
    // (no polynomial or zpk conversion of the 17-state chain).
    let f = logspace_hz(1e-3, 1e4, 8000)?;
    let resp = |c: &Chain, i: usize| -> Result<Vec<C64>, Box<dyn std::error::Error>> {
        let ss = c.force_state_space(i, 6)?;
        Ok(f.iter()
            .map(|&x| ss.eval(C64::new(0.0, TWO_PI * x)))
            .collect())
    };
    let (gi, gc, gt) = (resp(&truth, 0)?, resp(&truth, 5)?, resp(&truth, 6)?);
    let (ni, nc, nt) = (resp(&nominal, 0)?, resp(&nominal, 5)?, resp(&nominal, 6)?);
    // Eq. 5.6.
    let h = lowpass_poles(0.2, 9)?
        .series(&zeros_term(1.5, 10)?)
        .series(&lowpass_poles(500.0, 5)?)
        .scaled(1e12);
    // Exactly complementary split: HP = hp2, BP = hp1 (1 - hp2), LP = (1 -
    // hp1)(1 - hp2); LP + BP + HP = 1.
    let hp1 = hp_butter(4, 0.3)?.response_hz(&f);
    let hp2 = hp_butter(2, 5.0)?.response_hz(&f);
    let one = C64::new(1.0, 0.0);
    let lp: Vec<C64> = hp1
        .iter()
        .zip(&hp2)
        .map(|(a, b)| (one - a) * (one - b))
        .collect();
    let bp: Vec<C64> = hp1.iter().zip(&hp2).map(|(a, b)| a * (one - b)).collect();
    println!("split: HP = Butterworth HP(2) at 5 Hz, BP = Butterworth HP(4) at 0.3 Hz x (1 - HP), LP = the rest");
    // Path filters (force per unit of the controller output H e) and their
    // contribution T_k to the loop (x_TM through stage k over x_TM/F_TM).
    let p_ip: Vec<C64> = (0..f.len()).map(|k| lp[k] * nt[k] / ni[k]).collect();
    let p_cm: Vec<C64> = (0..f.len()).map(|k| bp[k] * nt[k] / nc[k]).collect();
    let p_tm = hp2.clone();
    let sum: Vec<C64> = (0..f.len())
        .map(|k| p_ip[k] * gi[k] / gt[k] + p_cm[k] * gc[k] / gt[k] + p_tm[k])
        .collect();
    let (gmin, gmax) = sum.iter().fold((f64::INFINITY, 0.0f64), |(a, b), d| {
        (a.min(d.norm()), b.max(d.norm()))
    });
    let pmax = sum
        .iter()
        .map(|d| d.arg().to_degrees().abs())
        .fold(0.0, f64::max);
    println!("split sum (1 mHz - 10 kHz): gain {gmin:.4} .. {gmax:.4}, |phase| <= {pmax:.2} deg (thesis fig. 5.32: 0.75 .. 1, within 10 deg)");

    let hv = h.response_hz(&f);
    let lv_tm: Vec<C64> = gt.iter().zip(&hv).map(|(a, b)| a * b).collect();
    let lv: Vec<C64> = lv_tm.iter().zip(&sum).map(|(a, b)| a * b).collect();
    let base = analyse_sampled(&Response::new(f.clone(), lv_tm.clone())?, Some(0), 0)?;
    let hier = analyse_sampled(&Response::new(f.clone(), lv.clone())?, Some(0), 0)?;
    let last = |c: &[gwsus::control::margins::PhaseCrossing]| {
        c.last()
            .map(|c| format!("UGF {:.2} Hz, PM {:.2} deg", c.ugf_hz, c.phase_margin_deg))
    };
    println!(
        "initial lock (TM only): {:?}, stable {:?}",
        last(&base.crossings),
        base.stability.is_stable()
    );
    println!(
        "hierarchical:           {:?}, stable {:?} (thesis: ~40 Hz, 45 deg, 7.5 deg extra lag)\n",
        last(&hier.crossings),
        hier.stability.is_stable()
    );

    // Seismic motion at the TM (urban ground motion through the chain), closed loop.
    let t = truth.transmission(&f)?;
    let d: Vec<f64> = f
        .iter()
        .zip(&t.value)
        .map(|(fi, ti)| ti.norm() * urban_seismic_asd(*fi))
        .collect();
    let x_lock: Vec<f64> = d
        .iter()
        .zip(&lv_tm)
        .map(|(di, li)| di / (1.0 + li).norm())
        .collect();
    let x_hier: Vec<f64> = d
        .iter()
        .zip(&lv)
        .map(|(di, li)| di / (1.0 + li).norm())
        .collect();
    println!("TM motion RMS: open {:.3e} m, initial lock {:.3e} m, hierarchical {:.3e} m (requirement 1e-14 m)", rms(&f, &d), rms(&f, &x_lock), rms(&f, &x_hier));
    // Forces: H x_cl per path.
    let lock_force: Vec<f64> = hv.iter().zip(&x_lock).map(|(a, b)| a.norm() * b).collect();
    let drive = |p: &[C64]| -> Vec<f64> {
        (0..f.len())
            .map(|k| (p[k] * hv[k]).norm() * x_hier[k])
            .collect()
    };
    let drives = [drive(&p_ip), drive(&p_cm), drive(&p_tm)];
    let peak = |a: &[f64]| {
        let (i, v) =
            a.iter().enumerate().fold(
                (0, 0.0f64),
                |(bi, bv), (i, v)| if *v > bv { (i, *v) } else { (bi, bv) },
            );
        (v, f[i])
    };
    println!("\nforce spectra (closed loop, urban seismic):");
    println!("| path | RMS force | spectral peak (N/sqrt(Hz)) at |");
    println!("| --- | --- | --- |");
    let (pv, pf) = peak(&lock_force);
    println!(
        "| initial lock, TM | {:.3e} N | {pv:.3e} at {pf:.3} Hz |",
        rms(&f, &lock_force)
    );
    let mut hier_rms = Vec::new();
    for (name, dr) in ["IP", "CM", "TM"].iter().zip(&drives) {
        let (pv, pf) = peak(dr);
        let r = rms(&f, dr);
        hier_rms.push(r);
        println!("| hierarchical, {name} | {r:.3e} N | {pv:.3e} at {pf:.3} Hz |");
    }

    // Actuation noise (figs. 5.42-5.43): force noise = range x relative
    // noise, to TM displacement through x_TM/F_k and the sensitivity.
    // ASSUMPTION: DAC 300 nV/sqrt(Hz) on a 10 V range (3e-8 of the range,
    // sec. 5.4.1); coil drivers 1e-7 of the range /sqrt(Hz) (the thesis
    // gives no figure, only that they dominate the DAC); HV amplifier input
    // 10 nV/sqrt(Hz) on 10 V (1e-9, PA85, sec. 5.4.4) once emphasis filters
    // remove the DAC noise. Ranges: Table 5.4 (IP 0.25 N, CM 100 uN, TM 500
    // uN initial lock, 210 nN hierarchical, sec. 5.4.3).
    let probe = [1.0, 3.0, 10.0, 30.0, 100.0, 1000.0];
    let idx: Vec<usize> = probe
        .iter()
        .map(|p| f.partition_point(|x| *x < *p).min(f.len() - 1))
        .collect();
    let sens_lock: Vec<f64> = lv_tm.iter().map(|l| 1.0 / (1.0 + l).norm()).collect();
    let sens_hier: Vec<f64> = lv.iter().map(|l| 1.0 / (1.0 + l).norm()).collect();
    let curves: Vec<(&str, f64, &Vec<C64>, &Vec<f64>)> = vec![
        (
            "(3) TM electrostatic, initial lock: DAC x 500 uN",
            500e-6 * 3e-8,
            &gt,
            &sens_lock,
        ),
        (
            "(3) TM electrostatic, hierarchical: DAC x 210 nN",
            210e-9 * 3e-8,
            &gt,
            &sens_hier,
        ),
        (
            "(3) TM electrostatic, hierarchical + emphasis: HV amp x 210 nN",
            210e-9 * 1e-9,
            &gt,
            &sens_hier,
        ),
        ("(4) CM DAC x 100 uN", 100e-6 * 3e-8, &gc, &sens_hier),
        (
            "(5) CM coil driver x 100 uN",
            100e-6 * 1e-7,
            &gc,
            &sens_hier,
        ),
        ("(6) IP DAC x 0.25 N", 0.25 * 3e-8, &gi, &sens_hier),
        ("(7) IP coil driver x 0.25 N", 0.25 * 1e-7, &gi, &sens_hier),
    ];
    println!("\nactuation noise at the TM, m/sqrt(Hz):");
    print!("| source | force noise N/sqrt(Hz) |");
    for p in probe {
        print!(" {p} Hz |");
    }
    println!();
    println!("| --- | --- |{}", " --- |".repeat(probe.len()));
    for (name, fnoise, g, s) in &curves {
        print!("| {name} | {fnoise:.1e} |");
        for &k in &idx {
            print!(" {:.1e} |", fnoise * g[k].norm() * s[k]);
        }
        println!();
    }
    print!("| seismic (urban, hierarchical closed loop) | - |");
    for &k in &idx {
        print!(" {:.1e} |", x_hier[k]);
    }
    println!();

    println!("\nTable 5.4 shape (this model vs thesis):");
    println!("| | IP | CM | TM |");
    println!("| --- | --- | --- | --- |");
    println!("| Force range available (thesis) | 0.25 N | 100 uN | 500 uN |");
    println!(
        "| Initial lock hold: RMS force (thesis: 500 uN range, ~50 uN RMS) | - | - | {:.3e} N |",
        rms(&f, &lock_force)
    );
    println!("| Hierarchical hold: RMS force (thesis: 100 uN, 100 uN, 20 nN) | {:.3e} N | {:.3e} N | {:.3e} N |", hier_rms[0], hier_rms[1], hier_rms[2]);
    Ok(())
}
