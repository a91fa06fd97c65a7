//! One cached computation ([`Slot`]): on the UI thread while quick, on a worker thread once a
//! run took longer than [`SYNC_BUDGET_MS`]; a superseded result is dropped.

use std::sync::Arc;

use std::time::Instant;

use super::*;
use crate::app::document::{FitSettings, PolylineSettings};
use crate::app::editor::worker::{JobCtl, Worker};
use crate::geom::AnyCurve;

/// Where a slot's computation runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BackgroundPolicy {
    /// On the UI thread while its last run took less than [`SYNC_BUDGET_MS`], else on a worker.
    #[default]
    Auto,
    /// Always on a worker thread.
    Always,
    /// Always on the UI thread (benchmarks).
    Never,
}

/// A computation that took longer than this (ms) runs on a worker thread next time.
pub const SYNC_BUDGET_MS: f64 = 8.0;

/// One cached computation: the key of the newest request, the last good result (kept while a
/// newer one is computed), and the worker with at most one queued request. While a superseded
/// job still occupies the worker thread, only the newest request waits (no pile-up of threads).
#[derive(Debug)]
pub struct Slot<K, R> {
    pub(super) key: Option<K>,
    /// The last good result (kept while a newer request is computed; `None` after an error).
    pub value: Option<Arc<R>>,
    /// The last error (the newest request's).
    pub error: Option<DerivedError>,
    worker: Worker<(Result<R, DerivedError>, f64)>,
    queued: Option<K>,
    last_ms: f64,
    /// Completed computations (synchronous or background).
    pub runs: u64,
}

impl<K, R> Default for Slot<K, R>
where
    K: Clone + PartialEq + Send + 'static,
    R: Send + 'static,
{
    fn default() -> Self {
        Slot {
            key: None,
            value: None,
            error: None,
            worker: Worker::new(),
            queued: None,
            last_ms: 0.0,
            runs: 0,
        }
    }
}

impl<K, R> Slot<K, R>
where
    K: Clone + PartialEq + Send + 'static,
    R: Send + 'static,
{
    fn start(&mut self, key: K, compute: fn(&K, &JobCtl) -> Result<R, DerivedError>) {
        self.worker.submit(move |ctl| {
            let t0 = Instant::now();
            let r = compute(&key, ctl);
            if ctl.cancelled() {
                // Superseded: its result would be dropped anyway.
                return None;
            }
            Some((r, t0.elapsed().as_secs_f64() * 1e3))
        });
    }

    /// Brings the slot up to date with `want` (`None`: nothing to compute, the value is
    /// dropped). Returns true when the value or error changed.
    ///
    /// `cost_ratio` estimates how much longer the new request takes than the last completed one
    /// (1 when unknown): with [`BackgroundPolicy::Auto`] it goes to the worker when
    /// `last run × cost_ratio` exceeds [`SYNC_BUDGET_MS`], so a jump to a much finer setting
    /// does not freeze the UI for one frame first.
    pub fn update(
        &mut self,
        want: Option<K>,
        policy: BackgroundPolicy,
        cost_ratio: f64,
        compute: fn(&K, &JobCtl) -> Result<R, DerivedError>,
    ) -> bool {
        let mut changed = false;
        let Some(want) = want else {
            if self.key.is_some() || self.value.is_some() {
                self.worker.supersede();
                self.queued = None;
                self.key = None;
                self.value = None;
                self.error = None;
                changed = true;
            }
            self.worker.poll();
            return changed;
        };
        if self.key.as_ref() != Some(&want) {
            self.key = Some(want.clone());
            let background = match policy {
                BackgroundPolicy::Always => true,
                BackgroundPolicy::Never => false,
                BackgroundPolicy::Auto => {
                    let r = if cost_ratio.is_finite() {
                        cost_ratio.max(1.0)
                    } else {
                        1.0
                    };
                    self.last_ms * r > SYNC_BUDGET_MS
                }
            };
            if background {
                if self.worker.busy() {
                    self.worker.supersede();
                    self.queued = Some(want);
                } else {
                    self.start(want, compute);
                }
            } else {
                self.worker.supersede();
                self.queued = None;
                let t0 = Instant::now();
                // With `Auto`, a run that takes longer than the budget stops at its next check of
                // the control (the fit checks it at every trial) and moves to a worker: the UI
                // never waits long for a result, even the first time.
                let ctl = match policy {
                    BackgroundPolicy::Auto => JobCtl::with_deadline(
                        t0 + std::time::Duration::from_secs_f64(SYNC_BUDGET_MS / 1e3),
                    ),
                    _ => JobCtl::default(),
                };
                let r = compute(&want, &ctl);
                self.last_ms = t0.elapsed().as_secs_f64() * 1e3;
                if ctl.timed_out() && r.is_err() {
                    self.start(want, compute);
                } else {
                    self.set(r);
                    changed = true;
                }
            }
        }
        if self.worker.poll()
            && let Some((_, (r, ms))) = self.worker.take_latest()
        {
            self.last_ms = ms;
            self.set(r);
            changed = true;
        }
        if !self.worker.busy()
            && let Some(k) = self.queued.take()
        {
            self.start(k, compute);
        }
        changed
    }

    /// Brings the slot to `want` with the error `err` instead of computing it (its input is
    /// known to have no result). Returns true when the value or error changed.
    pub fn fail(&mut self, want: K, err: DerivedError) -> bool {
        if self.key.as_ref() == Some(&want) && self.error.as_ref() == Some(&err) {
            return false;
        }
        self.worker.supersede();
        self.queued = None;
        self.key = Some(want);
        self.set(Err(err));
        true
    }

    fn set(&mut self, r: Result<R, DerivedError>) {
        self.runs += 1;
        match r {
            Ok(v) => {
                self.value = Some(Arc::new(v));
                self.error = None;
            }
            Err(e) => {
                // The input has no result (a straight curve has no polyline): nothing is shown
                // but the message, rather than a stale result for another input.
                self.value = None;
                self.error = Some(e);
            }
        }
    }

    /// Whether the newest request is still being computed.
    pub fn pending(&self) -> bool {
        self.worker.pending() || self.queued.is_some()
    }

    /// Progress of the running job.
    pub fn progress(&self) -> Option<f32> {
        if self.pending() {
            Some(self.worker.progress().unwrap_or(0.0))
        } else {
            None
        }
    }

    /// Duration of the last completed computation in ms.
    pub fn last_ms(&self) -> f64 {
        self.last_ms
    }
}

