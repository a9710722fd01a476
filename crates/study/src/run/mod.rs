//! Running a study: the parallel, ordered, resumable [`runner`], [`shard`]s and their
//! [`merge`], and the output directory's [`lock`].

pub mod lock;
pub mod merge;
pub mod runner;
pub mod shard;
