//! When to fan work out to rayon's threads, and when not to.
//!
//! Handing a job to the thread pool and waiting for it costs tens of microseconds, more than
//! a small update takes on one thread (a pop-up target in a 3-obstacle scene is a few
//! hundred visibility tests). Below this many units of work, loops run on the calling thread.

use rayon::prelude::*;

/// Units of work (pair tests, or nodes times Dijkstra rows) below which a loop stays on the
/// calling thread.
pub(crate) const PARALLEL_WORK_THRESHOLD: usize = 20_000;

/// `(0..n).flat_map(f)`, in parallel when `work` is large.
pub(crate) fn flat_map_range<T, I, F>(n: u32, work: usize, f: F) -> Vec<T>
where
    T: Send,
    I: IntoIterator<Item = T>,
    F: Fn(u32) -> I + Sync + Send,
{
    if work < PARALLEL_WORK_THRESHOLD {
        (0..n).flat_map(f).collect()
    } else {
        (0..n).into_par_iter().flat_map_iter(f).collect()
    }
}

/// `items.iter().map(f)`, in parallel when `work` is large.
pub(crate) fn map_slice<S, T, F>(items: &[S], work: usize, f: F) -> Vec<T>
where
    S: Sync,
    T: Send,
    F: Fn(&S) -> T + Sync + Send,
{
    if work < PARALLEL_WORK_THRESHOLD {
        items.iter().map(f).collect()
    } else {
        items.par_iter().map(f).collect()
    }
}

/// `items.iter_mut().map(f)`, in parallel when `work` is large.
pub(crate) fn map_slice_mut<S, T, F>(items: &mut [S], work: usize, f: F) -> Vec<T>
where
    S: Send,
    T: Send,
    F: Fn(&mut S) -> T + Sync + Send,
{
    if work < PARALLEL_WORK_THRESHOLD {
        items.iter_mut().map(f).collect()
    } else {
        items.par_iter_mut().map(f).collect()
    }
}
