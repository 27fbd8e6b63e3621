//! A trajectory while it is being made: the engine hands its samples, as it computes them,
//! to the recorders that follow the run, so that writing the recordings overlaps the run
//! instead of coming after it. The rapier run is the slow one of a default command and
//! uses one core; the recorders use the other (docs/benchmarks.md, "Recording").
//!
//! One writer ([`SampleFeed::append`], [`SampleFeed::close`]) and any number of readers,
//! each with its own copy ([`SampleFeed::follow`]). What a reader ends up with does not
//! depend on when it read: only on the samples and the end, so a recording made while the
//! run goes is the same as one made after it.

use crate::trajectory::{RunEnd, Sample, Solver, Trajectory};
use std::sync::{Condvar, Mutex, MutexGuard};

/// Samples of one solver's run as they are made, and its end once it is over.
#[derive(Debug)]
pub struct SampleFeed<S: Sample> {
    solver: Solver,
    sample_dt: f64,
    state: Mutex<FeedState<S>>,
    grown: Condvar,
}

#[derive(Debug)]
struct FeedState<S> {
    samples: Vec<S>,
    end: Option<RunEnd>,
}

impl<S: Sample> SampleFeed<S> {
    /// An empty feed of `solver`'s samples spaced `sample_dt`, s.
    pub fn new(solver: Solver, sample_dt: f64) -> Self {
        Self {
            solver,
            sample_dt,
            state: Mutex::new(FeedState {
                samples: Vec::new(),
                end: None,
            }),
            grown: Condvar::new(),
        }
    }

    /// A closed feed holding `trajectory` whole (the recorders' input for a finished run).
    pub fn complete(trajectory: &Trajectory<S>) -> Self {
        let feed = Self::new(trajectory.solver, trajectory.sample_dt);
        let mut samples = trajectory.samples.clone();
        feed.append(&mut samples);
        feed.close(trajectory.end.clone());
        feed
    }

    /// Spacing of the samples, s.
    pub fn sample_dt(&self) -> f64 {
        self.sample_dt
    }

    /// An empty trajectory of this feed's solver and spacing, to [`SampleFeed::follow`]
    /// into.
    pub fn empty_trajectory(&self) -> Trajectory<S> {
        Trajectory {
            solver: self.solver,
            sample_dt: self.sample_dt,
            samples: Vec::new(),
            end: RunEnd::Completed,
        }
    }

    fn lock(&self) -> MutexGuard<'_, FeedState<S>> {
        // A reader that panicked holding the lock left the samples intact (it only reads).
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Append `samples` (emptied), the next ones in time, and wake the readers. Ignored
    /// once the feed is closed.
    pub fn append(&self, samples: &mut Vec<S>) {
        let mut state = self.lock();
        if state.end.is_none() {
            state.samples.append(samples);
        }
        samples.clear();
        drop(state);
        self.grown.notify_all();
    }

    /// The run is over, ended as `end`: no more samples. Only the first close counts.
    pub fn close(&self, end: RunEnd) {
        let mut state = self.lock();
        if state.end.is_none() {
            state.end = Some(end);
        }
        drop(state);
        self.grown.notify_all();
    }

    /// Whether the run is over.
    pub fn is_closed(&self) -> bool {
        self.lock().end.is_some()
    }

    /// Bring `copy` up to date: wait until the feed holds samples `copy` lacks or is
    /// closed, then copy them (and the end, once closed). Returns whether `copy` is now
    /// the whole run. `copy` must have been made by [`SampleFeed::empty_trajectory`] and
    /// only grown by this method.
    pub fn follow(&self, copy: &mut Trajectory<S>) -> bool {
        let have = copy.samples.len();
        let state = self
            .grown
            .wait_while(self.lock(), |s| s.samples.len() == have && s.end.is_none())
            .unwrap_or_else(|e| e.into_inner());
        copy.samples.extend_from_slice(&state.samples[have..]);
        match &state.end {
            Some(end) => {
                copy.end = end.clone();
                true
            }
            None => false,
        }
    }
}

/// Closes a feed when dropped, with a failed end unless the run closed it itself: a
/// solver that panics must not leave its recorders waiting for ever.
pub struct CloseOnDrop<'a, S: Sample>(pub Option<&'a SampleFeed<S>>);

impl<S: Sample> Drop for CloseOnDrop<'_, S> {
    fn drop(&mut self) {
        if let Some(feed) = self.0 {
            feed.close(RunEnd::Failed {
                t: 0.0,
                reason: "the solver stopped without finishing its run".into(),
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::ShakeSample;

    fn sample(t: f64) -> ShakeSample {
        ShakeSample {
            t,
            x: 0.0,
            vx: 0.0,
            phi: 0.0,
        }
    }

    #[test]
    fn a_reader_gets_every_sample_and_the_end_whatever_the_timing() {
        let feed = SampleFeed::new(Solver::Engine, 0.5);
        let read = std::thread::scope(|scope| {
            let reader = scope.spawn(|| {
                let mut copy = feed.empty_trajectory();
                let mut calls = 0;
                while !feed.follow(&mut copy) {
                    calls += 1;
                }
                (copy, calls)
            });
            for k in 0..100 {
                let mut batch = vec![sample(k as f64 * 0.5)];
                feed.append(&mut batch);
                assert!(batch.is_empty());
            }
            let end = RunEnd::Failed {
                t: 49.5,
                reason: "test".into(),
            };
            feed.close(end);
            reader.join().unwrap()
        });
        let (copy, calls) = read;
        assert_eq!(copy.samples.len(), 100);
        assert!(
            calls <= 100,
            "a call returns only with new samples or the end"
        );
        assert!(
            copy.samples
                .iter()
                .enumerate()
                .all(|(k, s)| s.t == k as f64 * 0.5)
        );
        assert!(matches!(copy.end, RunEnd::Failed { .. }));
        // Samples after the close are refused, and a second close does not change the end.
        feed.append(&mut vec![sample(99.0)]);
        feed.close(RunEnd::Completed);
        let mut again = feed.empty_trajectory();
        assert!(feed.follow(&mut again));
        assert_eq!(again.samples.len(), 100);
        assert!(matches!(again.end, RunEnd::Failed { .. }));
    }

    #[test]
    fn a_dropped_guard_closes_the_feed_so_no_reader_waits_for_ever() {
        let feed: SampleFeed<ShakeSample> = SampleFeed::new(Solver::Engine, 1e-3);
        drop(CloseOnDrop(Some(&feed)));
        assert!(feed.is_closed());
        let mut copy = feed.empty_trajectory();
        assert!(feed.follow(&mut copy));
        assert!(copy.failed());
    }
}
