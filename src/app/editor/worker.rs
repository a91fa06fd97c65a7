//! Background jobs with cancellation and a generation counter.
//!
//! [`Worker::submit`] starts a job on its own thread and returns its generation (strictly
//! increasing). Submitting again cancels the previous job (its [`JobCtl::cancelled`] turns true)
//! and, whatever that job does, its result is dropped when it arrives: [`Worker::poll`] accepts
//! only the result of the newest generation, so a superseded result never overwrites a newer
//! one. The last accepted result stays available ([`Worker::latest`]) while a new job runs.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};

/// What a running job sees: its cancel flag, a progress slot (0..=1) and, for a job run on
/// the UI thread, a deadline.
#[derive(Debug, Default)]
pub struct JobCtl {
    cancel: AtomicBool,
    progress: AtomicU32,
    deadline: Option<std::time::Instant>,
}

impl JobCtl {
    /// A control whose job counts as cancelled once `deadline` has passed (a job tried on the
    /// UI thread that turns out slow stops and goes to a worker).
    pub fn with_deadline(deadline: std::time::Instant) -> Self {
        JobCtl {
            deadline: Some(deadline),
            ..JobCtl::default()
        }
    }

    /// True once a newer job was submitted (the job should return `None` soon), or past the
    /// deadline.
    pub fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed) || self.timed_out()
    }

    /// Whether the deadline (if any) has passed.
    pub fn timed_out(&self) -> bool {
        self.deadline
            .is_some_and(|d| std::time::Instant::now() >= d)
    }

    /// Reports progress as a fraction in [0, 1] (clamped; NaN reads as 0).
    pub fn set_progress(&self, f: f32) {
        let f = if f.is_nan() { 0.0 } else { f.clamp(0.0, 1.0) };
        self.progress.store(f.to_bits(), Ordering::Relaxed);
    }

    fn progress(&self) -> f32 {
        f32::from_bits(self.progress.load(Ordering::Relaxed))
    }
}

/// One kind of background computation producing `R`.
#[derive(Debug)]
pub struct Worker<R> {
    tx: Sender<(u64, Option<R>)>,
    rx: Receiver<(u64, Option<R>)>,
    generation: u64,
    /// Jobs whose threads have not reported back yet (generation, control).
    in_flight: Vec<(u64, Arc<JobCtl>)>,
    latest: Option<(u64, R)>,
}

impl<R: Send + 'static> Default for Worker<R> {
    fn default() -> Self {
        Self::new()
    }
}

impl<R: Send + 'static> Worker<R> {
    /// A worker with no job and no result.
    pub fn new() -> Self {
        let (tx, rx) = channel();
        Worker {
            tx,
            rx,
            generation: 0,
            in_flight: Vec::new(),
            latest: None,
        }
    }

    fn cancel_all(&mut self) {
        for (_, ctl) in &self.in_flight {
            ctl.cancel.store(true, Ordering::Relaxed);
        }
    }

    /// Cancels the running jobs (if any) and starts `job` on a new thread. The job returns `None`
    /// when it stopped because it was cancelled. Returns the new generation.
    pub fn submit(&mut self, job: impl FnOnce(&JobCtl) -> Option<R> + Send + 'static) -> u64 {
        self.cancel_all();
        self.generation += 1;
        let generation = self.generation;
        let ctl = Arc::new(JobCtl::default());
        let (tx, c) = (self.tx.clone(), ctl.clone());
        let spawned = std::thread::Builder::new()
            .name(format!("conica-job-{generation}"))
            .spawn(move || {
                let r = job(&c);
                // The receiver may be gone (app closing): nothing to do then.
                let _ = tx.send((generation, r));
            });
        if spawned.is_ok() {
            self.in_flight.push((generation, ctl));
        }
        generation
    }

    /// Cancels the running jobs (if any) without starting another: their results will be
    /// dropped. Used when the newest input is computed synchronously instead, or queued.
    pub fn supersede(&mut self) {
        self.cancel_all();
        self.generation += 1;
    }

    /// Takes finished results; accepts only the newest generation's (older ones are dropped).
    /// Returns true when a new result was accepted.
    pub fn poll(&mut self) -> bool {
        let mut accepted = false;
        while let Ok((g, r)) = self.rx.try_recv() {
            self.in_flight.retain(|(h, _)| *h != g);
            if g == self.generation
                && let Some(r) = r
            {
                self.latest = Some((g, r));
                accepted = true;
            }
        }
        accepted
    }

    /// The last accepted result and its generation.
    pub fn latest(&self) -> Option<&(u64, R)> {
        self.latest.as_ref()
    }

    /// Takes the last accepted result out.
    pub fn take_latest(&mut self) -> Option<(u64, R)> {
        self.latest.take()
    }

    /// Newest generation submitted.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Whether the newest job is still running.
    pub fn pending(&self) -> bool {
        self.in_flight.iter().any(|(g, _)| *g == self.generation)
    }

    /// Whether any job (newest or superseded) still occupies a thread.
    pub fn busy(&self) -> bool {
        !self.in_flight.is_empty()
    }

    /// Progress of the newest running job (None when idle).
    pub fn progress(&self) -> Option<f32> {
        self.in_flight
            .iter()
            .find(|(g, _)| *g == self.generation)
            .map(|(_, c)| c.progress())
    }
}
