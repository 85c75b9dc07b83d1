//! An ordered parallel map over a stream, in bounded memory, with std
//! threads only: what `dea sweep --jobs` and `dea batch` run on.
//!
//! Item k goes to worker k mod J; each worker hands its results back
//! through its own one-slot channel, and the sink takes them from workers
//! 0, 1, …, J−1, 0, 1, … in turn, so results arrive in input order without
//! a reorder buffer. At most about 3 items per worker are alive at once
//! (one queued, one being worked on, one done and waiting), whatever the
//! length of the stream. When the sink fails (a closed pipe), it drops its
//! channels; the workers' next send fails and they stop, and so does the
//! feeder.

use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::thread;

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
    thread::scope(|scope| {
        let mut to_workers: Vec<SyncSender<(usize, I)>> = Vec::with_capacity(jobs);
        let mut from_workers: Vec<Receiver<O>> = Vec::with_capacity(jobs);
        let work = &work;
        for _ in 0..jobs {
            let (tx_in, rx_in) = sync_channel::<(usize, I)>(1);
            let (tx_out, rx_out) = sync_channel::<O>(1);
            to_workers.push(tx_in);
            from_workers.push(rx_out);
            scope.spawn(move || {
                for (k, item) in rx_in {
                    if tx_out.send(work(k, item)).is_err() {
                        return;
                    }
                }
            });
        }
        // The feeder owns the iterator (it may block reading input).
        scope.spawn(move || {
            for (k, item) in items.enumerate() {
                if to_workers[k % jobs].send((k, item)).is_err() {
                    return;
                }
            }
            // Dropping `to_workers` ends each worker's loop.
        });
        // A closed channel at k means there is no item k: the stream is
        // done. Returning (either way) drops `from_workers`: workers
        // blocked in send wake with an error and stop, then the feeder's
        // sends fail.
        for k in 0.. {
            let Ok(out) = from_workers[k % jobs].recv() else {
                break;
            };
            sink(out)?;
        }
        Ok(())
    })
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
        // 10 taken + at most 3 per worker in flight + one in the feeder.
        assert!(read.load(std::sync::atomic::Ordering::Relaxed) <= 10 + 3 * 2 + 1);
    }
}
