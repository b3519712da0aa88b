//! What decides the reduced-strength (RS) finding: the paper's RS pilot
//! saturates the shoulder's rotation within the gust, its full-strength (FS) pilot does not.
//!
//! ```text
//! cargo run --release --example rs_sensitivity [--jobs N]
//! ```
//!
//! Varies, one at a time around the built-in data, each unverified input the finding depends
//! on, in both stick couplings (`grip`, `paper`), and runs FS_Tr0.1 and RS_Tr0.1 of the built-in
//! scenario for 5 s. Per case it prints (a Markdown table; also `out/pilot_gust/rs_sensitivity.csv`)
//! the peak utilisation of the most loaded right-arm DOF within the gust (0.5–1 s) and after it
//! (1–3 s), for FS and RS, and whether RS saturates (≥ 99.5 %, at any time in 0.5–3 s) while FS
//! does not: the paper's finding. Nothing here changes a default: each case writes its modified
//! data file under `out/pilot_gust/rs_sensitivity/` and points the scenario at it.
//!
//! The cases (values and where they come from are in the data files' comments):
//! * the shoulder's rotation torque limits, the built-in 15 / 22.5 N m (external / internal,
//!   isokinetic scale) against the isometric values the body file cites, 39.6 / 54.6 N m;
//! * the aileron's `Ch_α` (built-in −0.10/rad; the plain-flap range −0.05 … −0.25) and `Ch_δ`
//!   (built-in −0.369/rad, Roskam via second-hand copies; −0.63 a plain sealed aileron, −0.18
//!   half the built-in balance);
//! * the cable gearing `n_G` (built-in 1; 0.5 and 2), with the roll controller's gains and output
//!   limits scaled by `n_G` so that it commands the same surface angles;
//! * the arm's PD bandwidth `natural_frequency_rad_s` (built-in 12 rad/s; 6 and 24);
//! * the seat back and harness (built-in on; off, as in the paper);
//! * the trim device (built-in tab; a trim spring: a constant moment).

use dhm::scenario::{Condition, Scenario, StickCoupling};
use dhm::study::run_condition;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

type Error = Box<dyn std::error::Error + Send + Sync>;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Utilisation at or above this counts as saturated (the torque limit clamps at 1).
const SATURATED: f64 = 0.995;
/// The gust's window and the window after it (s).
const IN_GUST: (f64, f64) = (0.5, 1.0);
const AFTER_GUST: (f64, f64) = (1.0, 3.0);

/// One input varied: a name, the value, and what it does to the built-in data.
struct Variant {
    input: &'static str,
    value: &'static str,
    edit: Edit,
}

