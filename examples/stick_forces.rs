//! Stick forces of the built-in cockpit and Airplane A at the paper's trim (1500 m, 67.09 m/s),
//! beside the limits and guidance of 14 CFR 23 / CS-23 for a stick-controlled aircraft
//! (the values and paragraphs are in `data/cockpit_centre_stick.toml`, `[stick]`).
//!
//! ```text
//! cargo run --release --example stick_forces [scenario.toml]
//! ```
//!
//! Static gradients at the grip per degree of surface angle, the force with the aileron at its
//! limit, and the elevator force per g in steady pull-ups ([`dhm::cockpit::StickForces`]), for
//! the scenario's cockpit (cable gearing `n_G`, grip length `L`).

use aircraft::{Aircraft, Wind};
use dhm::cockpit::{Stick, StickForces, StickTrim};
use dhm::scenario::Scenario;
use std::process::ExitCode;

type Error = Box<dyn std::error::Error>;

/// One pound-force (N).
const LBF: f64 = 4.448_221_615_260_5;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Error> {
    let scenario = match std::env::args().nth(1) {
        None => Scenario::builtin(),
        Some(p) => Scenario::from_file(p)?,
    };
    let ac = Aircraft::new(scenario.load_airframe()?)?;
    let layout = scenario.load_cockpit()?;
    let trim = ac.trim_level(scenario.trim.altitude_m, scenario.trim.airspeed_mps)?;
    let hinge = ac.hinge_moments(&trim.state, &trim.controls, &Wind::None)?;
    let qbar = ac.air_data(0.0, &trim.state, &Wind::None)?.dynamic_pressure_pa;
    let st = StickTrim { aileron_rad: trim.controls.aileron, elevator_rad: trim.controls.elevator, hinge, dynamic_pressure_pa: qbar };
    let stick = Stick::new(layout.stick, &ac.airframe.limits, st)?;
    let f = StickForces::at_trim(&ac, &trim, &stick)?;
    let weight_lbf = ac.airframe.mass.mass_kg * ac.gravity_mps2 / LBF;
    // 14 CFR 23.155(a)(2): the force to reach the positive limit manoeuvring load factor, at
    // least W/140 or 15 lbf, whichever is greater, need not exceed 35 lbf; n_1 = 3.8 (normal
    // category, Part 23 App. A Table 1).
    let n_limit = 3.8;
    let min_pull = (weight_lbf / 140.0).clamp(15.0, 35.0) * LBF;
    println!(
        "Stick forces at trim: {} m, {} m/s (q̄ = {qbar:.0} Pa); n_G = {}, grip {} m from the pivot, trim device {:?}\n",
        scenario.trim.altitude_m, scenario.trim.airspeed_mps, f.cable_gearing, f.grip_length_m, stick.params.trim_device
    );
    println!("Trimmed hinge moments (cancelled by the trim device): aileron {:.2} N m, elevator {:.2} N m\n", hinge.aileron, hinge.elevator);
    println!("| quantity | model | 14 CFR 23 / CS-23 (stick) |");
    println!("| --- | --- | --- |");
    println!(
        "| aileron, static gradient | {:.1} N/deg of aileron ({:.1} N/deg of stick) | — (forces below) |",
        f.aileron_n_per_deg,
        f.aileron_n_per_deg / f.cable_gearing
    );
    println!(
        "| aileron at its limit (full aileron, cruise) | {:.0} N | 23.143(c) temporary application, roll: at most 30 lbf = {:.0} N (reached at {:.1} deg of aileron) |",
        f.full_aileron_n,
        30.0 * LBF,
        30.0 * LBF / f.aileron_n_per_deg
    );
    println!(
        "| elevator, static gradient | {:.1} N/deg of elevator ({:.1} N/deg of stick) | — |",
        f.elevator_n_per_deg,
        f.elevator_n_per_deg / f.cable_gearing
    );
    println!(
        "| elevator force per g (steady pull-up) | {:.1} N/g; {:.0} N at n = {n_limit} | 23.155(a)(2): at n = {n_limit} at least max(W/140, 15 lbf) = {:.0} N (W = {weight_lbf:.0} lb), need not exceed 35 lbf = {:.0} N; 23.143(c) temporary, pitch: at most 60 lbf = {:.0} N |",
        f.elevator_n_per_g,
        f.elevator_n_per_g * (n_limit - 1.0),
        min_pull,
        35.0 * LBF,
        60.0 * LBF
    );
    Ok(())
}
