//! [`PerMode`]: a value computed once per mode (quick or full) and shared by every figure of
//! the process, for the experiments several figures read.

use std::sync::{Arc, Mutex};

use anyhow::{Result, anyhow};

/// A value per mode, computed on first use.
pub(crate) struct PerMode<T> {
    /// What the value is, for the error of a poisoned lock.
    what: &'static str,
    /// The full run's value, then the quick run's.
    computed: Mutex<[Option<Arc<T>>; 2]>,
}

impl<T> PerMode<T> {
    /// Nothing computed yet; `what` names the value (e.g. "experiment").
    pub(crate) const fn new(what: &'static str) -> PerMode<T> {
        PerMode {
            what,
            computed: Mutex::new([None, None]),
        }
    }

    /// The value of this mode, from `compute` on first use. The lock is held while it
    /// computes, so that figures asking at once wait for one computation.
    pub(crate) fn get_or_compute(
        &self,
        quick: bool,
        compute: impl FnOnce() -> Result<T>,
    ) -> Result<Arc<T>> {
        let mut computed = self
            .computed
            .lock()
            .map_err(|_| anyhow!("the {} cache was poisoned by a panic", self.what))?;
        let slot = &mut computed[usize::from(quick)];
        if let Some(found) = slot {
            return Ok(Arc::clone(found));
        }
        let value = Arc::new(compute()?);
        *slot = Some(Arc::clone(&value));
        Ok(value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_mode_is_computed_once() {
        let cache: PerMode<u32> = PerMode::new("test value");
        let mut calls = 0;
        for quick in [true, false, true, false] {
            let value = cache
                .get_or_compute(quick, || {
                    calls += 1;
                    Ok(if quick { 1 } else { 2 })
                })
                .unwrap();
            assert_eq!(*value, if quick { 1 } else { 2 });
        }
        assert_eq!(calls, 2);
    }

    #[test]
    fn a_failed_computation_is_tried_again() {
        let cache: PerMode<u32> = PerMode::new("test value");
        assert!(cache.get_or_compute(true, || Err(anyhow!("no"))).is_err());
        assert_eq!(*cache.get_or_compute(true, || Ok(7)).unwrap(), 7);
    }
}
