//! The paper's pilot-in-the-loop gust study (paper III-B and IV), end to end.
//!
//! ```text
//! cargo run --release --example pilot_gust [scenario.toml]
//! ```
//!
//! Runs every condition of the scenario (default: the built-in paper study), prints a summary
//! table and writes under `out/pilot_gust/`: one CSV per condition, the figures in the manner of
//! the paper's Figs. 6–9 (conditions overlaid) and one MCAP per condition (Foxglove: 3D scene of
//! the aircraft, the stick and the pilot's segments, every CSV signal, the pilot's URDF attached,
//! the scenario and the software version in the metadata).

use dhm::coupled::{run_condition, write_condition_outputs, ConditionRun};
use dhm::record::{paper_figures, Recorder};
use dhm::scenario::Scenario;
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Peak of |f(i)| over the rows and its time.
fn peak(rec: &Recorder, f: impl Fn(&[f64]) -> f64) -> (f64, f64) {
    let mut best = (0.0, 0.0);
    for i in 0..rec.len() {
        let r = rec.row(i);
        let v = f(r).abs();
        if v > best.0 {
            best = (v, r[0]);
        }
    }
    best
}

struct Summary {
    name: String,
    ail: (f64, f64),
    ele: (f64, f64),
    util: (f64, f64, String),
    roll: f64,
    yaw: f64,
    wall_s: f64,
    rtf: f64,
}

fn summarise(run: &ConditionRun) -> Result<Summary, Box<dyn std::error::Error>> {
    let rec = &run.recorder;
    let c = |n: &str| rec.index_of(n).map(|j| j + 1);
    let (a, ar, e, er) = (c("stick_aileron_rad")?, c("stick_aileron_ref_rad")?, c("stick_elevator_rad")?, c("stick_elevator_ref_rad")?);
    let ail = peak(rec, |r| r[a] - r[ar]);
    let ele = peak(rec, |r| r[e] - r[er]);
    let mut util = (0.0, 0.0, String::new());
    for name in rec.channels().iter().filter(|n| n.ends_with("_util_1")) {
        let j = c(name)?;
        let p = peak(rec, |r| r[j]);
        if p.0 > util.0 {
            util = (p.0, p.1, name.trim_end_matches("_util_1").to_string());
        }
    }
    let phi = c("phi_rad")?;
    let psi = c("psi_rad")?;
    let psi0 = if rec.is_empty() { 0.0 } else { rec.row(0)[psi] };
    Ok(Summary {
        name: run.condition.name.clone(),
        ail,
        ele,
        util,
        roll: peak(rec, |r| r[phi]).0,
        yaw: peak(rec, |r| r[psi] - psi0).0,
        wall_s: run.wall_s,
        rtf: run.real_time_factor(),
    })
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let scenario = match args.as_slice() {
        [] => Scenario::builtin(),
        [p] if p == "-h" || p == "--help" => {
            println!("usage: pilot_gust [scenario.toml]");
            return Ok(());
        }
        [p] => Scenario::from_file(p)?,
        _ => return Err("usage: pilot_gust [scenario.toml]".into()),
    };
    let out = Path::new("out/pilot_gust");
    std::fs::create_dir_all(out).map_err(|e| format!("creating {}: {e}", out.display()))?;
    println!(
        "dhm {} — scenario '{}': {} s at dt = {} s ({} steps), IK every {} step(s), {} condition(s)",
        env!("CARGO_PKG_VERSION"),
        scenario.name,
        scenario.duration_s,
        scenario.step_s,
        scenario.n_steps(),
        scenario.ik_every_n_steps,
        scenario.conditions.len()
    );
    // Scene sampled at 100 Hz (or every step if the step is longer).
    let scene_every = ((0.01 / scenario.step_s).round() as usize).max(1);
    let mut runs = Vec::new();
    for cond in &scenario.conditions {
        let mut last_pct = usize::MAX;
        let mut progress = |i: usize, n: usize| {
            let pct = 100 * i / n.max(1);
            if pct != last_pct {
                last_pct = pct;
                let bar = "#".repeat(pct / 4) + &".".repeat(25 - pct / 4);
                print!("\r  {:<10} [{bar}] {pct:>3} %", cond.name);
                let _ = std::io::stdout().flush();
            }
        };
        let run = run_condition(&scenario, cond, scene_every, &mut progress)?;
        println!("  ({:.1} s wall, setup {:.1} s; IK solution held in {} step(s))", run.wall_s, run.setup_wall_s, run.ik_failures);
        write_condition_outputs(out, &scenario, &run)?;
        runs.push(run);
    }
    let pairs: Vec<(&str, &Recorder)> = runs.iter().map(|r| (r.condition.name.as_str(), &r.recorder)).collect();
    // Fig. 8 shows the joints of the reduced-strength condition, as in the paper (else the first).
    let detail = runs.iter().position(|r| r.condition.strength_factor < 1.0).unwrap_or(0);
    let figs = paper_figures(out, &pairs, detail)?;

    println!();
    println!(
        "{:<10} {:>16} {:>8} {:>16} {:>8} {:>9} {:>7} {:<18} {:>9} {:>8} {:>8} {:>6}",
        "condition", "|Δφ*_ail| [deg]", "at [s]", "|Δφ*_ele| [deg]", "at [s]", "util [%]", "at [s]", "joint", "|φ| [deg]", "|Δψ| [deg]", "wall [s]", "RTF"
    );
    for run in &runs {
        let s = summarise(run)?;
        println!(
            "{:<10} {:>16.2} {:>8.3} {:>16.2} {:>8.3} {:>9.1} {:>7.3} {:<18} {:>9.2} {:>8.2} {:>8.2} {:>6.1}",
            s.name,
            s.ail.0.to_degrees(),
            s.ail.1,
            s.ele.0.to_degrees(),
            s.ele.1,
            100.0 * s.util.0,
            s.util.1,
            s.util.2,
            s.roll.to_degrees(),
            s.yaw.to_degrees(),
            s.wall_s,
            s.rtf
        );
    }
    println!("\nwrote under {}:", out.display());
    for run in &runs {
        println!("  {0}.csv, {0}.mcap", run.condition.name);
    }
    for f in figs {
        println!("  {}", f.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default());
    }
    Ok(())
}
