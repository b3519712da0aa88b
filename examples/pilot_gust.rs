//! The paper's pilot-in-the-loop gust study (paper III-B and IV), end to end.
//!
//! ```text
//! cargo run --release --example pilot_gust [scenario.toml] [--gust-sweep A1,A2,...]
//! ```
//!
//! Runs every condition of the scenario (default: the built-in paper study), prints a summary
//! table and writes under `out/pilot_gust/`: one CSV per condition, the figures in the manner of
//! the paper's Figs. 6–9 (conditions overlaid) and one MCAP per condition (Foxglove: 3D scene of
//! the aircraft, the stick and the pilot's segments, every CSV signal, the pilot's URDF attached,
//! the scenario and the software version in the metadata).
//!
//! `--gust-sweep 14,28,36` instead runs every condition at each gust amplitude A (m/s) and
//! prints the peak arm-joint utilisation and stick deflection from the gust's onset to 1 s after
//! its end, and the peak utilisation within the gust itself (`out/pilot_gust/gust_sweep.csv`,
//! `gust_sweep.png`): where the paper's strength finding appears.

use dhm::record::{paper_figures, plot_panels, FigureSpec, PanelSpec, Recorder, SeriesSpec};
use dhm::scenario::Scenario;
use dhm::study::{run_condition, write_condition_outputs};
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

const USAGE: &str = "usage: pilot_gust [scenario.toml] [--gust-sweep A1,A2,...]";

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut file = None;
    let mut sweep = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            "--gust-sweep" => {
                let list = args.next().ok_or(USAGE)?;
                let amps =
                    list.split(',')
                        .map(|x| x.trim().parse::<f64>().map_err(|e| format!("--gust-sweep: '{x}' is not a number: {e}")))
                        .collect::<Result<Vec<_>, _>>()?;
                if amps.len() < 2 {
                    return Err("--gust-sweep needs at least two amplitudes".into());
                }
                sweep = Some(amps);
            }
            _ if file.is_none() && !a.starts_with('-') => file = Some(a),
            _ => return Err(format!("unexpected argument '{a}' ({USAGE})").into()),
        }
    }
    let scenario = match &file {
        None => Scenario::builtin(),
        Some(p) => Scenario::from_file(p)?,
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
    if let Some(amps) = sweep {
        return gust_sweep(&scenario, &amps, out);
    }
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
        println!(
            "  ({:.1} s wall, setup {:.1} s; right-arm IK: {} of {} calls not converged, worst {:.2} mm / {:.2} deg; solution held in {} step(s))",
            run.wall_s,
            run.setup_wall_s,
            run.ik.not_converged,
            run.ik.calls,
            run.ik.worst_position_error_m * 1e3,
            run.ik.worst_orientation_error_rad.to_degrees(),
            run.ik_failures
        );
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
        let s = run.summary(f64::NEG_INFINITY, f64::INFINITY)?;
        println!(
            "{:<10} {:>16.2} {:>8.3} {:>16.2} {:>8.3} {:>9.1} {:>7.3} {:<18} {:>9.2} {:>8.2} {:>8.2} {:>6.1}",
            run.condition.name,
            s.aileron.value.to_degrees(),
            s.aileron.time_s,
            s.elevator.value.to_degrees(),
            s.elevator.time_s,
            100.0 * s.utilisation.value,
            s.utilisation.time_s,
            s.utilisation.joint,
            s.roll_rad.to_degrees(),
            s.yaw_change_rad.to_degrees(),
            run.wall_s,
            run.real_time_factor()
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

/// Runs every condition for each gust amplitude and prints, per amplitude and condition, the
/// peak utilisation of the right arm's joints and the peak stick deflection from the gust's onset
/// to 1 s after its end, and the peak utilisation within the gust; writes `gust_sweep.csv` and
/// `gust_sweep.png`. Runs are 5 s long (the shortest a scenario allows) when the scenario's are
/// longer.
fn gust_sweep(base: &Scenario, amps: &[f64], out: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let mut amps = amps.to_vec();
    amps.sort_by(f64::total_cmp);
    let mut sc = base.clone();
    sc.duration_s = sc.duration_s.min(5.0);
    let (lo, end) = (sc.gust.onset_s, sc.gust.onset_s + sc.gust.duration_s);
    let hi = end + 1.0;
    let mut csv = String::from(
        "gust_amplitude_mps,condition,peak_util_1,peak_util_joint,peak_util_time_s,in_gust_peak_util_1,in_gust_peak_util_joint,peak_stick_deflection_rad\n",
    );
    println!(
        "{:>7} {:<10} {:>9} {:<18} {:>7}   {:>12} {:<18} {:>12}",
        "A [m/s]", "condition", "util [%]", "joint", "at [s]", "in gust [%]", "joint", "|Δφ*| [deg]"
    );
    // One recorder per condition with the amplitude as its "time" column, for the figure.
    let mut curves = sc.conditions.iter().map(|_| Recorder::new(&["peak_util_1", "peak_stick_deflection_rad"])).collect::<Result<Vec<_>, _>>()?;
    for &a in &amps {
        sc.gust.amplitude_mps = a;
        sc.validate()?;
        for (cond, curve) in sc.conditions.iter().zip(&mut curves) {
            let run = run_condition(&sc, cond, 0, &mut |_, _| {})?;
            let util = run.peak_utilisation(lo, hi)?;
            let in_gust = run.peak_utilisation(lo, end)?;
            let [ail, ele] = run.peak_stick_deflection(lo, hi)?;
            let defl = ail.value.max(ele.value);
            println!(
                "{a:>7.1} {:<10} {:>9.1} {:<18} {:>7.3}   {:>12.1} {:<18} {:>12.2}",
                cond.name,
                100.0 * util.value,
                util.joint,
                util.time_s,
                100.0 * in_gust.value,
                in_gust.joint,
                defl.to_degrees()
            );
            csv += &format!("{a},{},{},{},{},{},{},{}\n", cond.name, util.value, util.joint, util.time_s, in_gust.value, in_gust.joint, defl);
            curve.push(a, &[util.value, defl])?;
        }
    }
    let path = out.join("gust_sweep.csv");
    std::fs::write(&path, csv).map_err(|e| format!("writing {}: {e}", path.display()))?;
    let fig = FigureSpec {
        title: "Peak load of the arm and stick deflection against the gust amplitude (gust onset to 1 s after its end)".into(),
        panels: vec![
            PanelSpec { y_label: "peak arm-joint utilisation / %".into(), series: vec![SeriesSpec::new("peak_util_1", 100.0, "utilisation")] },
            PanelSpec {
                y_label: "peak stick deflection / deg".into(),
                series: vec![SeriesSpec::new("peak_stick_deflection_rad", 180.0 / std::f64::consts::PI, "deflection")],
            },
        ],
        x_label: "gust amplitude A of eq. (15) / (m/s)".into(),
        size_px: (1000, 700),
    };
    let png = out.join("gust_sweep.png");
    let pairs: Vec<(&str, &Recorder)> = sc.conditions.iter().map(|c| c.name.as_str()).zip(&curves).collect();
    plot_panels(&png, &fig, &pairs)?;
    println!("\nwrote {} and {}", path.display(), png.display());
    Ok(())
}