pub(super) type PolyKey = (AnyCurve, PolylineSettings, ById<SmoothDerived>);

pub(super) fn compute_polyline(
    k: &PolyKey,
    _ctl: &JobCtl,
) -> Result<PolylineDerived, DerivedError> {
    polyline_derived(&k.0, &k.1, &k.2.0.samples)
}

pub(super) fn compute_fit(
    k: &(AnyCurve, FitSettings),
    ctl: &JobCtl,
) -> Result<FitDerived, DerivedError> {
    // Progress is the fraction of the domain covered by accepted arcs; a newer request cancels.
    fit_derived_observed(&k.0, &k.1, &mut |f| {
        ctl.set_progress(f as f32);
        !ctl.cancelled()
    })
}

pub(super) fn compute_psi(
    k: &(AnyCurve, ById<PolylineDerived>),
    _ctl: &JobCtl,
) -> Result<PsiDerived, DerivedError> {
    psi_derived(&k.0, &k.1.0)
}

/// Identity of an `Arc` for cache keys (equal only to itself).
#[derive(Debug, Clone)]
pub struct ById<T>(pub Arc<T>);

impl<T> PartialEq for ById<T> {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::time::Duration;

    static CALLS: [AtomicUsize; 8] = [const { AtomicUsize::new(0) }; 8];

    /// Sleeps `k.0` ms, counts the call for `k.1`, returns `k.1`.
    fn slow(k: &(u64, usize), _: &JobCtl) -> Result<usize, DerivedError> {
        CALLS[k.1].fetch_add(1, Ordering::SeqCst);
        std::thread::sleep(Duration::from_millis(k.0));
        Ok(k.1)
    }

    fn wait(s: &mut Slot<(u64, usize), usize>, key: (u64, usize)) {
        let t0 = Instant::now();
        while s.pending() {
            assert!(t0.elapsed().as_secs() < 20, "the job never finished");
            std::thread::sleep(Duration::from_millis(1));
            s.update(Some(key), BackgroundPolicy::Always, 1.0, slow);
        }
    }

    #[test]
    fn a_busy_slot_queues_only_the_newest_request() {
        let mut s: Slot<(u64, usize), usize> = Slot::default();
        s.update(Some((150, 1)), BackgroundPolicy::Always, 1.0, slow);
        assert!(s.pending());
        s.update(Some((0, 2)), BackgroundPolicy::Always, 1.0, slow);
        s.update(Some((0, 3)), BackgroundPolicy::Always, 1.0, slow);
        wait(&mut s, (0, 3));
        assert_eq!(s.value.as_deref(), Some(&3));
        assert_eq!(CALLS[1].load(Ordering::SeqCst), 1);
        assert_eq!(
            CALLS[2].load(Ordering::SeqCst),
            0,
            "a request superseded while queued never runs"
        );
        assert_eq!(CALLS[3].load(Ordering::SeqCst), 1);
        assert_eq!(s.runs, 1, "job 1's late result was dropped");
    }

    #[test]
    fn auto_policy_moves_slow_or_costlier_work_to_the_worker() {
        let mut s: Slot<(u64, usize), usize> = Slot::default();
        s.update(Some((0, 4)), BackgroundPolicy::Auto, 1.0, slow);
        assert_eq!(s.value.as_deref(), Some(&4), "quick work is done at once");
        assert!(!s.pending());
        s.last_ms = 5.0;
        s.update(Some((0, 5)), BackgroundPolicy::Auto, 1.0, slow);
        assert_eq!(s.value.as_deref(), Some(&5));
        s.last_ms = 5.0;
        // Twice the cost of a 5 ms run exceeds the 8 ms budget: the worker takes it, the last
        // good value stays meanwhile.
        s.update(Some((30, 6)), BackgroundPolicy::Auto, 2.0, slow);
        assert!(s.pending());
        assert_eq!(s.value.as_deref(), Some(&5));
        wait(&mut s, (30, 6));
        assert_eq!(s.value.as_deref(), Some(&6));
    }

    #[test]
    fn an_error_replaces_the_value_by_its_message() {
        fn fails(_: &u8, _: &JobCtl) -> Result<u8, DerivedError> {
            Err(DerivedError::NoPolylinePiece)
        }
        fn ok(k: &u8, _: &JobCtl) -> Result<u8, DerivedError> {
            Ok(*k)
        }
        let mut s: Slot<u8, u8> = Slot::default();
        s.update(Some(1), BackgroundPolicy::Never, 1.0, ok);
        s.update(Some(2), BackgroundPolicy::Never, 1.0, fails);
        assert!(s.value.is_none());
        assert_eq!(s.error, Some(DerivedError::NoPolylinePiece));
        s.update(Some(3), BackgroundPolicy::Never, 1.0, ok);
        assert_eq!(s.value.as_deref(), Some(&3));
        assert!(s.error.is_none());
        s.update(None, BackgroundPolicy::Never, 1.0, ok);
        assert!(s.value.is_none() && s.error.is_none());
    }
}
