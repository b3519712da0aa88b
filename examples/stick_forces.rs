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
    println!(
        "Stick forces at trim: {} m, {} m/s (q̄ = {qbar:.0} Pa); n_G = {}, grip {} m from the pivot, trim device {:?}\n",
        scenario.trim.altitude_m, scenario.trim.airspeed_mps, f.cable_gearing, f.grip_length_m, stick.params.trim_device
    );
    println!("Trimmed hinge moments (cancelled by the trim device): aileron {:.2} N m, elevator {:.2} N m\n", hinge.aileron, hinge.elevator);
    print!("{}", dhm::report::stick_forces_table(&scenario)?);
    Ok(())
}
