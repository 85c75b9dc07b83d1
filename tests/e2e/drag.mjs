// Shared by map.test.mjs and fit_ab.test.mjs: drag the V slider while
// something computes in slices, and measure each input.

/** Page init script: records every long task (> 50 ms) in window.__longTasks. */
export const LONGTASKS = () => {
  window.__longTasks = [];
  try {
    new PerformanceObserver((l) => {
      for (const e of l.getEntries()) window.__longTasks.push({ start: e.startTime, duration: e.duration });
    }).observe({ type: 'longtask', buffered: true });
  } catch {}
};

/** Drags V over 30 % of its range and back in `moves` inputs. Per input:
 *  work (input dispatched → the next macrotask: every effect done), frame
 *  (→ the next frame painted), and `during`: whether the element
 *  `testid` had data-state="running" just before the input. Returns
 *  { out, long } with the long tasks (ms) seen during the drag. */
export async function dragV(page, moves, testid = null) {
  return page.evaluate(async ({ moves, testid }) => {
    const el = document.querySelector('[data-testid="slider-V"]');
    const watched = testid && document.querySelector(`[data-testid="${testid}"]`);
    const macrotask = () => new Promise((ok) => {
      const ch = new MessageChannel();
      ch.port1.onmessage = () => ok();
      ch.port2.postMessage(0);
    });
    const frame = () => new Promise((ok) => requestAnimationFrame(() => ok()));
    const lo = Number(el.min), hi = Number(el.max), start = el.value;
    const tStart = performance.now();
    const out = [];
    for (let i = 0; i < moves; i++) {
      const u = i < moves / 2 ? i / (moves / 2) : (moves - i) / (moves / 2);
      await frame();
      await macrotask();
      const during = watched ? watched.dataset.state === 'running' : null;
      const t0 = performance.now();
      el.value = String(lo + (hi - lo) * 0.3 * u);
      el.dispatchEvent(new Event('input', { bubbles: true }));
      await macrotask();
      const t1 = performance.now();
      await frame();
      await macrotask();
      out.push({ work: t1 - t0, frame: performance.now() - t0, during });
    }
    el.value = start;
    el.dispatchEvent(new Event('input', { bubbles: true }));
    const long = window.__longTasks.filter((t) => t.start >= tStart).map((t) => Math.round(t.duration));
    return { out, long };
  }, { moves, testid });
}

/** Median, p95 and max of a list of numbers. */
export const stats = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  const q = (p) => s[Math.min(s.length - 1, Math.ceil(p * s.length) - 1)];
  return { median: q(0.5), p95: q(0.95), max: s[s.length - 1] };
};

export const fmt = (s) => `median ${s.median.toFixed(2)}, p95 ${s.p95.toFixed(2)}, max ${s.max.toFixed(2)} ms`;

/** The bound on a slice (data-longest-chunk, data-chunk-p95), ms: one
 *  slice (CHUNK_MS = 4 ms of steps, checked after each step) plus one
 *  bounded step (~0.1 ms of work: a block of 32 solves, one objective
 *  evaluation, one continuation step or seed candidate), with room for the
 *  renderer being descheduled once by another process on a 2-core VM
 *  (a few ms): 12 ms. */
export const CHUNK_BOUND_MS = 12;

/** Whether the machine is within its cores (1-minute load average ≤ 2.5
 *  on 2 cores). Past that every task is stretched by other processes'
 *  time slices (a 0.1 ms step was measured at 12–22 ms with the load at
 *  4.4), so the longest slice and long tasks are logged, not asserted;
 *  the 95th percentile of the slices is asserted either way. */
export const quiet = (load) => load <= 2.5;

/** The bound on a slice's 95th percentile at load average `load`:
 *  CHUNK_BOUND_MS on a quiet machine; past that, each slice's wall time
 *  stretches as the run queue outgrows the cores, so the bound stretches
 *  by load / 2.5 (a map's p95 was 14.5 ms at load 6.3, 10.5 ms at 2). */
export const sliceBound = (load) => CHUNK_BOUND_MS * Math.max(1, load / 2.5);
