//! What decides the reduced-strength (RS) finding: the paper's RS pilot
//! saturates the shoulder's rotation within the gust, its full-strength (FS) pilot does not.
//!
//! ```text
//! cargo run --release --example rs_sensitivity [--jobs N]
//! ```
//!
//! Varies, one at a time around the built-in data, each unverified input the finding depends
//! on ([`dhm::report::sensitivity_variants`]), in both stick couplings (`grip`, `paper`), and runs FS_Tr0.1 and RS_Tr0.1 of the built-in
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

use dhm::report::{default_jobs, rs_sensitivity, rs_sensitivity_csv, rs_sensitivity_table};
use std::path::Path;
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

fn run() -> Result<(), Error> {
    let mut jobs = default_jobs();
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
    println!("FS_Tr0.1 and RS_Tr0.1, 5 s each, every case in both couplings, on {jobs} thread(s)");
    let t0 = std::time::Instant::now();
    let rows = rs_sensitivity(&out.join("rs_sensitivity"), jobs)?;
    println!("done in {:.1} s\n", t0.elapsed().as_secs_f64());
    print!("{}", rs_sensitivity_table(&rows));
    let path = out.join("rs_sensitivity.csv");
    std::fs::write(&path, rs_sensitivity_csv(&rows)).map_err(|e| format!("writing {}: {e}", path.display()))?;
    println!("\nwrote {}", path.display());
    Ok(())
}
