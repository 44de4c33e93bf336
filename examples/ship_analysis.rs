//! The second half of `scripts/ship-analysis.sh`: turns the `summary.csv` files that
//! `rkhs-mrac sweep` wrote for the Analysis tab's experiments into the compact shipped results
//! under `assets/analysis/` (`rkhs_mrac::ui::analysis::shipped`: the columns the tab shows, the
//! cells unchanged, one provenance comment line). Which experiments there are, and which columns
//! each keeps, is the app's (`Experiment::ALL`, `Experiment::metrics`): this tool only applies it.
//!
//! ```text
//! cargo run --release --example ship_analysis -- list
//! cargo run --release --example ship_analysis -- prune --results DIR --tool "rkhs-mrac 0.1.0" \
//!     --date 2026-12-18 --machine "2-core x86_64" --jobs 1
//! ```

#[cfg(feature = "app")]
fn main() -> Result<(), String> {
    use clap::{Parser, Subcommand};
    use rkhs_mrac::files::summary_csv::SummaryTable;
    use rkhs_mrac::ui::analysis::Experiment;
    use rkhs_mrac::ui::analysis::shipped::{Provenance, shipped_csv};

    #[derive(Parser)]
    struct Cli {
        #[command(subcommand)]
        command: Command,
    }

    #[derive(Subcommand)]
    enum Command {
        /// Prints the experiments' sweep files (in `sweeps/`), one per line.
        List,
        /// Writes `assets/analysis/<stem>.csv` from `DIR/<stem>/summary.csv` for every experiment.
        Prune {
            /// The directory holding one `rkhs-mrac sweep --out` directory per sweep file stem.
            #[arg(long)]
            results: std::path::PathBuf,
            /// `rkhs-mrac --version` of the CLI that ran the sweeps.
            #[arg(long)]
            tool: String,
            /// The day the sweeps ran (UTC, YYYY-MM-DD).
            #[arg(long)]
            date: String,
            /// The machine they ran on (its run times are that machine's).
            #[arg(long)]
            machine: String,
            /// The `--jobs` they ran with.
            #[arg(long)]
            jobs: u32,
        },
    }

    match Cli::parse().command {
        Command::List => {
            for e in Experiment::ALL {
                println!("{}", e.sweep_file());
            }
        }
        Command::Prune {
            results,
            tool,
            date,
            machine,
            jobs,
        } => {
            for e in Experiment::ALL {
                let stem = e.sweep_file().trim_end_matches(".json");
                let path = results.join(stem).join("summary.csv");
                let text = std::fs::read_to_string(&path)
                    .map_err(|err| format!("{}: {err}", path.display()))?;
                let summary = SummaryTable::parse(&text)
                    .map_err(|err| format!("{}: {err}", path.display()))?;
                let points = e
                    .spec(false)
                    .and_then(|s| s.points())
                    .map_err(|x| x.to_string())?;
                let horizon_s = points.first().map_or(0.0, |p| p.scenario.horizon_s);
                let provenance = Provenance {
                    command: format!("rkhs-mrac sweep sweeps/{} --jobs {jobs}", e.sweep_file()),
                    horizon_s,
                    tool: tool.clone(),
                    date: date.clone(),
                    machine: machine.clone(),
                };
                let shipped = shipped_csv(e, &summary, &provenance)?;
                let out = std::path::Path::new("assets/analysis").join(e.shipped_file());
                std::fs::write(&out, &shipped)
                    .map_err(|err| format!("{}: {err}", out.display()))?;
                // The file must read back as the shipped results of its sweep.
                rkhs_mrac::ui::analysis::Shipped::from_text(e, &shipped)
                    .map_err(|err| format!("{}: {err}", out.display()))?;
                println!(
                    "{}: {} rows, {} bytes",
                    out.display(),
                    summary.rows.len(),
                    shipped.len()
                );
            }
        }
    }
    Ok(())
}

#[cfg(not(feature = "app"))]
fn main() {
    eprintln!("ship_analysis needs the `app` feature");
}
