//! `handseg`: the command-line face of the core (docs/cli.md). One file per subcommand,
//! dispatched by a `match` on the first argument; [`args::Args`] is the shared argument
//! helper, [`load`] the one reader of trials and the annotations beside them, [`help`] the
//! usage text. The heap is counted ([`handseg::base::heap`]) for the benchmarks.
use handseg::base::heap::CountingAlloc;
use help::usage;
use std::process::ExitCode;

mod args;
mod bench;
mod bench_cluster;
mod bench_online;
mod cluster;
mod convert_annotation;
mod decode_glove;
mod evaluate;
mod features;
mod fuzz;
mod generate;
mod glove_options;
mod help;
mod info;
mod load;
mod options;
mod predict;
mod score;
mod segment;
mod simulate_glove;
mod sweep;
mod synth_stats;

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let rest = args.get(1..).unwrap_or(&[]);
    let done = |r: Result<(), String>| r.map(|()| ExitCode::SUCCESS);
    let result = match args.first().map(String::as_str) {
        Some("-h") | Some("--help") | None => {
            print!("{}", usage());
            return ExitCode::SUCCESS;
        }
        Some("info") => info::cmd_info(rest),
        Some("segment") => done(segment::segment(rest)),
        Some("evaluate") => done(evaluate::evaluate(rest)),
        Some("bench") => done(bench::bench(rest)),
        Some("cluster") => done(cluster::cluster(rest)),
        Some("bench-cluster") => done(bench_cluster::bench_cluster(rest)),
        Some("features") => done(features::features(rest)),
        Some("predict") => done(predict::predict(rest)),
        Some("score") => done(score::score(rest)),
        Some("generate") => generate::generate(rest),
        Some("synth-stats") => synth_stats::synth_stats(rest),
        Some("simulate-glove") => done(simulate_glove::simulate_glove(rest)),
        Some("decode-glove") => done(decode_glove::decode_glove(rest)),
        Some("bench-online") => done(bench_online::bench_online_cmd(rest)),
        Some("sweep") => done(sweep::sweep(rest)),
        Some("fuzz") => fuzz::fuzz(rest),
        Some("convert-annotation") => done(convert_annotation::convert_annotation(rest)),
        Some(other) => Err(format!("unknown command '{other}'\n{}", usage())),
    };
    match result {
        Ok(code) => code,
        Err(message) => {
            eprintln!("handseg: {message}");
            ExitCode::from(2)
        }
    }
}
