//! `rkhs-mrac`: the command line (run a scenario headless).

fn main() {
    std::process::exit(rkhs_mrac::cli::main(std::env::args().skip(1).collect()));
}
