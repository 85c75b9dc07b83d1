// Latency benchmark (not a test): ≥ 200 V-slider moves in headless
// chromium, measuring for each
//   work  = input event dispatched → every effect and all drawing done
//           (the first macrotask after the event: Leptos runs effects in
//           microtasks, so they are all done by then);
//   frame = input event dispatched → the next frame painted
//           (requestAnimationFrame, then one more macrotask).
// Prints median and p95 of both. Targets (issue 3): work p95 ≤ 8 ms,
// frame p95 ≤ 33 ms. Run: node tests/e2e/latency.mjs (after a build).
import { serve, launch, Designer } from './harness.mjs';

const MOVES = Number(process.env.MOVES ?? 240);
// Moves before measuring: the wasm is first run by the baseline compiler
// and tiered up while the user starts dragging; report the steady state.
const WARMUP = Number(process.env.WARMUP ?? 20);

function stats(xs) {
  const s = [...xs].sort((a, b) => a - b);
  const q = (p) => s[Math.min(s.length - 1, Math.ceil(p * s.length) - 1)];
  return { median: q(0.5), p95: q(0.95), max: s[s.length - 1] };
}

const server = await serve();
const browser = await launch();
let failed = false;
try {
  const app = new Designer(await browser.context.newPage());
  await app.open(server.url);
  // The curve and energy plot sizes the benchmark runs with.
  const sizes = await app.page.evaluate(() => ({
    curve: document.querySelector('[data-testid="sweep-time"]').textContent,
  }));
  const samples = await app.page.evaluate(async ([moves, warmup]) => {
    const el = document.querySelector('[data-testid="slider-V"]');
    const macrotask = () =>
      new Promise((ok) => {
        const ch = new MessageChannel();
        ch.port1.onmessage = () => ok();
        ch.port2.postMessage(0);
      });
    const frame = () => new Promise((ok) => requestAnimationFrame(() => ok()));
    const out = [];
    for (let i = -warmup; i < moves; i++) {
      // Sweep 2 → 19 kV and back in 0.07 kV steps: θ from 7° to 1400°.
      const k = (i + 486) % 486;
      const v = k < 243 ? 2 + 0.07 * k : 2 + 0.07 * (485 - k);
      // Start after a frame has been painted, as a user's input arrives.
      await frame();
      await macrotask();
      const t0 = performance.now();
      el.value = v.toFixed(2);
      el.dispatchEvent(new Event('input', { bubbles: true }));
      await macrotask();
      const t1 = performance.now();
      await frame();
      await macrotask();
      const t2 = performance.now();
      if (i >= 0) out.push({ work: t1 - t0, frame: t2 - t0 });
    }
    return out;
  }, [MOVES, WARMUP]);
  const work = stats(samples.map((s) => s.work));
  const frame = stats(samples.map((s) => s.frame));
  const f = (x) => x.toFixed(2);
  console.log(`moves: ${samples.length} (after ${WARMUP} warm-up moves); θ–V curve: ${sizes.curve}; energy plot: 401 θ points`);
  console.log(`work per input   (ms): median ${f(work.median)}  p95 ${f(work.p95)}  max ${f(work.max)}  target p95 ≤ 8`);
  console.log(`input → frame    (ms): median ${f(frame.median)}  p95 ${f(frame.p95)}  max ${f(frame.max)}  target p95 ≤ 33`);
  if (app.errors.length) {
    console.error(app.errors.join('\n'));
    failed = true;
  }
  if (work.p95 > 8 || frame.p95 > 33) {
    console.log('targets missed');
    failed = true;
  }
} finally {
  await browser.close();
  await server.close();
}
process.exit(failed ? 1 : 0);
