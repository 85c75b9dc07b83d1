// Browser tests of the design map: opening it
// computes and draws the map (progress reaches 100 %), clicking a cell
// moves the design there, the V slider stays responsive while the map
// computes, and "Optimise θ at the limit" draws its path and can apply
// the optimum. Run from the repo root with tests/e2e/run.sh.
import { test, before, after, beforeEach, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { loadavg } from 'node:os';
import { readFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { pageSuite } from './harness.mjs';
import { LONGTASKS, dragV as drag, stats, fmt, sliceBound, quiet } from './drag.mjs';

const open = pageSuite({ before, after, afterEach, assert });
const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const DEA = process.env.DEA_BIN ?? join(ROOT, 'target', 'release', 'dea');
let app;

beforeEach(async () => {
  app = await open('', undefined, { init: LONGTASKS });
});

const details = () => app.byId('map-details');
const progress = async () => Number(await app.byId('map-progress').getAttribute('data-value'));

async function openMap() {
  await details().locator('summary').click();
  await app.settle();
}

async function waitDone(timeout = 90000) {
  await app.page.waitForFunction(
    () => document.querySelector('[data-testid="map-progress"]')?.dataset.value === '100'
      && document.querySelector('[data-testid="map-details"]')?.dataset.state === 'done',
    null,
    { timeout },
  );
  await app.settle();
}

/** Fraction of the map's pixels that are not white. */
const inked = () => app.inked('chart-map');

test('closed by default; opening computes the 100 × 100 map, draws it and its boundary lines', async () => {
  // At 8 kV with h_a0 = 0.3 mm (map h_a0 0.1–0.9 mm) both lines cross the map.
  app = await open('?V=8&h_a0=0.3', undefined, { init: LONGTASKS });
  assert.equal(await details().evaluate((d) => d.open), false);
  await new Promise((ok) => setTimeout(ok, 300));
  assert.equal(await progress(), 0, 'nothing computed while closed');
  await openMap();
  const t0 = Date.now();
  await waitDone();
  const secs = (Date.now() - t0) / 1000;
  assert.equal(await app.byId('map-n').inputValue(), '100', 'default grid 100 × 100');
  const ink = await inked();
  assert.ok(ink > 0.4, `the heatmap fills the plot (${(100 * ink).toFixed(1)} % inked)`);
  const rate = Number(await details().getAttribute('data-cells-per-s'));
  const longest = Number(await details().getAttribute('data-longest-chunk'));
  console.log(`map 100×100 θ: ${secs.toFixed(1)} s to 100 %, ${rate} cells/s, longest chunk ${longest} ms`);
  assert.ok(rate > 0);
  assert.ok(Number(await app.byId('chart-map').getAttribute('data-lines')) >= 2, 'pull-in and breakdown lines drawn');
  // Another output redraws.
  const before = await app.byId('chart-map').evaluate((c) => c.toDataURL());
  await app.byId('map-out').selectOption('field_over_breakdown');
  await waitDone();
  assert.notEqual(await app.byId('chart-map').evaluate((c) => c.toDataURL()), before);
});

test('clicking a cell moves the design to that cell (both parameters)', async () => {
  await openMap();
  await app.byId('map-n').selectOption('25');
  await waitDone();
  const canvas = app.byId('chart-map');
  const [l, t, r, b] = (await canvas.getAttribute('data-plot')).split(',').map(Number);
  const axes = JSON.parse(await canvas.getAttribute('data-axes'));
  // A point 30 % across and 70 % up the plot.
  const fx = 0.3, fy = 0.7;
  await canvas.click({ position: { x: l + fx * (r - l), y: b - fy * (b - t) } });
  await app.settle();
  const cell = (f, n) => Math.min(n - 1, Math.floor(f * n));
  const val = (rg, i) => rg[0] + (rg[1] - rg[0]) * (i / (axes.n - 1));
  const want = [val(axes.x, cell(fx, axes.n)), val(axes.y, cell(fy, axes.n))];
  const got = [
    Number(await app.byId('param-h_a0').inputValue()),
    Number(await app.byId('param-h_p0').inputValue()),
  ];
  // The cell's values rounded to the map's resolution (a power of ten no
  // coarser than a fifth of a cell: within a tenth of a cell of them).
  const spacing = (rg) => (rg[1] - rg[0]) / (axes.n - 1);
  assert.ok(Math.abs(got[0] - want[0]) <= spacing(axes.x) / 10, `h_a0 ${got[0]} = cell value ${want[0]}`);
  assert.ok(Math.abs(got[1] - want[1]) <= spacing(axes.y) / 10, `h_p0 ${got[1]} = cell value ${want[1]}`);
});

test('the finished map downloads as `dea map` prints it, with the design link first', async () => {
  app = await open('?V=8&h_a0=0.3', undefined, { init: LONGTASKS });
  await openMap();
  await app.byId('map-n').selectOption('25');
  await waitDone();
  // The open map is in the link too (map_n=25): the address follows once
  // the edit settles.
  await app.page.waitForFunction(() => new URLSearchParams(location.search).get('map_n') === '25');
  const [dl] = await Promise.all([app.page.waitForEvent('download'), app.byId('map-csv').click()]);
  assert.equal(dl.suggestedFilename(), 'dea-map.csv');
  const text = readFileSync(await dl.path(), 'utf8');
  const [comment, ...rows] = text.split('\n');
  const url = await app.page.evaluate(() => location.href);
  assert.equal(comment, `# design: ${url}`, 'the first line is the design link');
  assert.equal(rows[0], 'h_a0,h_p0,theta_deg,status');
  assert.equal(rows.filter((r) => r).length, 1 + 25 * 25, 'a header and one row a cell');
  // The same axes on the CLI: the page's range as exact doubles (JSON and
  // JavaScript print the shortest round-trip form; Rust reads it back).
  const axes = JSON.parse(await app.byId('chart-map').getAttribute('data-axes'));
  const cli = execFileSync(DEA, ['map', url, '--x', `h_a0:${axes.x[0]}:${axes.x[1]}:25`, '--y', `h_p0:${axes.y[0]}:${axes.y[1]}:25`], { encoding: 'utf8' });
  assert.equal(rows.join('\n'), cli, 'every cell bit for bit as `dea map`');
  // The file's own first line is enough: the link carries the map.
  const own = execFileSync(DEA, ['map', comment.slice('# design: '.length)], { encoding: 'utf8' });
  assert.equal(rows.join('\n'), own, '`dea map` of the design line reproduces the file');
  assert.equal(await app.byId('map-csv-status').textContent(), 'Saved dea-map.csv');
  assert.deepEqual(app.errors, []);
});

test("the axes' ranges are fields, as `dea map --x KEY:FROM:TO:N` takes them; bad ends are named", async () => {
  app = await open('?V=8&h_a0=0.3', undefined, { init: LONGTASKS });
  await openMap();
  await app.byId('map-n').selectOption('25');
  await waitDone();
  // Shown: the default range (÷3 … ×3 of the value, on the slider's step).
  assert.equal(await app.byId('map-x-from').inputValue(), '0.1');
  assert.equal(await app.byId('map-x-to').inputValue(), '0.9');
  const commit = async (id, text) => {
    await app.byId(id).fill(text);
    await app.byId(id).press('Tab');
    await app.settle();
  };
  await commit('map-x-from', '0.05');
  await commit('map-x-to', '2');
  await commit('map-y-to', '1.25');
  await waitDone();
  const axes = JSON.parse(await app.byId('chart-map').getAttribute('data-axes'));
  assert.deepEqual(axes.x, [0.05, 2]);
  assert.equal(axes.y[1], 1.25);
  assert.equal(await app.byId('map-range-error').isHidden(), true);
  // The cells are `dea map`'s over the typed range, bit for bit.
  const [dl] = await Promise.all([app.page.waitForEvent('download'), app.byId('map-csv').click()]);
  const [, ...rows] = readFileSync(await dl.path(), 'utf8').split('\n');
  const url = await app.page.evaluate(() => location.href);
  const cli = execFileSync(DEA, ['map', url, '--x', 'h_a0:0.05:2:25', '--y', `h_p0:${axes.y[0]}:1.25:25`], { encoding: 'utf8' });
  assert.equal(rows.join('\n'), cli);
  // Bad ends: out of the key's range, not a number, not below the other
  // end. Each is named; the map keeps its range.
  for (const [id, text, re] of [
    ['map-x-from', '0', /^x from \(h_a0\): `0` must be ≥ 0\.001 and ≤ 5 mm$/],
    ['map-y-to', 'abc', /^y to \(h_p0\): `abc` not a number/],
    ['map-x-to', '0.01', /^x to \(h_a0\): 0\.05 must be below 0\.01/],
  ]) {
    await commit(id, text);
    assert.match(await app.text('map-range-error'), re, id);
    assert.equal(await app.byId('map-range-error').getAttribute('data-field'), id);
    assert.equal(await app.byId(id).getAttribute('aria-invalid'), 'true');
    assert.deepEqual(JSON.parse(await app.byId('chart-map').getAttribute('data-axes')).x, [0.05, 2]);
  }
  // A good value clears it; a new key resets its range to the default.
  await commit('map-x-to', '1.5');
  assert.equal(await app.byId('map-range-error').isHidden(), true);
  await app.byId('map-x').selectOption('h_c0');
  await app.settle();
  assert.equal(await app.byId('map-x-from').inputValue(), '0.167');
  assert.deepEqual(app.errors, []);
});

test('the open map is in the link (map, map_out, map_n): a shared link opens it as it was', async () => {
  app = await open('?V=8&h_a0=0.3', undefined, { init: LONGTASKS });
  const q = async () => Object.fromEntries((await app.page.evaluate(() => [...new URLSearchParams(location.search)])));
  assert.equal((await q()).map, undefined, 'closed: not in the link');
  await openMap();
  await app.byId('map-out').selectOption('limit_kV');
  await app.byId('map-n').selectOption('50');
  await app.byId('map-x-to').fill('1.2');
  await app.byId('map-x-to').press('Tab');
  await app.settle();
  await waitDone();
  // The address follows once the edit settles (as every link key).
  await app.page.waitForFunction(() => new URLSearchParams(location.search).get('map_n') === '50'
    && new URLSearchParams(location.search).get('map')?.includes(':1.2,'));
  let p = await q();
  assert.equal(p.map, 'h_a0:0.1:1.2,h_p0:0.167:1.5');
  assert.equal(p.map_out, 'limit_kV');
  assert.equal(p.map_n, '50');
  const url = await app.page.evaluate(() => location.href);
  const axes = await app.byId('chart-map').getAttribute('data-axes');
  const img = await app.byId('chart-map').evaluate((c) => c.toDataURL());
  // The shared link: the map opens, with the same axes, output and grid,
  // and computes the same picture.
  const other = await open(url.slice(url.indexOf('?')), undefined, { init: LONGTASKS });
  app = other;
  assert.equal(await details().evaluate((d) => d.open), true, 'opened by the link');
  await waitDone();
  // Charts below the fold are drawn when scrolled to.
  await app.inView('chart-map');
  assert.equal(await app.byId('map-out').inputValue(), 'limit_kV');
  assert.equal(await app.byId('map-n').inputValue(), '50');
  assert.equal(await app.byId('map-x-to').inputValue(), '1.2');
  assert.equal(await app.byId('chart-map').getAttribute('data-axes'), axes);
  assert.equal(await app.byId('chart-map').evaluate((c) => c.toDataURL()), img, 'the same map');
  assert.equal(await app.byId('link-notices').isHidden(), true);
  assert.equal(await app.page.evaluate(() => location.href), url, 'the link is unchanged by loading it');
  // Closed, it leaves the link; a bad map is named and the map stays closed.
  await details().locator('summary').click();
  await app.settle();
  await app.page.waitForFunction(() => !new URLSearchParams(location.search).has('map'));
  p = await q();
  assert.equal(p.map, undefined);
  assert.equal(p.map_out, undefined, 'map_out and map_n only with map');
  // Closing was the first edit since this link was opened, so a history
  // entry of its own: Undo opens the map again, over the same axes.
  await app.byId('undo').click();
  await app.settle();
  assert.equal(await details().evaluate((d) => d.open), true, 'undo reopens the map');
  assert.equal(await app.byId('map-out').inputValue(), 'limit_kV');
  assert.equal(await app.byId('map-x-to').inputValue(), '1.2');
  app = await open('?map=h_a0:0.9:0.1,h_p0:0.2:1', undefined, { init: LONGTASKS });
  assert.match((await app.page.getByTestId('link-notice').allTextContents()).join(' '), /^map = h_a0:0\.9:0\.1,h_p0:0\.2:1: x \(h_a0\): from 0\.9 must be below to 0\.1; kept off$/);
  assert.equal(await details().evaluate((d) => d.open), false);
  // A key the design does not use (mu, the neo-Hookean modulus, under
  // the default Yeoh model) is still shown as what is mapped.
  app = await open('?map=mu:0.01:0.1,h_a0:0.2:1', undefined, { init: LONGTASKS });
  assert.equal(await app.byId('link-notices').isHidden(), true);
  assert.equal(await app.byId('map-x').inputValue(), 'mu');
  assert.equal(await app.byId('map-y').inputValue(), 'h_a0');
  assert.deepEqual(app.errors, []);
});

const dragV = (moves) => drag(app.page, moves, 'map-details');

test('V-slider latency while the map computes stays within budget, with no long task', async () => {
  const MOVES = Number(process.env.MOVES ?? 100);
  // Baseline: the same drag with the map closed (warms the code too).
  await dragV(20);
  const closed = await dragV(MOVES);
  // limit_kV cells do not depend on V: the map keeps computing while V is
  // dragged (only the boundary lines restart).
  // The largest grid (200×200), so the map is still computing while V
  // is dragged: with the charts drawn off the main thread a 100×100
  // limit_kV map finished before the drag began (158k cells/s).
  await openMap();
  await app.byId('map-out').selectOption('limit_kV');
  await app.byId('map-n').selectOption('200');
  // No pause here: on a fast machine the 200×200 cells are done in
  // ~0.15 s (245k cells/s in CI) and only the boundary lines are left.
  const p0 = await progress();
  const r = await dragV(MOVES);
  const p1 = await progress();
  const w = stats(r.out.map((s) => s.work));
  const fr = stats(r.out.map((s) => s.frame));
  const wc = stats(closed.out.map((s) => s.work));
  const load = loadavg()[0];
  const longest = Number(await details().getAttribute('data-longest-chunk'));
  const step = Number(await details().getAttribute('data-longest-step'));
  const p95 = Number(await details().getAttribute('data-chunk-p95'));
  const during = r.out.filter((s) => s.during).length;
  const f = fmt;
  console.log(`load average ${load.toFixed(1)} (2 cores). V input, map closed: work ${f(wc)}; long tasks ${closed.long.join(', ') || 'none'}`);
  console.log(`V input while the map computes: work ${f(w)}; frame ${f(fr)}; map ${p0} → ${p1} %, running before ${during} of ${MOVES} inputs; slices p95 ${p95} ms, longest ${longest} ms; longest step ${step} ms; long tasks ${r.long.join(', ') || 'none'}`);
  // The cells may already be done when the drag starts (p0 = 100 with the
  // boundary lines still being traced), so what is asserted is that the
  // map was running during the drag (below) and that V did not restart
  // it: its progress never went back.
  assert.ok(p1 >= p0 && p1 > 0, `a V drag does not restart a limit_kV map (${p0} → ${p1} %)`);
  // What this test holds the map to is its own cost: the same drag with
  // the map closed is the baseline (the page's absolute latency is a
  // benchmark, tests/e2e/latency.mjs and docs/benchmarks.md, not a timed
  // test). The typical input waits for at most one slice (CHUNK_MS ≈ 4 ms,
  // plus its redraw): median within the closed median + 8 ms. The p95 is
  // logged, not asserted (wall time on a shared machine moves between
  // runs; docs/benchmarks.md, "Page latency"). Every engine step is bounded (a cell, one
  // continuation step, one seed-line candidate), so no slice runs past
  // CHUNK_BOUND_MS (drag.mjs: a 4 ms slice, one step, one preemption on a
  // 2-core VM): the 95th percentile always, stretched on a machine past
  // its cores (drag.mjs, sliceBound). The longest slice is the one
  // that met the worst preemption (20.1 ms at load 1.9 in one run), so it
  // is held, on a quiet machine, to what a user would feel: no long task. Long tasks: none on a machine within its
  // cores (load average ≤ 2.5 on 2 cores); past that every task is
  // stretched by the others, so at most two more than the closed page had.
  assert.ok(during > 0, `the map was computing during the drag (${during} of ${MOVES} inputs)`);
  assert.ok(w.median <= wc.median + 8, `work median ${w.median.toFixed(1)} ms ≤ closed ${wc.median.toFixed(1)} + 8 ms`);
  assert.ok(p95 <= sliceBound(load), `95th-percentile slice ${p95} ms ≤ ${sliceBound(load).toFixed(1)} ms at load ${load.toFixed(1)}`);
  if (quiet(load)) {
    assert.ok(longest < 50, `longest slice ${longest} ms is not a long task`);
    assert.deepEqual(r.long, [], 'no long task (> 50 ms) while dragging');
  } else {
    assert.ok(r.long.length <= closed.long.length + 2, `long tasks ${r.long.length} vs ${closed.long.length} closed (loaded machine)`);
  }
  // θ cells depend on V: every input restarts the map, so it computes
  // through the whole drag (cells, then seed lines and curves). The same
  // bounds, over the inputs made while it was running.
  await app.byId('map-out').selectOption('theta_deg');
  await app.settle();
  const t = await dragV(MOVES);
  const tr = t.out.filter((s) => s.during);
  const wt = stats(tr.map((s) => s.work));
  const loadT = loadavg()[0];
  const p95T = Number(await details().getAttribute('data-chunk-p95'));
  const longestT = Number(await details().getAttribute('data-longest-chunk'));
  console.log(`V input while a θ map restarts per input: running before ${tr.length} of ${MOVES} inputs; work then ${f(wt)}; slices p95 ${p95T} ms, longest ${longestT} ms; long tasks ${t.long.join(', ') || 'none'}; load average ${loadT.toFixed(1)}`);
  assert.ok(tr.length >= 0.8 * MOVES, `the map was computing before ${tr.length} of ${MOVES} inputs`);
  assert.ok(wt.median <= wc.median + 8, `work median ${wt.median.toFixed(1)} ms ≤ closed ${wc.median.toFixed(1)} + 8 ms`);
  assert.ok(p95T <= sliceBound(loadT), `95th-percentile slice ${p95T} ms ≤ ${sliceBound(loadT).toFixed(1)} ms at load ${loadT.toFixed(1)}`);
  if (quiet(loadT)) {
    assert.ok(longestT < 50, `longest slice ${longestT} ms is not a long task`);
    assert.deepEqual(t.long, [], 'no long task (> 50 ms) while dragging');
  } else {
    assert.ok(t.long.length <= closed.long.length + 2, `long tasks ${t.long.length} vs ${closed.long.length} closed (loaded machine)`);
  }
});

test('"Optimise θ at the limit" draws its path on the map and applies the optimum', async () => {
  await openMap();
  await app.byId('map-n').selectOption('25');
  await waitDone();
  const before = await app.byId('chart-map').evaluate((c) => c.toDataURL());
  await app.byId('map-optimize').click();
  await app.page.waitForFunction(
    () => document.querySelector('[data-testid="map-optimum"]')?.dataset.value !== undefined,
    null,
    { timeout: 120000 },
  );
  await app.settle();
  const text = await app.text('map-optimum');
  console.log(`optimum: ${text}`);
  assert.match(text, /^h_a0 = [\d.]+, h_p0 = [\d.]+: θ = [\d.]+° at [\d.]+ kV \(limited by (breakdown|pull_in)\)/);
  // In slices like the map: one objective evaluation per step.
  const opt = app.byId('map-optimum');
  assert.equal(await opt.getAttribute('data-state'), 'done');
  const a = async (k) => Number(await opt.getAttribute(k));
  const [chunk, p95, step, steps, slow] = [await a('data-longest-chunk'), await a('data-chunk-p95'), await a('data-longest-step'), await a('data-steps'), await a('data-slow-steps')];
  const load = loadavg()[0];
  console.log(`optimiser: slices p95 ${p95} ms, longest ${chunk} ms; longest step ${step} ms, ${slow} of ${steps} steps over 1 ms; load average ${load.toFixed(1)}`);
  // Not a long task, always. The optimiser is ~9 ms of work, a few 4 ms
  // slices: its 95th percentile is its longest, which one preemption on a
  // 2-core machine decides at any load. So the slice bound of drag.mjs is
  // held where there are many slices (the map above, the long fit in
  // fit_ab.test.mjs), and logged here.
  const work = Number(text.match(/([\d.]+) ms of work/)[1]);
  assert.ok(steps > 0 && p95 > 0 && chunk < 50, `optimiser's longest slice ${chunk} ms is not a long task (${work} ms of work)`);
  const pathLen = Number(await app.byId('chart-map').getAttribute('data-path'));
  assert.ok(pathLen >= 2, `the path has ${pathLen} points`);
  assert.notEqual(await app.byId('chart-map').evaluate((c) => c.toDataURL()), before, 'the path is drawn');
  const [, a0, p0] = text.match(/^h_a0 = ([\d.]+), h_p0 = ([\d.]+)/);
  await app.byId('map-apply').click();
  await app.settle();
  const got = Number(await app.byId('param-h_a0').inputValue());
  assert.ok(Math.abs(got - Number(a0)) <= 1e-4 * Number(a0), `h_a0 set to the optimum (${got} vs ${a0})`);
  const gotp = Number(await app.byId('param-h_p0').inputValue());
  assert.ok(Math.abs(gotp - Number(p0)) <= 1e-4 * Number(p0), `h_p0 set to the optimum (${gotp} vs ${p0})`);
});
