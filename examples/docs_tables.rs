//! Writes the tables of figures the documentation quotes into `README.md` and `docs/*.md`,
//! between their markers (`<!-- begin table: NAME -->` … `<!-- end table: NAME -->`).
//!
//! ```text
//! cargo run --release --example docs_tables [--check] [--jobs N] [NAME ...]
//! ```
//!
//! The tables ([`dhm::report::TABLES`]): `summary` (the study, `pilot_gust`), `gust_sweep`,
//! `rs_sensitivity`, `stick_forces`, `aircraft_modes`, `accuracy`; all of them when none is
//! named. `--check` writes nothing and fails when a committed table differs from the computed
//! one, as `tests/docs_tables.rs` does.

use dhm::report::{check_table, compute_table, default_jobs, write_table, TABLES};
use std::path::Path;
use std::process::ExitCode;

const USAGE: &str = "usage: docs_tables [--check] [--jobs N] [NAME ...]";

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<bool, Box<dyn std::error::Error>> {
    let (mut check, mut jobs, mut names) = (false, default_jobs(), Vec::new());
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "-h" | "--help" => {
                println!("{USAGE}\ntables: {}", TABLES.join(", "));
                return Ok(true);
            }
            "--check" => check = true,
            "--jobs" => {
                let n = args.next().ok_or(USAGE)?;
                jobs = n.parse::<usize>().ok().filter(|&j| j > 0).ok_or_else(|| format!("--jobs: '{n}' is not a number of threads"))?;
            }
            _ if TABLES.contains(&a.as_str()) => names.push(a),
            _ => return Err(format!("unexpected argument '{a}' ({USAGE}; tables: {})", TABLES.join(", ")).into()),
        }
    }
    if names.is_empty() {
        names = TABLES.iter().map(|s| s.to_string()).collect();
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scratch = Path::new("out/docs_tables");
    let mut all_agree = true;
    for name in &names {
        let t = std::time::Instant::now();
        let table = compute_table(name, jobs, scratch)?;
        let took = t.elapsed().as_secs_f64();
        if check {
            match check_table(root, name, &table) {
                Ok(n) => println!("{name}: {n} block(s) agree ({took:.1} s)"),
                Err(e) => {
                    println!("{e}");
                    all_agree = false;
                }
            }
        } else {
            let pages = write_table(root, name, &table)?;
            let pages: Vec<String> = pages.iter().map(|p| p.strip_prefix(root).unwrap_or(p).display().to_string()).collect();
            println!("{name}: written into {} ({took:.1} s)\n{table}", if pages.is_empty() { "no page".into() } else { pages.join(", ") });
        }
    }
    Ok(all_agree)
}
