// Browser tests of the "Accuracy vs time" panel: opening it
// draws the chart, clicking a point selects that method and tolerance,
// closing it stops the work, and input stays fast while it measures.
// Run from the repo root with tests/e2e/run.sh (builds dist/ first).
import { test, before, after, beforeEach, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { pageSuite } from './harness.mjs';

const open = pageSuite({ before, after, afterEach, assert });
let app;

beforeEach(async () => {
  app = await open();
});

const panel = () => app.byId('accuracy-details');
const attr = async (id, name) => app.byId(id).getAttribute(name);
const counter = async () => Number(await attr('accuracy-details', 'data-measurements'));

async function openPanel() {
  await panel().locator('summary').click();
  await app.page.waitForFunction(
    () => document.querySelector('[data-testid="chart-accuracy"]')?.dataset.points === '35',
    null,
    { timeout: 20000 },
  );
  await app.settle();
}

/** Fraction of the canvas's pixels that are not white. */
const inked = (id) => app.inked(id);

test('closed: nothing is measured; opening draws the chart with 35 points and the reference', async () => {
  assert.equal(await panel().evaluate((d) => d.open), false, 'closed by default');
  await new Promise((ok) => setTimeout(ok, 400));
  assert.equal(await counter(), 0, 'no measurement while closed');
  assert.match(await app.text('solve-time'), /open/);

  await openPanel();
  assert.equal(await attr('chart-accuracy', 'data-points'), '35', '5 methods × 7 tolerances');
  const ink = await inked('chart-accuracy');
  assert.ok(ink > 0.02, `the canvas is drawn (${(100 * ink).toFixed(1)} % inked)`);
  assert.equal(await attr('chart-accuracy', 'data-current'), 'newton,1e-12', 'the default setting is marked');
  const hits = JSON.parse(await attr('chart-accuracy', 'data-hits'));
  assert.equal(hits.length, 35);
  assert.deepEqual(new Set(hits.map((h) => h.method)), new Set(['newton', 'brent', 'secant', 'bisection', 'golden']));
  assert.match(await app.text('accuracy-reference'), /^Reference θ = 41\.33\d*° \(double-double/);
  // The reference's own cost is shown once timed.
  await app.page.waitForFunction(
    () => /µs per solve/.test(document.querySelector('[data-testid="accuracy-reference"]').textContent),
    null,
    { timeout: 20000 },
  );
  // Resolutions: every candidate gets an error and a time.
  await app.page.waitForFunction(
    () => document.querySelector('[data-testid="accuracy-details"]').dataset.state === 'done',
    null,
    { timeout: 30000 },
  );
  const rows = async (id) =>
    app.byId(id).locator('tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.children].map((c) => c.textContent.trim())));
  const sweep = await rows('accuracy-sweep');
  const energy = await rows('accuracy-energy');
  assert.equal(sweep.length, 9);
  assert.equal(energy.length, 8);
  for (const r of [...sweep, ...energy]) {
    assert.match(r[1], /°$/, `error in degrees: ${r}`);
    assert.match(r[2], /\d/, `error in pixels: ${r}`);
    assert.match(r[3], /(µs|ms)$/, `time: ${r}`);
  }
  assert.match(sweep.find((r) => r[0].startsWith('301'))[0], /◀/, 'the current npts is marked');
  assert.match(await app.text('solve-time'), /µs \(median of \d+ batches\)/);
  assert.match(await app.text('theta-error'), /\d|exact/);
  console.log(`measurements to done: ${await counter()} batches; longest chunk ${await attr('accuracy-details', 'data-longest-chunk')} ms`);
  console.log('θ–V sweep (npts | error | px | time):', sweep.map((r) => r.join(' | ')).join('; '));
  console.log('energy (nth | error | px | time):', energy.map((r) => r.join(' | ')).join('; '));
});

test('clicking a point selects its method and tolerance; the control, link and plots follow', async () => {
  await openPanel();
  const thetaBefore = await attr('theta-deg', 'data-value');
  const hits = JSON.parse(await attr('chart-accuracy', 'data-hits'));
  const target = hits.find((h) => h.method === 'golden' && h.tol === '1e-6');
  assert.ok(target, 'golden at 1e-6 is drawn');
  const box = await app.byId('chart-accuracy').boundingBox();
  await app.page.mouse.click(box.x + target.x, box.y + target.y);
  await app.settle();
  assert.equal(await app.byId('method').inputValue(), 'golden');
  assert.equal(await app.text('tol-value'), '1e-6');
  await app.page.waitForFunction(() => {
    const q = new URLSearchParams(location.search);
    return q.get('method') === 'golden' && q.get('tol') === '1e-6';
  });
  assert.notEqual(await attr('theta-deg', 'data-value'), thetaBefore, 'the main readout follows the solver');
  await app.page.waitForFunction(
    () => document.querySelector('[data-testid="chart-accuracy"]').dataset.current === 'golden,1e-6',
  );
  // A click on empty plot space changes nothing.
  await app.page.mouse.click(box.x + 3, box.y + 3);
  await app.settle();
  assert.equal(await app.byId('method').inputValue(), 'golden');
  // Every method is offered by the control.
  const offered = await app.byId('method').locator('option').evaluateAll((os) => os.map((o) => o.value));
  assert.deepEqual(offered, ['newton', 'brent', 'secant', 'bisection', 'golden']);
});

test('closing the panel stops the work at once; reopening resumes it', async () => {
  await openPanel();
  // A new voltage restarts the table; close while it is measuring.
  await app.slide('V', 6);
  const closed = await app.page.evaluate(async () => {
    const d = document.querySelector('[data-testid="accuracy-details"]');
    const c0 = Number(d.dataset.measurements);
    const t0 = performance.now();
    while (Number(d.dataset.measurements) < c0 + 5 && performance.now() - t0 < 5000) {
      await new Promise((ok) => setTimeout(ok, 0));
    }
    const state = d.dataset.state;
    d.open = false;
    return { state, count: Number(d.dataset.measurements), grew: Number(d.dataset.measurements) - c0 };
  });
  assert.equal(closed.state, 'running', 'it was measuring when closed');
  assert.ok(closed.grew >= 5, `the counter rose while open (${closed.grew})`);
  await new Promise((ok) => setTimeout(ok, 800));
  await app.settle();
  assert.equal(await counter(), closed.count, 'not one batch after closing');
  assert.equal(await attr('accuracy-details', 'data-state'), 'paused');
  // Editing while closed measures nothing either.
  await app.slide('V', 7);
  await new Promise((ok) => setTimeout(ok, 300));
  assert.equal(await counter(), closed.count);
  // Reopened, it carries on.
  await panel().locator('summary').click();
  await app.page.waitForFunction((c) => Number(document.querySelector('[data-testid="accuracy-details"]').dataset.measurements) > c, closed.count);
});

test('input latency while the panel measures (V slider, work and frame per input)', async () => {
  const MOVES = Number(process.env.MOVES ?? 120);
  const drag = () =>
    app.page.evaluate(async (moves) => {
      const el = document.querySelector('[data-testid="slider-V"]');
      const d = document.querySelector('[data-testid="accuracy-details"]');
      const macrotask = () =>
        new Promise((ok) => {
          const ch = new MessageChannel();
          ch.port1.onmessage = () => ok();
          ch.port2.postMessage(0);
        });
      const frame = () => new Promise((ok) => requestAnimationFrame(() => ok()));
      const lo = Number(el.min), hi = Number(el.max), start = el.value;
      const c0 = Number(d.dataset.measurements);
      const out = [];
      for (let i = 0; i < moves; i++) {
        const u = i < moves / 2 ? i / (moves / 2) : (moves - i) / (moves / 2);
        await frame();
        await macrotask();
        const t0 = performance.now();
        el.value = String(lo + (hi - lo) * 0.5 * u);
        el.dispatchEvent(new Event('input', { bubbles: true }));
        await macrotask();
        const t1 = performance.now();
        await frame();
        await macrotask();
        out.push({ work: t1 - t0, frame: performance.now() - t0 });
      }
      el.value = start;
      el.dispatchEvent(new Event('input', { bubbles: true }));
      return { out, batches: Number(d.dataset.measurements) - c0 };
    }, MOVES);
  const stats = (xs) => {
    const s = [...xs].sort((a, b) => a - b);
    const q = (p) => s[Math.min(s.length - 1, Math.ceil(p * s.length) - 1)];
    return { median: q(0.5), p95: q(0.95), max: s[s.length - 1] };
  };
  const f = (s) => `median ${s.median.toFixed(2)}, p95 ${s.p95.toFixed(2)}, max ${s.max.toFixed(2)} ms`;
  // Warm the page's code once, then closed (the baseline), then open.
  await drag();
  const closed = await drag();
  await openPanel();
  const open = await drag();
  const w = stats(open.out.map((s) => s.work));
  const fr = stats(open.out.map((s) => s.frame));
  const wc = stats(closed.out.map((s) => s.work));
  const fc = stats(closed.out.map((s) => s.frame));
  console.log(`V input, panel closed: work ${f(wc)}; frame ${f(fc)}; batches measured ${closed.batches}`);
  console.log(`V input, panel open:   work ${f(w)}; frame ${f(fr)}; batches measured ${open.batches}; longest chunk ${await attr('accuracy-details', 'data-longest-chunk')} ms`);
  assert.equal(closed.batches, 0, 'closed: nothing measured while dragging');
  assert.ok(open.batches > 0, 'open: the panel measured between inputs');
  assert.ok(w.p95 < 50, `work p95 ${w.p95.toFixed(1)} ms < 50 ms`);
  assert.ok(fr.p95 < 100, `frame p95 ${fr.p95.toFixed(1)} ms < 100 ms`);
});
