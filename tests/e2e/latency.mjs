// Latency benchmark (not a test). For each control family — the V slider
// (drive), a geometry slider (h_a0, reruns the θ–V sweep) and a material
// slider (c1 by default) — a fresh browser (cold profile: no wasm code
// cache) opens the page and the slider is dragged across its whole range
// and back, with NO warm-up: the first move is measured like the rest,
// while the wasm is still running baseline code. Moves alternate between
// two measurements, so each covers the whole range from the first move:
//   work  (even moves) = input event dispatched in a task of its own →
//           every effect and all drawing done (the first macrotask after
//           the event: Leptos runs effects in microtasks, so they are all
//           done by then);
//   frame (odd moves)  = input event dispatched at the start of a frame →
//           that frame painted (the first macrotask after the frame's
//           rendering). Chromium delivers a drag's pointer moves, and with
//           them the slider's input events, aligned to frames, just before
//           requestAnimationFrame callbacks; this dispatches the event in
//           one. Frame ≤ 16.7 ms means the input was shown in the frame it
//           arrived in: no missed 60 Hz frame. (Dispatching right after a
//           painted frame and waiting for the next, as this script did
//           before, measures ~16.9 ms for a page that does nothing at all:
//           the wait for vsync, not the page.)
// Prints median, p95 and max of both per control, and every long task
// (> 50 ms, PerformanceObserver 'longtask') seen while dragging.
// Also from a Chromium trace: the main thread's CPU time (thread time,
// which other processes on a loaded machine do not inflate as they do
// wall time) for the same two spans: *work cpu* is the task that
// dispatches the input and runs every effect, *frame cpu* every main-thread
// task from the frame's start until it is painted (style, layout, paint
// included).
// Targets: V work p95 ≤ 4 ms, frame p95 ≤ 16.7 ms; geometry
// work p95 ≤ 12 ms; no long task on any control. (A log slider is moved
// over its position, log10 of the value.)
// Run: node tests/e2e/latency.mjs (after a build). Env: MOVES (per
// control, default 240: 120 of each kind), CONTROLS (default "V,h_a0,c1"),
// WARMUP (default 0), DIST_DIR (another build), QUERY (appended to the
// page's URL, e.g. "?scene=gripper"), VIEWPORT (default "1280x900"). To
// compare builds on a loaded machine in one run: DISTS=dist-a,dist-b
// (paths) and ROUNDS=n: every control is measured n times on each build,
// alternating the order each round, and a row is printed per build and
// round. Exits 1 when a target is missed (by the first build in DISTS).
import { loadavg } from 'node:os';
import { basename, resolve } from 'node:path';
import { serve, launch, Designer, DIST } from './harness.mjs';
import { LONGTASKS, stats } from './drag.mjs';

const MOVES = Number(process.env.MOVES ?? 240);
const WARMUP = Number(process.env.WARMUP ?? 0);
const CONTROLS = (process.env.CONTROLS ?? 'V,h_a0,c1').split(',');
const DISTS = (process.env.DISTS ?? DIST).split(',').map((d) => resolve(d));
const ROUNDS = Number(process.env.ROUNDS ?? 1);
const QUERY = process.env.QUERY ?? '';
const [VW, VH] = (process.env.VIEWPORT ?? '1280x900').split('x').map(Number);
// COUNT_CALLS=1: also count calls into the canvas 2D API per move (its
// methods and style setters, wrapped before the page loads; the wrapping
// itself costs time, so use it in a run of its own).
const COUNT_CALLS = process.env.COUNT_CALLS === '1';
const CANVAS_COUNTER = () => {
  window.__canvasCalls = 0;
  const P = CanvasRenderingContext2D.prototype;
  for (const k of Object.getOwnPropertyNames(P)) {
    const d = Object.getOwnPropertyDescriptor(P, k);
    if (typeof d.value === 'function' && k !== 'constructor') {
      const f = d.value;
      P[k] = function (...a) { window.__canvasCalls++; return f.apply(this, a); };
    } else if (d.set) {
      const set = d.set;
      Object.defineProperty(P, k, { ...d, set(v) { window.__canvasCalls++; set.call(this, v); } });
    }
  }
  const W = HTMLCanvasElement.prototype;
  for (const k of ['width', 'height']) {
    const d = Object.getOwnPropertyDescriptor(W, k);
    Object.defineProperty(W, k, { ...d, get() { window.__canvasCalls++; return d.get.call(this); }, set(v) { window.__canvasCalls++; d.set.call(this, v); } });
  }
  window.Path2D = new Proxy(window.Path2D, { construct(t, a) { window.__canvasCalls++; return new t(...a); } });
};
// Work p95 target per control family (ms); frame target is V's only
// (a geometry or material move reruns the sweep). There is no work
// target for material sliders; no long task anywhere.
const TARGETS = { drive: { work: 4, frame: 16.7 }, geometry: { work: 12 }, material: {} };
const FAMILY = { V: 'drive', l_opp: 'geometry', h_p0: 'geometry', h_c0: 'geometry', h_a0: 'geometry', w_c0: 'geometry', w_m0: 'geometry' };

