//! `validation`: run the cases, compare with reference data, write results and the report.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
