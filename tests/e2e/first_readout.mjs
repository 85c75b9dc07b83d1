// First-readout benchmark (not a test): navigation start → the θ readout
// (`theta-deg`) shows a number, over cold loads (a fresh browser profile
// each time: no HTTP cache, no wasm code cache). dist/ is served from
// loopback by harness.mjs, so network time is ~0; this is parse, compile,
// instantiate, the first solve and the first render.
// Prints median and p95, and for the median load where the time went.
// Target: ≤ 300 ms. Run: node tests/e2e/first_readout.mjs
// (after a build; DIST_DIR=… to measure another build). LOADS=10 by default.
// DISTS=dist-a,dist-b compares builds in one run (loads alternate between
// them); the target applies to the first.
import { loadavg } from 'node:os';
import { basename, resolve } from 'node:path';
import { serve, launch, Designer, DIST } from './harness.mjs';

const LOADS = Number(process.env.LOADS ?? 10);
const TARGET = 300;

// Runs before any page script: timestamps (ms after navigation start, i.e.
// performance.now()) of the θ readout first holding a digit, and of the
// first frame painted after that.
const PROBE = () => {
  window.__firstReadout = null;
  window.__firstReadoutFrame = null;
  const check = () => {
    if (window.__firstReadout !== null) return;
    const el = document.querySelector('[data-testid="theta-deg"]');
    if (el && /\d/.test(el.textContent ?? '')) {
      window.__firstReadout = performance.now();
      requestAnimationFrame(() => setTimeout(() => (window.__firstReadoutFrame = performance.now()), 0));
      obs.disconnect();
    }
  };
  const obs = new MutationObserver(check);
  obs.observe(document, { childList: true, subtree: true, characterData: true });
  window.__longTasks = [];
  try {
    new PerformanceObserver((l) => {
      for (const e of l.getEntries()) window.__longTasks.push(Math.round(e.duration));
    }).observe({ type: 'longtask', buffered: true });
  } catch {}
};

function stats(xs) {
  const s = [...xs].sort((a, b) => a - b);
  const q = (p) => s[Math.min(s.length - 1, Math.ceil(p * s.length) - 1)];
  return { median: q(0.5), p95: q(0.95), min: s[0], max: s[s.length - 1] };
}

const DISTS = (process.env.DISTS ?? DIST).split(',').map((d) => resolve(d));
const servers = [];
for (const d of DISTS) servers.push({ label: basename(d), server: await serve(d), runs: [] });
const load0 = loadavg()[0];
let failed = false;
try {
  for (let i = 0; i < LOADS * servers.length; i++) {
    const s = servers[i % servers.length];
    const server = s.server;
    const runs = s.runs;
    const browser = await launch();
    try {
      const page = await browser.context.newPage();
      await page.addInitScript(PROBE);
      const app = new Designer(page);
      await app.open(server.url);
      await page.waitForFunction(() => window.__firstReadoutFrame !== null);
      const r = await page.evaluate(() => {
        const nav = performance.getEntriesByType('navigation')[0];
        const res = performance.getEntriesByType('resource');
        const wasm = res.find((e) => e.name.endsWith('.wasm'));
        const js = res.find((e) => e.name.endsWith('.js'));
        return {
          readout: window.__firstReadout,
          frame: window.__firstReadoutFrame,
          html: nav.responseEnd,
          js: js?.responseEnd ?? NaN,
          wasm: wasm?.responseEnd ?? NaN,
          wasmBytes: wasm?.encodedBodySize ?? NaN,
          longTasks: window.__longTasks,
        };
      });
      runs.push(r);
      if (app.errors.length) {
        console.error(app.errors.join('\n'));
        failed = true;
      }
    } finally {
      await browser.close();
    }
  }
} finally {
  for (const s of servers) await s.server.close();
}
const f = (x) => x.toFixed(0);
console.log(`cold loads: ${LOADS} per build; load average ${load0.toFixed(2)} → ${loadavg()[0].toFixed(2)} (2 cores)`);
for (const s of servers) {
  const runs = s.runs;
  const readout = stats(runs.map((r) => r.readout));
  const frame = stats(runs.map((r) => r.frame));
  const med = [...runs].sort((a, b) => a.readout - b.readout)[Math.floor((runs.length - 1) / 2)];
  if (servers.length > 1) console.log(`[${s.label}] wasm ${med.wasmBytes} bytes as served`);
  console.log(`navigation → θ readout      (ms): median ${f(readout.median)}  p95 ${f(readout.p95)}  min ${f(readout.min)}  max ${f(readout.max)}  target ≤ ${TARGET}`);
  console.log(`navigation → its frame      (ms): median ${f(frame.median)}  p95 ${f(frame.p95)}`);
  console.log(`median load: html ${f(med.html)}, js ${f(med.js)}, wasm fetched ${f(med.wasm)} ms; then ${f(med.readout - med.wasm)} ms compile + instantiate + first solve + render; long tasks ${JSON.stringify(med.longTasks)} ms`);
  if (readout.p95 > TARGET && s === servers[0]) {
    console.log('target missed');
    failed = true;
  }
}
process.exit(failed ? 1 : 0);
