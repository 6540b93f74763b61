//! The `airride` command line's engine: one run with its recorders (`runner`), the checks of
//! output paths (`outputs`), interrupts (`interrupt`), batches (combinations, shards, threads,
//! summary tables), merging shard outputs, and file checks. The binary (`main.rs`) parses
//! arguments, prints and sets exit codes.

pub mod batch;
pub mod check;
pub mod interrupt;
pub mod outputs;
pub mod runner;