// Per move: thread time (ms) of the task holding mark lat-s<i> (a work
// move), or of every main-thread task from the one holding lat-s<i> to
// mark lat-f<i> (a frame move).
function cpuTimes(events, moves) {
  const marks = new Map();
  let main = null;
  for (const e of events) {
    if (typeof e.name === 'string' && e.name.startsWith('lat-') && e.cat?.includes('blink.user_timing')) {
      marks.set(e.name, e.ts);
      main = { pid: e.pid, tid: e.tid };
    }
  }
  if (!main) return { cpu: null };
  const tasks = events
    .filter((e) => e.ph === 'X' && e.pid === main.pid && e.tid === main.tid && e.cat?.includes('toplevel') && e.tdur !== undefined)
    .sort((a, b) => a.ts - b.ts);
  const work = [];
  const frame = [];
  for (let i = 0; i < moves; i++) {
    const s = marks.get(`lat-s${i}`);
    const f = marks.get(`lat-f${i}`);
    if (s === undefined || f === undefined) continue;
    const k = tasks.findIndex((t) => t.ts <= s && s <= t.ts + t.dur);
    if (k < 0) continue;
    if (i % 2 === 0) {
      work.push(tasks[k].tdur / 1000);
      continue;
    }
    let sum = 0;
    for (let j = k; j < tasks.length && tasks[j].ts <= f; j++) sum += tasks[j].tdur / 1000;
    frame.push(sum);
  }
  return work.length && frame.length ? { cpu: { work: stats(work), frame: stats(frame), n: work.length + frame.length } } : { cpu: null };
}

