//! An ordered parallel map over a stream, in bounded memory, with std
//! threads only: what `dea sweep --jobs` and `dea batch` run on.
//!
//! Each worker takes the next item as soon as it is free (so a worker
//! that is slow, or descheduled by another process, holds up only its own
//! item, not every item dealt to it), and the sink puts the results back
//! in input order. A worker may take item k only while k is within
//! [`WINDOW_PER_JOB`]·J items of the next one the sink needs, so at most
//! that many results wait, whatever the length of the stream. When the
//! sink fails (a closed pipe), the workers are told to stop and take no
//! more items, so no more input is read.

use std::collections::BTreeMap;
use std::sync::mpsc::channel;
use std::sync::{Condvar, Mutex, PoisonError};
use std::thread;

/// Items per worker that may be taken ahead of the sink: one being worked
/// on, one done and waiting to be written. (3 put `dea sweep --jobs 2` at
/// 12–16 MB peak RSS at a million steps, against a 16 MB budget; 2 gives
/// 14 MB, 6 runs each.)
pub const WINDOW_PER_JOB: usize = 2;

/// The items and how many were taken (the workers' side).
struct Feed<It> {
    items: It,
    taken: usize,
    /// The items ran out.
    done: bool,
}

/// The next index the sink needs, and whether to stop (the sink's side:
/// a lock apart from the items', so that the sink never waits for a
/// worker that is blocked reading input, e.g. from an interactive
/// producer waiting for the previous answer).
struct Progress {
    next: usize,
    stop: bool,
}

/// Maps `work` over `items` on `jobs` threads (1 = on this thread, no
/// threads started) and passes the results to `sink` in input order.
/// Returns the sink's first error, after which no more items are read.
///
/// `work` gets the item's index (0-based) and the item.
pub fn ordered_map<I, O, E>(
    items: impl Iterator<Item = I> + Send,
    jobs: usize,
    work: impl Fn(usize, I) -> O + Sync,
    mut sink: impl FnMut(O) -> Result<(), E>,
) -> Result<(), E>
where
    I: Send,
    O: Send,
{
    if jobs <= 1 {
        for (k, item) in items.enumerate() {
            sink(work(k, item))?;
        }
        return Ok(());
    }
    let window = WINDOW_PER_JOB * jobs;
    let feed = Mutex::new(Feed {
        items,
        taken: 0,
        done: false,
    });
    let progress = Mutex::new(Progress {
        next: 0,
        stop: false,
    });
    let turn = Condvar::new();
    // A poisoned lock (a thread panicked holding it) still holds valid
    // counters; the panic itself reaches the caller when the scope ends.
    let progressed = || progress.lock().unwrap_or_else(PoisonError::into_inner);
    let (tx, rx) = channel::<(usize, O)>();
    thread::scope(|scope| {
        // However the sink's side ends (done, failed, panicking), the
        // workers are told to stop, so the scope can join them.
        let _stop = StopOnDrop {
            progress: &progress,
            turn: &turn,
            only_if_panicking: false,
        };
        for _ in 0..jobs {
            let tx = tx.clone();
            let (work, feed, turn, progressed) = (&work, &feed, &turn, &progressed);
            let progress = &progress;
            scope.spawn(move || {
                // A worker that panics stops the others too: its item
                // never comes, so the sink waits until all have left
                // (then the scope re-raises the panic) instead of for ever.
                let _stop = StopOnDrop {
                    progress,
                    turn,
                    only_if_panicking: true,
                };
                loop {
                    let (k, item) = {
                        let mut f = feed.lock().unwrap_or_else(PoisonError::into_inner);
                        if f.done {
                            return;
                        }
                        let k = f.taken;
                        // Item k may be taken once it is within the window.
                        let mut p = progressed();
                        while !p.stop && k >= p.next + window {
                            p = turn.wait(p).unwrap_or_else(PoisonError::into_inner);
                        }
                        if p.stop {
                            return;
                        }
                        drop(p);
                        match f.items.next() {
                            Some(item) => {
                                f.taken += 1;
                                (k, item)
                            }
                            None => {
                                f.done = true;
                                return;
                            }
                        }
                    };
                    if tx.send((k, work(k, item))).is_err() {
                        return;
                    }
                }
            });
        }
        // The workers hold the only senders: recv fails once all are done.
        drop(tx);
        let mut waiting: BTreeMap<usize, O> = BTreeMap::new();
        let mut next = 0;
        loop {
            let Some(out) = waiting.remove(&next) else {
                match rx.recv() {
                    Ok((k, out)) => {
                        waiting.insert(k, out);
                        continue;
                    }
                    Err(_) => break Ok(()),
                }
            };
            if let Err(e) = sink(out) {
                break Err(e);
            }
            next += 1;
            progressed().next = next;
            turn.notify_all();
        }
    })
}

/// Sets [`Progress::stop`] and wakes the waiting workers when dropped
/// (with `only_if_panicking`: only when dropped by a panic).
struct StopOnDrop<'a> {
    progress: &'a Mutex<Progress>,
    turn: &'a Condvar,
    only_if_panicking: bool,
}

impl Drop for StopOnDrop<'_> {
    fn drop(&mut self) {
        if self.only_if_panicking && !thread::panicking() {
            return;
        }
        self.progress
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .stop = true;
        self.turn.notify_all();
    }
}

/// Buffers handed back for reuse: the sink of [`ordered_map`] gives each
/// result's buffer back once written, and the next item's work takes it,
/// so a long stream reuses a handful of buffers instead of allocating
/// (and the kernel zeroing) fresh ones per item. At most [`Pool::KEEP`]
/// are kept; a poisoned lock just means no reuse.
pub struct Pool<T> {
    free: std::sync::Mutex<Vec<T>>,
}

