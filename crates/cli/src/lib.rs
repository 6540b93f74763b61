//! The `airride` command line's engine: one run with its recorders (`runner`), batches (combinations, shards, threads, summary tables),
//! merging shard outputs, and file checks. The binary (`main.rs`) parses arguments, prints and
//! sets exit codes.

pub mod batch;
pub mod check;
pub mod runner;