const servers = [];
for (const d of DISTS) servers.push({ dist: d, label: basename(d), server: await serve(d) });
const rows = [];
const load0 = loadavg()[0];
let failed = false;
const jobs = [];
for (const key of CONTROLS) {
  for (let round = 0; round < ROUNDS; round++) {
    const order = round % 2 ? [...servers].reverse() : servers;
    for (const s of order) jobs.push({ key, round, s });
  }
}
try {
  for (const { key, round, s } of jobs) {
    const server = s.server;
    const browser = await launch({ width: VW, height: VH });
    try {
      const page = await browser.context.newPage();
      await page.addInitScript(LONGTASKS);
      if (COUNT_CALLS) await page.addInitScript(CANVAS_COUNTER);
      const app = new Designer(page);
      await app.open(server.url + QUERY);
      const info = await page.evaluate(() => ({
        curve: document.querySelector('[data-testid="sweep-time"]')?.textContent ?? '',
      }));
      const cdp = await browser.context.newCDPSession(page);
      const trace = [];
      cdp.on('Tracing.dataCollected', (e) => trace.push(...e.value));
      const traced = new Promise((ok) => cdp.once('Tracing.tracingComplete', ok));
      await cdp.send('Tracing.start', { categories: 'toplevel,blink.user_timing', transferMode: 'ReportEvents' });
      const r = await page.evaluate(async ([key, moves, warmup]) => {
        const el = document.querySelector(`[data-testid="slider-${key}"]`);
        if (!el) return { missing: true };
        const lo = Number(el.min), hi = Number(el.max), start = Number(el.value);
        const macrotask = () =>
          new Promise((ok) => {
            const ch = new MessageChannel();
            ch.port1.onmessage = () => ok();
            ch.port2.postMessage(0);
          });
        const frame = () => new Promise((ok) => requestAnimationFrame(() => ok()));
        const out = [];
        const tStart = performance.now();
        // Whole slider range: min → max → min in equal steps (the browser
        // snaps to the slider's step), then back to where it started.
        const half = Math.max(1, Math.floor(moves / 2));
        for (let i = -warmup; i < moves; i++) {
          const k = ((i % moves) + moves) % moves;
          const u = k < half ? k / (half - 1 || 1) : (moves - 1 - k) / (moves - half - 1 || 1);
          const pos = lo + (hi - lo) * Math.min(1, Math.max(0, u));
          // Start after a frame has been painted.
          await frame();
          await macrotask();
          const c0 = window.__canvasCalls ?? 0;
          const move = () => {
            el.value = String(pos);
            el.dispatchEvent(new Event('input', { bubbles: true }));
          };
          if (k % 2 === 0) {
            performance.mark(`lat-s${i}`);
            const t0 = performance.now();
            move();
            await macrotask();
            const t1 = performance.now();
            performance.mark(`lat-f${i}`);
            if (i >= 0) out.push({ work: t1 - t0, calls: (window.__canvasCalls ?? 0) - c0 });
          } else {
            const t = await new Promise((ok) =>
              requestAnimationFrame(() => {
                performance.mark(`lat-s${i}`);
                const t0 = performance.now();
                move();
                const ch = new MessageChannel();
                ch.port1.onmessage = () => {
                  const t2 = performance.now();
                  performance.mark(`lat-f${i}`);
                  ok(t2 - t0);
                };
                ch.port2.postMessage(0);
              }),
            );
            if (i >= 0) out.push({ frame: t });
          }
        }
        el.value = String(start);
        el.dispatchEvent(new Event('input', { bubbles: true }));
        const long = window.__longTasks.filter((t) => t.start >= tStart).map((t) => Math.round(t.duration));
        const loadLong = window.__longTasks.filter((t) => t.start < tStart).map((t) => Math.round(t.duration));
        return { out, long, loadLong, lo, hi, scale: el.dataset.scale };
      }, [key, MOVES, WARMUP]);
      await cdp.send('Tracing.end');
      await traced;
      if (!r.missing) Object.assign(r, cpuTimes(trace, MOVES));
      if (r.missing) {
        console.log(`${key}: no slider-${key} on the default page; skipped`);
        continue;
      }
      if (app.errors.length) {
        console.error(app.errors.join('\n'));
        failed = true;
      }
      rows.push({ key, build: s.label, first: s === servers[0], round, family: FAMILY[key] ?? 'material', info, ...r, work: stats(r.out.filter((s) => s.work !== undefined).map((s) => s.work)), frame: stats(r.out.filter((s) => s.frame !== undefined).map((s) => s.frame)) });
    } finally {
      await browser.close();
    }
  }
} finally {
  for (const s of servers) await s.server.close();
}
const f = (x) => x.toFixed(2);
console.log(`moves per control: ${MOVES} (warm-up ${WARMUP}), a fresh browser per control; load average ${load0.toFixed(2)} → ${loadavg()[0].toFixed(2)} (2 cores)`);
const bi = (r) => servers.findIndex((s) => s.label === r.build);
rows.sort((a, b) => CONTROLS.indexOf(a.key) - CONTROLS.indexOf(b.key) || bi(a) - bi(b) || a.round - b.round);
console.log(`builds: ${servers.map((s) => s.label).join(', ')}${QUERY ? `; page ${QUERY}` : ''}; viewport ${VW}×${VH}`);
console.log('control (family, range)              | work median | work p95 | work max | frame median | frame p95 | frame max | long tasks > 50 ms');
for (const r of rows) {
  const g = (x) => String(Number(x.toPrecision(3)));
  const tag = servers.length > 1 ? ` [${r.build}]` : '';
  const name = `${r.key} (${r.family}, ${r.scale} ${g(r.lo)}–${g(r.hi)})${tag}`.padEnd(36);
  const lt = r.long.length ? r.long.join(', ') + ' ms' : 'none';
  console.log(`${name} | ${f(r.work.median).padStart(11)} | ${f(r.work.p95).padStart(8)} | ${f(r.work.max).padStart(8)} | ${f(r.frame.median).padStart(12)} | ${f(r.frame.p95).padStart(9)} | ${f(r.frame.max).padStart(9)} | ${lt}`);
  const t = TARGETS[r.family];
  const miss = [];
  if (t.work !== undefined && r.work.p95 > t.work) miss.push(`work p95 > ${t.work}`);
  if (t.frame !== undefined && r.frame.p95 > t.frame) miss.push(`frame p95 > ${t.frame}`);
  if (r.long.length) miss.push('long task');
  if (miss.length) {
    console.log(`  ${r.key}: target missed (${miss.join(', ')})`);
    if (r.first) failed = true;
  }
  if (COUNT_CALLS) {
    const c = stats(r.out.filter((m) => m.calls !== undefined).map((m) => m.calls));
    console.log(`  canvas API calls per move: median ${c.median}, p95 ${c.p95}, max ${c.max}`);
  }
  if (r.cpu) console.log(`  main-thread cpu (${r.cpu.n} moves): work median ${f(r.cpu.work.median)}, p95 ${f(r.cpu.work.p95)}, max ${f(r.cpu.work.max)}; frame median ${f(r.cpu.frame.median)}, p95 ${f(r.cpu.frame.p95)}, max ${f(r.cpu.frame.max)} ms`);
  if (r.loadLong.length) console.log(`  (during page load: long tasks ${r.loadLong.join(', ')} ms)`);
}
if (rows[0]?.info.curve) console.log(`θ–V sweep on load: ${rows[0].info.curve}`);
process.exit(failed ? 1 : 0);
