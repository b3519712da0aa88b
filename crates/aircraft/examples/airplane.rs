//! Trim Airplane A at 1500 m and its Table B1 cruise speed, print the trim and the modes, and
//! the modes with the other propulsion model (constant power vs constant thrust).
//!
//! `cargo run --release -p aircraft --example airplane [-- --json FILE]`

use aircraft::{modes, Aircraft, Mode, PropulsionModel, Trim};
use serde::Serialize;
use std::process::ExitCode;

#[derive(Serialize)]
struct Report<'a> {
    airframe: &'a str,
    trim: &'a Trim,
    modes: &'a [Mode],
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let json_path = match args.as_slice() {
        [] => None,
        [flag, path] if flag == "--json" => Some(path.clone()),
        _ => return Err("usage: airplane [--json FILE]".into()),
    };
    let aircraft = Aircraft::airplane_a();
    let airspeed = aircraft.airframe.reference.airspeed_mps;
    let trim = aircraft.trim_level(1500.0, airspeed).map_err(|e| e.to_string())?;
    let (a, _b) = aircraft.linearize(&trim).map_err(|e| e.to_string())?;
    let modes = modes(&a);

    println!("{}", aircraft.airframe.name);
    println!("trim, straight and level at {:.0} m, V = {:.2} m/s ({} Newton iterations)", trim.altitude_m, trim.airspeed_mps, trim.iterations);
    println!("  alpha    = {:+.4} deg", trim.alpha_rad.to_degrees());
    println!("  beta     = {:+.4} deg", trim.beta_rad.to_degrees());
    println!("  elevator = {:+.4} deg", trim.elevator_rad.to_degrees());
    println!("  aileron  = {:+.4} deg", trim.aileron_rad.to_degrees());
    println!("  rudder   = {:+.4} deg", trim.rudder_rad.to_degrees());
    println!("  thrust   = {:.2} N (setting {:.2} N)", trim.thrust_n, trim.controls.thrust);
    println!("  residuals (u', v', w' m/s^2; p', q', r' rad/s^2) = {:?}", trim.residuals.map(|r| format!("{r:.1e}")));
    println!();
    println!("{:<16} {:>22} {:>10} {:>8} {:>10} {:>9}", "mode", "eigenvalue (1/s)", "wn rad/s", "zeta", "tau s", "period s");
    for m in &modes {
        let ev = format!("{:+.4} {:+.4}i", m.eigenvalue.re, m.eigenvalue.im);
        let period = m.period_s.map_or("-".to_string(), |p| format!("{p:.2}"));
        println!("{:<16} {:>22} {:>10.4} {:>8.4} {:>10.3} {:>9}", m.kind.name(), ev, m.natural_frequency_rad_s, m.damping_ratio, m.time_constant_s, period);
    }
    // The propulsion model's share: the same trim with the paper's constant thrust.
    let other_model = match aircraft.airframe.propulsion.model {
        PropulsionModel::ConstantPower => PropulsionModel::ConstantThrust,
        PropulsionModel::ConstantThrust => PropulsionModel::ConstantPower,
    };
    let mut other_frame = aircraft.airframe.clone();
    other_frame.propulsion.model = other_model;
    let other = Aircraft::new(other_frame).map_err(|e| e.to_string())?;
    let other_trim = other.trim_level(1500.0, airspeed).map_err(|e| e.to_string())?;
    let other_modes = aircraft::modes(&other.linearize(&other_trim).map_err(|e| e.to_string())?.0);
    let model = aircraft.airframe.propulsion.model;
    println!();
    println!("propulsion {model:?} (this file) vs {other_model:?}: wn rad/s, zeta, tau s");
    for (m, o) in modes.iter().zip(&other_modes) {
        println!(
            "{:<16} {:>8.4} {:>8.4} {:>9.3}   vs {:>8.4} {:>8.4} {:>9.3}",
            m.kind.name(),
            m.natural_frequency_rad_s,
            m.damping_ratio,
            m.time_constant_s,
            o.natural_frequency_rad_s,
            o.damping_ratio,
            o.time_constant_s
        );
    }
    if let Some(path) = json_path {
        let report = Report { airframe: &aircraft.airframe.name, trim: &trim, modes: &modes };
        let text = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
        std::fs::write(&path, text).map_err(|e| format!("cannot write {path}: {e}"))?;
        println!("\nwrote {path}");
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
