//! The `airride` command line's engine: one run with its recorders (`runner`), the checks of
//! output paths (`outputs`), interrupts (`interrupt`), batches (combinations, shards, threads,
//! summary tables), merging shard outputs, file checks, and the targets a strategy is held to on
//! a suite (`targets`). The binary (`main.rs`) parses
//! arguments, prints and sets exit codes.

pub mod batch;
pub mod bench;
pub mod check;
pub mod interrupt;
pub mod outputs;
pub mod runner;
pub mod suite;
pub mod targets;

/// The allocator of every program built on this crate: the `airride` binary, its benches and
/// its tests. jemalloc returns freed memory to shared size classes, so a run's resident set
/// stays flat however long it runs; glibc's per-thread arenas grew by a quarter between a 100 s
/// and a 1000 s recorded run under the recorders' threads (`benches/memory.rs`).
#[cfg(not(target_env = "msvc"))]
#[global_allocator]
static ALLOCATOR: tikv_jemallocator::Jemalloc = tikv_jemallocator::Jemalloc;
