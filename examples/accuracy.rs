//! The default run of a scenario against a reference run: the same conditions with
//! RK4 at a quarter of the step.
//!
//! ```text
//! cargo run --release --example accuracy [scenario.toml] [--duration S] [--reference-ik-every-step]
//! ```
//!
//! The reference calls the IK at the run's rate ([`dhm::accuracy::reference_scenario`]);
//! `--reference-ik-every-step` calls it at every reference step instead (four times as often),
//! which measures that rate's effect too.
//!
//! Prints per condition the summary peaks of both runs and their relative error, the same-joint
//! check of the peak utilisation, and the worst figure series (largest difference over the run
//! relative to its peak); see [`dhm::accuracy`]. Then the same comparison of the run with itself
//! under a gust amplitude changed by a relative 1e-12 (`PERTURBATION`): how far a change at the
//! level of round-off moves each series, the floor below which no integrator can agree.

use dhm::accuracy::{reference_scenario, Agreement, PEAK_TOLERANCE, SERIES_TOLERANCE};
use dhm::scenario::Scenario;
use dhm::study::run_condition;
use std::process::ExitCode;

/// The relative change of the gust amplitude of the round-off floor's run.
const PERTURBATION: f64 = 1e-12;

const USAGE: &str = "usage: accuracy [scenario.toml] [--duration S] [--reference-ik-every-step]";

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(2),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<bool, Box<dyn std::error::Error>> {
    let (mut file, mut duration, mut ik_every_step) = (None, None, false);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(true);
            }
            "--reference-ik-every-step" => ik_every_step = true,
            "--duration" => duration = Some(args.next().ok_or(USAGE)?.parse::<f64>().map_err(|e| format!("--duration: {e}"))?),
            _ if file.is_none() && !a.starts_with('-') => file = Some(a),
            _ => return Err(format!("unexpected argument '{a}' ({USAGE})").into()),
        }
    }
    let mut scenario = match &file {
        None => Scenario::builtin(),
        Some(p) => Scenario::from_file(p)?,
    };
    if let Some(d) = duration {
        scenario.duration_s = d;
    }
    let reference = reference_scenario(&scenario, ik_every_step);
    let mut perturbed = scenario.clone();
    perturbed.gust.amplitude_mps *= 1.0 + PERTURBATION;
    println!(
        "scenario '{}', {} s: run {:?} at dt = {} s, IK every {} step(s); reference RK4 at dt = {} s, IK every {} step(s)",
        scenario.name, scenario.duration_s, scenario.integrator, scenario.step_s, scenario.ik_every_n_steps, reference.step_s, reference.ik_every_n_steps
    );
    let mut all_within = true;
    for cond in &scenario.conditions {
        let (r, s) = std::thread::scope(|sc| {
            let r = sc.spawn(|| run_condition(&reference, cond, 0, &mut |_, _| {}));
            let s = run_condition(&scenario, cond, 0, &mut |_, _| {});
            (r.join().map_err(|_| "reference run panicked"), s)
        });
        let s = s?;
        let a = Agreement::between(&r??, &s)?;
        println!("\n{}\n{a}", cond.name);
        let floor = Agreement::between(&s, &run_condition(&perturbed, cond, 0, &mut |_, _| {})?)?;
        if let (Some(w), Some(f)) = (floor.worst_series(), floor.worst_figure_series()) {
            println!(
                "  round-off floor (the run against itself with A x (1 + {PERTURBATION:e})): summary series {} {:.3} % at {:.3} s; figure series {} {:.3} % at {:.3} s",
                w.name,
                100.0 * w.relative_error(),
                w.at_s,
                f.name,
                100.0 * f.relative_error(),
                f.at_s
            );
        }
        let ok = a.within(PEAK_TOLERANCE, SERIES_TOLERANCE);
        all_within &= ok;
    }
    Ok(all_within)
}
