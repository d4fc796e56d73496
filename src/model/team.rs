//! A fixed team of threads for the explicit step: static shares, one fork and join per
//! parallel loop, workers that stay awake between loops.
//!
//! An explicit step of a 20 k-node plate takes about 0.5 ms on one core and has four
//! parallel loops. Through rayon's work stealing the second core brought nothing (issue 11,
//! 2026-12-17: 25.5 against 26.2 ns per node-step, `perf` counting 96 % of the samples on
//! the stepping thread): a pool thread that finds no work soon sleeps in the kernel, and a
//! sleeping vCPU takes longer to wake than one loop lasts, so the stepping thread had done
//! the loop alone by the time a thief arrived.
//!
//! A team of n members (the calling thread is member 0, n − 1 workers are spawned once) runs
//! a loop as [`Team::run_parts`]: the loop's parts (one a member, contiguous shares of the
//! data, [`share`]) are published, each member first claims the part of its own index,
//! then any part still unclaimed, and the caller returns when every part is done. A worker
//! without a loop spins on the loop counter for [`SPIN_TIME`] (long enough to bridge the
//! serial parts of a step and the bookkeeping between steps) and only then parks; the caller
//! unparks the parked ones but never waits for a worker to arrive: a worker that other
//! processes keep from running leaves its part to the caller. Which member computes which
//! part does not matter to any result: the explicit step's sums all have an order fixed by
//! the data (module [`super::explicit_assembly`]), and the run is the same bit for bit on
//! any team size.

use std::ops::Range;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, AtomicPtr, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

/// How long a worker without work spins before it parks.
pub const SPIN_TIME: Duration = Duration::from_micros(200);

/// Spins between two looks at the clock.
const SPINS: usize = 128;

/// A loop of the team: called once per member that joins it, with the member's index.
type Job<'a> = &'a (dyn Fn(usize) + Sync);

/// What the members share.
struct Shared {
    /// Loops started so far; a change tells the workers to look at the published one.
    epoch: AtomicUsize,
    /// The epoch of the loop that workers may still join, 0 once the caller closed it.
    open: AtomicUsize,
    /// The current loop: a pointer to the caller's [`Job`].
    job: AtomicPtr<()>,
    /// Workers inside the current loop.
    active: AtomicUsize,
    /// A worker's share panicked in the current loop.
    panicked: AtomicBool,
    shutdown: AtomicBool,
    /// Per worker: parked, or about to park.
    parked: Vec<AtomicBool>,
}

/// A team of threads (see the module documentation).
pub struct Team {
    shared: Arc<Shared>,
    workers: Vec<JoinHandle<()>>,
}

impl std::fmt::Debug for Team {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Team({} members)", self.members())
    }
}

impl Team {
    /// A team of `members` threads (at least 1): the caller and `members − 1` workers.
    pub fn new(members: usize) -> Self {
        let members = members.max(1);
        let shared = Arc::new(Shared {
            epoch: AtomicUsize::new(0),
            open: AtomicUsize::new(0),
            job: AtomicPtr::new(std::ptr::null_mut()),
            active: AtomicUsize::new(0),
            panicked: AtomicBool::new(false),
            shutdown: AtomicBool::new(false),
            parked: (1..members).map(|_| AtomicBool::new(false)).collect(),
        });
        let workers = (1..members)
            .map(|m| {
                let shared = Arc::clone(&shared);
                thread::Builder::new()
                    .name(format!("delam-team-{m}"))
                    .spawn(move || work(&shared, m))
                    .expect("a thread for the explicit team")
            })
            .collect();
        Self { shared, workers }
    }

    /// Number of members, the caller included.
    pub fn members(&self) -> usize {
        self.workers.len() + 1
    }

