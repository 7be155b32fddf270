//! `handseg`: the command-line face of the core. Subcommands grow with the issues.
use std::process::ExitCode;

fn usage() -> &'static str {
    "usage: handseg <command> [args]\n\ncommands:\n  info TRIAL.txt…   frames, duration, sample rate, metadata and annotation\n"
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("-h") | Some("--help") | None => {
            print!("{}", usage());
            ExitCode::SUCCESS
        }
        Some(other) => {
            eprintln!("handseg: unknown command '{other}'\n{}", usage());
            ExitCode::from(2)
        }
    }
}
