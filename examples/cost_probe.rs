//! The cost probe of `scripts/cost-guard.sh`: a fixed piece of work for valgrind's callgrind to
//! count the instructions of.
//!
//! ```text
//! cargo build --release --example cost_probe --no-default-features
//! valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*cost_probe*steps_in_the_gust*' \
//!     target/release/examples/cost_probe [N] [rk4|heun|heun_held_body|split|semi_implicit_euler]
//! ```
//!
//! Builds the built-in scenario's first condition (trim and settling), steps it to the gust's
//! onset (t = 0.5 s), then runs `N` coupled steps (default 300) in the gust in
//! [`steps_in_the_gust`], the only function callgrind collects in: the count is of those `N`
//! steps alone, setup excluded (with `N = 0` it is 20 instructions). The coupled step is
//! deterministic, so the count is the same from run to run whatever else runs on the machine,
//! given the same environment, working directory and program path (their sizes shift the
//! stack's alignment and the count by a few 1e-4; the guard fixes all three).

use dhm::core::Integrator;
use dhm::coupled::{CoupledError, CoupledSim};
use dhm::scenario::Scenario;
use std::hint::black_box;
use std::process::ExitCode;

/// Steps measured when no `N` is given.
const DEFAULT_STEPS: usize = 300;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    const USAGE: &str = "usage: cost_probe [N] [rk4|heun|heun_held_body|split|semi_implicit_euler]";
    let n = match std::env::args().nth(1) {
        None => DEFAULT_STEPS,
        Some(a) => a.parse::<usize>().map_err(|e| format!("{USAGE} (N: steps to measure): '{a}': {e}"))?,
    };
    let mut scenario = Scenario::builtin();
    if let Some(a) = std::env::args().nth(2) {
        scenario.integrator = match a.as_str() {
            "rk4" => Integrator::Rk4,
            "split" => Integrator::Split,
            "heun" => Integrator::Heun,
            "heun_held_body" => Integrator::HeunHeldBody,
            "semi_implicit_euler" => Integrator::SemiImplicitEuler,
            _ => return Err(format!("{USAGE}: unknown integrator '{a}'").into()),
        };
    }
    let condition = scenario.conditions.first().ok_or("the built-in scenario has no condition")?;
    let mut sim = CoupledSim::new(&scenario, condition)?;
    let onset_s = scenario.gust.onset_s;
    while sim.time() < onset_s - 0.5 * sim.dt() {
        sim.step()?;
    }
    let t0 = sim.time();
    let checksum = steps_in_the_gust(&mut sim, n)?;
    let (name, t1) = (&condition.name, sim.time());
    println!("cost_probe: {} '{name}' ({:?}), {n} steps from t = {t0:.3} s to {t1:.3} s (checksum {checksum:e})", scenario.name, scenario.integrator);
    Ok(())
}

/// `n` coupled steps: the measured region (callgrind's `--toggle-collect`), so never inlined.
/// Returns the sum of the stick's aileron angles, so that no step can be optimised away.
#[inline(never)]
fn steps_in_the_gust(sim: &mut CoupledSim, n: usize) -> Result<f64, CoupledError> {
    let mut sum = 0.0;
    for _ in 0..n {
        sum += black_box(sim.step()?.stick.aileron_rad);
    }
    Ok(sum)
}