enum Edit {
    None,
    /// Replace `from` by `to` in the body, airframe or cockpit file.
    Body(&'static str, &'static str),
    Airframe(&'static str, &'static str),
    Cockpit(&'static str, &'static str),
    /// The cable gearing (and the roll controller scaled with it).
    Gearing(f64),
    /// A `[pilot.overrides]` entry.
    Override(&'static str, f64),
    /// The cockpit file without its `[restraint]` table (only the pelvis is held, as in the paper).
    NoRestraint,
}

fn variants() -> Vec<Variant> {
    let rot = "torque_nm = { min = -15.0, max = 22.5,";
    vec![
        Variant { input: "built-in data", value: "", edit: Edit::None },
        Variant {
            input: "shoulder rotation limits (ext / int)",
            value: "39.6 / 54.6 N m (isometric)",
            edit: Edit::Body(rot, "torque_nm = { min = -39.6, max = 54.6,"),
        },
        Variant { input: "aileron Ch_α", value: "−0.05 /rad", edit: Edit::Airframe("ch_alpha = -0.10", "ch_alpha = -0.05") },
        Variant { input: "aileron Ch_α", value: "−0.25 /rad", edit: Edit::Airframe("ch_alpha = -0.10", "ch_alpha = -0.25") },
        Variant { input: "aileron Ch_δ", value: "−0.18 /rad", edit: Edit::Airframe("ch_delta = -0.369", "ch_delta = -0.18") },
        Variant { input: "aileron Ch_δ", value: "−0.63 /rad", edit: Edit::Airframe("ch_delta = -0.369", "ch_delta = -0.63") },
        Variant { input: "cable gearing n_G", value: "0.5", edit: Edit::Gearing(0.5) },
        Variant { input: "cable gearing n_G", value: "2", edit: Edit::Gearing(2.0) },
        Variant { input: "arm PD bandwidth", value: "6 rad/s", edit: Edit::Override("natural_frequency_rad_s", 6.0) },
        Variant { input: "arm PD bandwidth", value: "24 rad/s", edit: Edit::Override("natural_frequency_rad_s", 24.0) },
        Variant { input: "seat back and harness", value: "off (the paper)", edit: Edit::NoRestraint },
        Variant { input: "trim device", value: "spring (constant moment)", edit: Edit::Cockpit("trim_device = \"tab\"", "trim_device = \"spring\"") },
    ]
}

/// Writes `text` with `from` replaced by `to` (which must occur) to `path`.
fn write_edited(path: &Path, text: &str, from: &str, to: &str) -> Result<PathBuf, Error> {
    if !text.contains(from) {
        return Err(format!("`{from}` not found in the built-in data for {}", path.display()).into());
    }
    std::fs::write(path, text.replacen(from, to, 1)).map_err(|e| format!("writing {}: {e}", path.display()))?;
    Ok(std::fs::canonicalize(path)?)
}

/// The built-in scenario with the variant applied, for `coupling`, 5 s long.
fn scenario_for(v: &Variant, k: usize, coupling: StickCoupling, dir: &Path) -> Result<Scenario, Error> {
    let mut s = Scenario::builtin().with_stick_coupling(coupling);
    s.duration_s = 5.0;
    let file = |ext: &str| dir.join(format!("case{k}_{ext}.toml"));
    match &v.edit {
        Edit::None => {}
        Edit::Body(a, b) => {
            s.pilot.body_file = write_edited(&file("body"), dhm::core::anthropometry::BUILTIN_MALE_TOML, a, b)?.display().to_string();
        }
        Edit::Airframe(a, b) => {
            // The aileron's derivatives only: the elevator's have other values.
            s.airframe.file = write_edited(&file("airframe"), aircraft::airframe::AIRPLANE_A_TOML, a, b)?.display().to_string();
        }
        Edit::Cockpit(a, b) => {
            s.cockpit.file = write_edited(&file("cockpit"), dhm::cockpit::CENTRE_STICK_TOML, a, b)?.display().to_string();
        }
        Edit::NoRestraint => {
            let text = strip_restraint(dhm::cockpit::CENTRE_STICK_TOML);
            s.cockpit.file = write_edited(&file("cockpit"), &text, "[left_hand]", "[left_hand]")?.display().to_string();
        }
        Edit::Gearing(n) => {
            let to = format!("cable_gearing = {n:?}");
            s.cockpit.file = write_edited(&file("cockpit"), dhm::cockpit::CENTRE_STICK_TOML, "cable_gearing = 1.0", &to)?.display().to_string();
            let r = &mut s.roll_controller;
            r.kp *= n;
            r.ki_per_s *= n;
            r.kd_s *= n;
            r.output_limits_rad = [r.output_limits_rad[0] * n, r.output_limits_rad[1] * n];
        }
        Edit::Override(key, x) => {
            s.pilot.overrides.insert((*key).to_string(), *x);
        }
    }
    s.validate()?;
    Ok(s)
}

/// The cockpit file without its `[restraint]` table (only the pelvis is held, as in the paper).
fn strip_restraint(text: &str) -> String {
    let mut out = String::new();
    let mut skip = false;
    for line in text.lines() {
        if line.starts_with('[') {
            skip = line.trim() == "[restraint]";
        }
        if !skip {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// The peaks of one run.
#[derive(Clone)]
struct Peaks {
    in_gust: (f64, String),
    after: (f64, String),
    saturated: bool,
}

fn run() -> Result<(), Error> {
    let mut jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--jobs" => {
                let n = args.next().ok_or("--jobs N")?;
                jobs = n.parse::<usize>().ok().filter(|&j| j > 0).ok_or_else(|| format!("--jobs: '{n}' is not a number of threads"))?;
            }
            _ => return Err(format!("unexpected argument '{a}' (usage: rs_sensitivity [--jobs N])").into()),
        }
    }
    let out = Path::new("out/pilot_gust");
    let dir = out.join("rs_sensitivity");
    std::fs::create_dir_all(&dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    let vs = variants();
    let couplings = [StickCoupling::Grip, StickCoupling::Paper];
    let builtin = Scenario::builtin();
    let fs = builtin.conditions.iter().find(|c| c.name == "FS_Tr0.1").ok_or("no FS_Tr0.1 in the built-in scenario")?.clone();
    let rs = builtin.conditions.iter().find(|c| c.name == "RS_Tr0.1").ok_or("no RS_Tr0.1 in the built-in scenario")?.clone();
    let mut scenarios = Vec::new();
    for (k, v) in vs.iter().enumerate() {
        for &c in &couplings {
            scenarios.push((k, c, scenario_for(v, k, c, &dir)?));
        }
    }
    let runs: Vec<(usize, StickCoupling, &Condition, &Scenario)> = scenarios.iter().flat_map(|(k, c, s)| [(*k, *c, &fs, s), (*k, *c, &rs, s)]).collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs).build()?;
    println!("{} runs of 5 s on {} thread(s)", runs.len(), pool.current_num_threads());
    let t0 = std::time::Instant::now();
    let peaks: Vec<Peaks> = pool.install(|| {
        runs.par_iter()
            .map(|(_, _, cond, s)| -> Result<Peaks, Error> {
                let r = run_condition(s, cond, 0, &mut |_, _| {})?;
                let g = r.peak_utilisation(IN_GUST.0, IN_GUST.1)?;
                let a = r.peak_utilisation(AFTER_GUST.0, AFTER_GUST.1)?;
                let saturated = g.value.max(a.value) >= SATURATED;
                Ok(Peaks { in_gust: (g.value, g.joint), after: (a.value, a.joint), saturated })
            })
            .collect::<Result<Vec<_>, _>>()
    })?;
    println!("done in {:.1} s\n", t0.elapsed().as_secs_f64());
    let short = |j: &str| j.trim_start_matches("r_").to_string();
    let cell = |p: &(f64, String)| format!("{:.0} % ({})", 100.0 * p.0, short(&p.1));
    let mut csv = String::from(
        "input,value,coupling,fs_in_gust_util_1,fs_in_gust_joint,fs_after_util_1,fs_after_joint,rs_in_gust_util_1,rs_in_gust_joint,rs_after_util_1,rs_after_joint,rs_saturates,fs_saturates,finding_holds\n",
    );
    println!("| input | value | coupling | FS in gust | FS after | RS in gust | RS after | RS saturates, FS not |");
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    for (i, (k, c, _)) in scenarios.iter().enumerate() {
        let (f, r) = (&peaks[2 * i], &peaks[2 * i + 1]);
        let v = &vs[*k];
        let holds = r.saturated && !f.saturated;
        let verdict = match (holds, r.saturated && r.in_gust.0 >= SATURATED) {
            (true, true) => "**yes**, within the gust",
            (true, false) => "**yes**, after the gust",
            (false, _) if f.saturated => "no (FS saturates too)",
            _ => "no",
        };
        println!(
            "| {} | {} | {} | {} | {} | {} | {} | {verdict} |",
            v.input,
            v.value,
            c.name(),
            cell(&f.in_gust),
            cell(&f.after),
            cell(&r.in_gust),
            cell(&r.after)
        );
        csv += &format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            v.input,
            v.value,
            c.name(),
            f.in_gust.0,
            f.in_gust.1,
            f.after.0,
            f.after.1,
            r.in_gust.0,
            r.in_gust.1,
            r.after.0,
            r.after.1,
            r.saturated,
            f.saturated,
            holds
        );
    }
    let path = out.join("rs_sensitivity.csv");
    std::fs::write(&path, csv).map_err(|e| format!("writing {}: {e}", path.display()))?;
    println!("\nwrote {}", path.display());
    Ok(())
}
