//! Solver throughput (the same measurement as `shellcrack bench`): beam-steps per second of
//! the force stage, the integration stage and the whole step, with 1 thread and all threads.
//!
//! `cargo bench --no-default-features --bench throughput` (SHELLCRACK_BENCH_ELEMENTS sets the
//! lattice size, default 60 000).

fn main() {
    let n = std::env::var("SHELLCRACK_BENCH_ELEMENTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(60_000);
    let results = shellcrack::studies::bench::throughput::run_bench(n, 200);
    print!("{}", shellcrack::studies::bench::throughput::format_bench(&results));
}
