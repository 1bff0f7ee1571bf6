//! Thesis secs. 5.4.2-5.4.3: hierarchical split of the initial-lock filter
//! (eq. 5.6) into IP, CM and TM paths on an illustrative three-stage chain.
//!
//!     cargo run -p gwsus --example hierarchical [relative_model_error]
//!
//! The chain (our assumption; the thesis does not give the AIGO stage
//! transfer functions): inverse pendulum 100 kg at 0.03 Hz (Q 10), control
//! mass 40 kg on a 0.5 m pendulum (Q 100), test mass 4.2 kg on 0.3 m
//! (Q 100), viscous damping. The split is complementary by construction
//! (LP = l1 l2, BP = (1 - l1) l2, HP = 1 - l2, l1 4th-order at 0.3 Hz, l2
//! 2nd-order at 5 Hz, Butterworth), and the IP and CM paths include the
//! inverse of their mechanical ratio computed from a *nominal* model that
//! is off by a relative error given as the first argument (default 1 %: pendulum lengths, IP frequency). The sum would be exactly
//! 1 with a perfect model; the model error makes it depart, and the
//! margins of the hierarchical loop are computed on the sampled response
//! with the Nyquist criterion.

use gwsus::control::filters::{
    butterworth_lowpass, complementary_split, lowpass_poles, zeros_term,
};
use gwsus::control::hierarchy::{HierarchicalSplit, SplitPath};
use gwsus::control::margins::{analyse_rational, analyse_sampled};
use gwsus::control::rms::{cumulative_rms, urban_seismic_asd};
use gwsus::control::{logspace_hz, Response, Zpk, C64};
use gwsus::isolation::{Chain, Damping, Restoring, Stage};

fn stage(name: &str, mass_kg: f64, restoring: Restoring, q: f64) -> Stage {
    Stage {
        name: name.into(),
        mass_kg,
        restoring,
        q: Some(q),
        damping: Damping::Viscous,
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let chain = Chain {
        stages: vec![
            stage("IP", 100.0, Restoring::Resonance { f0_hz: 0.03 }, 10.0),
            stage(
                "CM",
                40.0,
                Restoring::Pendulum {
                    length_m: 0.5,
                    wires: None,
                },
                100.0,
            ),
            stage(
                "TM",
                4.2,
                Restoring::Pendulum {
                    length_m: 0.3,
                    wires: None,
                },
                100.0,
            ),
        ],
    };
    // Relative model error, first argument (default 0.01).
    let e: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(0.01);
    let nominal = Chain {
        stages: vec![
            stage(
                "IP",
                100.0,
                Restoring::Resonance {
                    f0_hz: 0.03 * (1.0 + e),
                },
                10.0,
            ),
            stage(
                "CM",
                40.0,
                Restoring::Pendulum {
                    length_m: 0.5 * (1.0 + e),
                    wires: None,
                },
                100.0,
            ),
            stage(
                "TM",
                4.2,
                Restoring::Pendulum {
                    length_m: 0.3 * (1.0 + e),
                    wires: None,
                },
                100.0,
            ),
        ],
    };
    println!("model error {e}");
    let g = |c: &Chain, input: usize| -> Result<Zpk, Box<dyn std::error::Error>> {
        Ok(c.force_state_space(input, 2)?.to_zpk()?)
    };
    let (g_ip, g_cm, g_tm) = (g(&chain, 0)?, g(&chain, 1)?, g(&chain, 2)?);
    let (n_ip, n_cm, n_tm) = (g(&nominal, 0)?, g(&nominal, 1)?, g(&nominal, 2)?);
    // Eq. 5.6 filter.
    let h = lowpass_poles(0.2, 9)?
        .series(&zeros_term(1.5, 10)?)
        .series(&lowpass_poles(500.0, 5)?)
        .scaled(1e12);
    let l = g_tm.series(&h);
    let base = analyse_rational(&l)?;
    println!("initial lock (TM only): {:?}", base.crossings);
    let r_ip = g_ip.series(&g_tm.inverse()?);
    let r_cm = g_cm.series(&g_tm.inverse()?);
    let inv_ip = n_tm.series(&n_ip.inverse()?);
    let inv_cm = n_tm.series(&n_cm.inverse()?);
    let [lp, bp, hp] =
        complementary_split(&butterworth_lowpass(4, 0.3)?, &butterworth_lowpass(2, 5.0)?)?;
    let split = HierarchicalSplit {
        paths: vec![
            SplitPath {
                name: "IP".into(),
                filter: lp.series(&inv_ip),
                mechanics: r_ip,
            },
            SplitPath {
                name: "CM".into(),
                filter: bp.series(&inv_cm),
                mechanics: r_cm,
            },
            SplitPath {
                name: "TM".into(),
                filter: hp,
                mechanics: Zpk::gain(1.0),
            },
        ],
    };
    let f = logspace_hz(1e-3, 1e4, 6000)?;
    let dep = split.departure(&f);
    let (gmin, gmax) = dep.iter().fold((f64::INFINITY, 0.0f64), |(a, b), d| {
        (a.min(d.gain), b.max(d.gain))
    });
    let pmax = dep.iter().map(|d| d.phase_deg.abs()).fold(0.0, f64::max);
    println!(
        "split sum: gain {gmin:.3} .. {gmax:.3}, |phase| <= {pmax:.2} deg over 1 mHz - 10 kHz"
    );
    let sum = split.combined_hz(&f);
    let lv: Vec<C64> = l
        .response_hz(&f)
        .iter()
        .zip(&sum)
        .map(|(a, b)| a * b)
        .collect();
    let hier = analyse_sampled(&Response::new(f.clone(), lv.clone())?, Some(0), 0)?;
    println!(
        "hierarchical: {:?}, stability {:?}",
        hier.crossings, hier.stability
    );
    // Forces: seismic at the TM through the chain, suppressed by the loop.
    let t = chain.transmission(&f)?;
    let d: Vec<f64> = f
        .iter()
        .zip(&t.value)
        .map(|(fi, ti)| ti.norm() * urban_seismic_asd(*fi))
        .collect();
    let x_cl: Vec<f64> = d
        .iter()
        .zip(&lv)
        .map(|(di, li)| di / (1.0 + li).norm())
        .collect();
    let drives = split.path_drives_hz(&h, &f, &x_cl)?;
    for (p, dr) in split.paths.iter().zip(&drives) {
        println!("{} force RMS {:.3e} N", p.name, cumulative_rms(&f, dr)?[0]);
    }
    println!("closed-loop TM RMS {:.3e} m", cumulative_rms(&f, &x_cl)?[0]);
    Ok(())
}
