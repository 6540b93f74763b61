//! The `airride` command line's engine: batches (combinations, shards, threads, summary tables),
//! merging shard outputs, and file checks. The binary (`main.rs`) parses arguments, prints and
//! sets exit codes.

pub mod batch;
pub mod check;
