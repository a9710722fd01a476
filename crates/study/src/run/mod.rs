//! Running a study: the parallel, ordered, resumable [`runner`], [`shard`]s and their
//! [`merge`], the output directory's [`lock`], and the [`guard`] of the results already there.

pub mod guard;
pub mod lock;
pub mod merge;
pub mod row_check;
pub mod runner;
pub mod shard;
pub mod verify;