    /// Run `job(m)` on the calling thread (m = 0) and on every worker m that arrives before
    /// the caller's `job(0)` returned; return when all that joined have returned. `job` must
    /// therefore do everything whichever members join (claim its work). A panic in a
    /// worker is raised here.
    fn run(&self, job: impl Fn(usize) + Sync) {
        if self.workers.is_empty() {
            job(0);
            return;
        }
        let job: Job = &job;
        let s = &*self.shared;
        s.panicked.store(false, Ordering::Relaxed);
        s.job
            .store(&job as *const Job as *mut (), Ordering::Release);
        let epoch = s.epoch.load(Ordering::Relaxed) + 1;
        s.open.store(epoch, Ordering::SeqCst);
        s.epoch.store(epoch, Ordering::SeqCst);
        for (w, p) in s.parked.iter().enumerate() {
            if p.load(Ordering::SeqCst) {
                self.workers[w].thread().unpark();
            }
        }
        /// Closes the loop and waits for the workers inside it, also when the caller's share
        /// unwinds: they read `job`.
        struct Close<'a>(&'a Shared);
        impl Drop for Close<'_> {
            fn drop(&mut self) {
                self.0.open.store(0, Ordering::SeqCst);
                let start = Instant::now();
                while self.0.active.load(Ordering::SeqCst) != 0 {
                    for _ in 0..SPINS {
                        std::hint::spin_loop();
                    }
                    // A worker descheduled by other processes: give it the core.
                    if start.elapsed() > SPIN_TIME {
                        thread::yield_now();
                    }
                }
            }
        }
        let close = Close(s);
        job(0);
        drop(close);
        if s.panicked.swap(false, Ordering::AcqRel) {
            panic!("a part of a parallel loop of the explicit step panicked");
        }
    }

    /// Run `job(i, parts[i])` for every part, on the members of the team (member m first
    /// claims part m·parts/members, then the next unclaimed ones in turn), and return when
    /// all are done.
    pub fn run_parts<T: Send>(&self, parts: Vec<T>, job: impl Fn(usize, T) + Sync) {
        let n = parts.len();
        if self.workers.is_empty() || n <= 1 {
            for (i, p) in parts.into_iter().enumerate() {
                job(i, p);
            }
            return;
        }
        let slots: Vec<Mutex<Option<T>>> = parts.into_iter().map(|p| Mutex::new(Some(p))).collect();
        let members = self.members();
        self.run(|m| {
            let first = m * n / members;
            for i in (first..n).chain(0..first) {
                // A slot locked by another member is being claimed by it.
                let part = match slots[i].try_lock() {
                    Ok(mut slot) => slot.take(),
                    Err(_) => None,
                };
                if let Some(part) = part {
                    job(i, part);
                }
            }
        });
    }

    /// The bounds of the members' shares of `len` items in whole `grain`s (the last may be
    /// short): member m has `bounds[m]..bounds[m + 1]`.
    pub fn bounds(&self, len: usize, grain: usize) -> Vec<usize> {
        (0..=self.members())
            .map(|m| share(len, grain, m, self.members()).start)
            .collect()
    }
}

/// Member `m`'s share of `len` items split in whole `grain`s among `members`: contiguous,
/// in member order, sizes differing by at most one grain (`m = members` gives the empty
/// range at `len`).
pub fn share(len: usize, grain: usize, m: usize, members: usize) -> Range<usize> {
    let grains = len.div_ceil(grain.max(1));
    let at = |m: usize| (m * grains / members * grain).min(len);
    at(m)..at((m + 1).min(members))
}

/// `s` cut at `bounds` (ascending, from 0 to `s.len()`): the members' parts.
pub fn split<'a, T>(s: &'a mut [T], bounds: &[usize]) -> Vec<&'a mut [T]> {
    let mut parts = Vec::with_capacity(bounds.len().saturating_sub(1));
    let mut rest = s;
    for w in bounds.windows(2) {
        let (head, tail) = rest.split_at_mut(w[1] - w[0]);
        parts.push(head);
        rest = tail;
    }
    parts
}

impl Drop for Team {
    fn drop(&mut self) {
        self.shared.shutdown.store(true, Ordering::SeqCst);
        self.shared.epoch.fetch_add(1, Ordering::SeqCst);
        for w in self.workers.drain(..) {
            w.thread().unpark();
            // A worker's panics are caught and raised by `run`: the join cannot fail.
            let _ = w.join();
        }
    }
}