impl<T> Default for Pool<T> {
    fn default() -> Self {
        Pool {
            free: std::sync::Mutex::new(Vec::new()),
        }
    }
}

impl<T> Pool<T> {
    /// Most buffers kept: more than [`ordered_map`] has in flight (about
    /// 3 per worker) for any sensible job count.
    pub const KEEP: usize = 64;

    /// A buffer given back earlier, if any.
    pub fn take(&self) -> Option<T> {
        self.free.lock().ok().and_then(|mut f| f.pop())
    }

    /// Gives `t` back for reuse.
    pub fn give(&self, t: T) {
        if let Ok(mut f) = self.free.lock() {
            if f.len() < Self::KEEP {
                f.push(t);
            }
        }
    }
}

/// The number of threads to use by default: the cores this process may
/// run on (1 if unknown).
pub fn available_jobs() -> usize {
    thread::available_parallelism().map_or(1, |n| n.get())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_back_in_input_order_for_any_job_count() {
        for jobs in [1, 2, 3, 8] {
            let mut got = Vec::new();
            let r: Result<(), ()> = ordered_map(
                0..1000u64,
                jobs,
                |k, x| {
                    // Uneven work so that workers finish out of order.
                    if x % 7 == 0 {
                        thread::sleep(std::time::Duration::from_micros(50));
                    }
                    (k, x * x)
                },
                |o| {
                    got.push(o);
                    Ok(())
                },
            );
            assert!(r.is_ok());
            let want: Vec<_> = (0..1000u64).map(|x| (x as usize, x * x)).collect();
            assert_eq!(got, want, "jobs = {jobs}");
        }
    }

    /// A producer that sends the next item only once it has the answer to
    /// the last (an interactive `dea batch` user) gets each answer: the
    /// sink never waits for a worker blocked reading the input. (If it
    /// did, the next item would never come; the 5 s timeout then ends the
    /// stream after the first item and the test fails instead of hanging.)
    #[test]
    fn a_producer_waiting_for_each_answer_gets_it() {
        let (ask, asked) = std::sync::mpsc::channel::<u64>();
        ask.send(0).unwrap();
        let asked = Mutex::new(asked);
        let items = std::iter::from_fn(|| {
            let rx = asked.lock().unwrap();
            rx.recv_timeout(std::time::Duration::from_secs(5)).ok()
        })
        .take(5);
        let mut got = Vec::new();
        let r: Result<(), ()> = ordered_map(
            items,
            2,
            |_, x| x * 10,
            |x| {
                got.push(x);
                let _ = ask.send(x / 10 + 1);
                Ok(())
            },
        );
        assert!(r.is_ok());
        assert_eq!(got, [0, 10, 20, 30, 40]);
    }

    /// A panic in a worker or in the sink reaches the caller; the run
    /// does not hang waiting for the item that never came. (Run on a
    /// thread with a 20 s limit, so a hang fails the test.)
    #[test]
    fn a_panic_in_a_worker_or_the_sink_reaches_the_caller() {
        for in_sink in [false, true] {
            let (done, finished) = std::sync::mpsc::channel();
            std::thread::spawn(move || {
                let r = std::panic::catch_unwind(|| {
                    let _: Result<(), ()> = ordered_map(
                        0..1000u64,
                        2,
                        |_, x| {
                            assert!(in_sink || x != 5, "worker panics at 5");
                            x
                        },
                        |x| {
                            assert!(!in_sink || x != 5, "sink panics at 5");
                            Ok(())
                        },
                    );
                });
                let _ = done.send(r.is_err());
            });
            let panicked = finished
                .recv_timeout(std::time::Duration::from_secs(20))
                .expect("ordered_map hung after a panic");
            assert!(panicked, "in_sink = {in_sink}: the panic was lost");
        }
    }

    /// A buffer given back is the one taken next; past KEEP they are
    /// dropped.
    #[test]
    fn a_pool_hands_back_what_it_was_given() {
        let p: Pool<Vec<u8>> = Pool::default();
        assert!(p.take().is_none());
        let mut v = Vec::with_capacity(1000);
        v.push(1u8);
        let ptr = v.as_ptr();
        p.give(v);
        let w = p.take().unwrap();
        assert_eq!((w.as_ptr(), w.capacity(), &w[..]), (ptr, 1000, &[1u8][..]));
        assert!(p.take().is_none());
        for _ in 0..Pool::<Vec<u8>>::KEEP + 5 {
            p.give(Vec::new());
        }
        let mut n = 0;
        while p.take().is_some() {
            n += 1;
        }
        assert_eq!(n, Pool::<Vec<u8>>::KEEP);
    }

    /// A failing sink stops the run: the error comes back and the feeder
    /// stops reading well before the end of an endless stream.
    #[test]
    fn a_failing_sink_stops_an_endless_stream() {
        let read = std::sync::atomic::AtomicUsize::new(0);
        let items = (0..).inspect(|_| {
            read.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        });
        let mut n = 0;
        let r = ordered_map(
            items,
            2,
            |_, x: u64| x,
            |_| {
                n += 1;
                if n == 10 {
                    Err("closed")
                } else {
                    Ok(())
                }
            },
        );
        assert_eq!(r, Err("closed"));
        // 10 written + at most the window ahead of the sink.
        assert!(read.load(std::sync::atomic::Ordering::Relaxed) <= 10 + WINDOW_PER_JOB * 2);
    }
}