/// The loop of worker `m`: wait for a loop, join it while it is open.
fn work(s: &Shared, m: usize) {
    let mut seen = 0;
    loop {
        seen = wait(s, m, seen);
        if s.shutdown.load(Ordering::SeqCst) {
            return;
        }
        s.active.fetch_add(1, Ordering::SeqCst);
        // Either this sees the loop still open, or the caller, which closes it before it
        // reads `active`, waits for this worker to leave.
        if s.open.load(Ordering::SeqCst) == seen {
            let job = s.job.load(Ordering::Acquire) as *const Job;
            // SAFETY: `run` stores a pointer to its live `Job` before it opens the loop, and
            // does not return (nor unwind past the job) before it closed the loop and saw
            // `active` at zero, i.e. after this worker's last use of `job`.
            let outcome = catch_unwind(AssertUnwindSafe(|| unsafe { (*job)(m) }));
            if outcome.is_err() {
                s.panicked.store(true, Ordering::Release);
            }
        }
        s.active.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Wait until the epoch differs from `seen` (spin for [`SPIN_TIME`], then park); the new
/// epoch.
fn wait(s: &Shared, m: usize, seen: usize) -> usize {
    let start = Instant::now();
    loop {
        for _ in 0..SPINS {
            let e = s.epoch.load(Ordering::Acquire);
            if e != seen {
                return e;
            }
            std::hint::spin_loop();
        }
        if start.elapsed() > SPIN_TIME {
            break;
        }
    }
    let parked = &s.parked[m - 1];
    parked.store(true, Ordering::SeqCst);
    loop {
        // After `parked` is set: either this sees the new epoch, or `run` sees `parked` and
        // unparks (a token that makes the next `park` return at once).
        let e = s.epoch.load(Ordering::SeqCst);
        if e != seen {
            parked.store(false, Ordering::SeqCst);
            return e;
        }
        thread::park();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Shares cover 0..len in order, in whole grains, balanced to one grain.
    #[test]
    fn shares_tile_the_range_in_whole_grains() {
        for (len, grain, members) in [
            (10, 1, 3),
            (40_000, 4096, 2),
            (7, 4, 2),
            (0, 4, 2),
            (3, 4, 2),
        ] {
            let b: Vec<_> = (0..=members)
                .map(|m| share(len, grain, m, members).start)
                .collect();
            assert_eq!(b[0], 0);
            assert_eq!(b[members], len);
            for w in b.windows(2) {
                assert!(w[0] <= w[1]);
                assert!(w[0] % grain == 0);
            }
        }
        assert_eq!(share(40_000, 4096, 0, 2), 0..20_480);
        assert_eq!(share(40_000, 4096, 1, 2), 20_480..40_000);
    }

    /// Every part runs once, in every loop, also after the workers parked.
    #[test]
    fn every_part_runs_once() {
        let team = Team::new(3);
        let mut data = vec![0u64; 1000];
        for round in 0..50u64 {
            if round == 25 {
                thread::sleep(SPIN_TIME * 5);
            }
            let bounds = team.bounds(data.len(), 8);
            team.run_parts(split(&mut data, &bounds), |_, part| {
                for x in part {
                    *x += 1;
                }
            });
        }
        assert!(data.iter().all(|&x| x == 50));
    }

    /// A panic in a part reaches the caller, and the team still works after it.
    #[test]
    fn a_panicking_share_panics_the_caller() {
        let team = Team::new(2);
        let r = catch_unwind(AssertUnwindSafe(|| {
            team.run_parts(vec![0, 1], |i, _| assert!(i != 1, "part 1 fails"));
        }));
        assert!(r.is_err());
        let count = AtomicUsize::new(0);
        team.run_parts(vec![(); 5], |_, _| {
            count.fetch_add(1, Ordering::Relaxed);
        });
        assert_eq!(count.load(Ordering::Relaxed), 5);
    }
}
