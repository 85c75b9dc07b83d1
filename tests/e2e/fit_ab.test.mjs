// Browser tests of fitting on the page and of the A/B comparison.
// Synthetic data come from `dea sweep` of a known design
// (c1 = 0.016, Y = 0.3 instead of Table 2's 0.01407 and 0.26); the page's
// fit must report what `dea fit` reports on the same data and recover the
// constants; Apply moves the design (and the link); a bad line is named;
// the residual chart draws. A/B: Pin as A, change the design, A appears
// on every chart and the difference table lists the changed keys with
// outputs equal to `dea solve`; a link with both designs round-trips and
// Unpin removes the prefixed keys. Any page or console error, or NaN/inf
// on the page, fails a test.
import { test, before, after, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { pageSuite } from './harness.mjs';
import { loadavg } from 'node:os';
import { LONGTASKS, dragV, stats, fmt, CHUNK_BOUND_MS, quiet } from './drag.mjs';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const DEA = process.env.DEA_BIN ?? join(ROOT, 'target', 'release', 'dea');
const dea = (args, input) => execFileSync(DEA, args, { encoding: 'utf8', input });

const open = pageSuite({ before, after, afterEach, assert });

async function value(app, id) {
  const v = await app.byId(id).getAttribute('data-value');
  assert.ok(v !== null, `${id} has a data-value`);
  const x = Number(v);
  assert.ok(Number.isFinite(x), `${id} data-value ${v} is a number`);
  return x;
}

const rel = (a, b) => Math.abs(a - b) / Math.abs(b);

/** The slice figures a sliced job publishes on element `id`. */
async function slices(app, id) {
  const el = app.byId(id);
  const n = async (a) => Number(await el.getAttribute(a));
  const s = {
    longest: await n('data-longest-chunk'),
    p95: await n('data-chunk-p95'),
    step: await n('data-longest-step'),
    steps: await n('data-steps'),
    slow: await n('data-slow-steps'),
    load: loadavg()[0],
  };
  s.text = `slices p95 ${s.p95} ms, longest ${s.longest} ms; longest step ${s.step} ms, ${s.slow} of ${s.steps} steps over 1 ms; load average ${s.load.toFixed(1)}`;
  return s;
}

/** Slices stay short. No slice is a long task (the page's 50 ms freeze
 *  budget), always. A fit of `ms` of work is ~ms/4 slices of 4 ms: with
 *  fewer than 40 its 95th percentile is its longest slice, and one
 *  preemption on a 2-core machine decides that, even at a load average
 *  under 2.5 (a 301-point fit, ~15 slices, had one 19.7 ms step at load
 *  3.5; at load 1.9-2.4 its longest step ranged 2.1-6.0 ms over six runs).
 *  So the p95 is held to CHUNK_BOUND_MS (drag.mjs) on a quiet machine only
 *  for fits of at least 40 slices; smaller ones log it. The longest slice
 *  of any fit is the one that met the worst preemption (a map's was 20.1
 *  ms at load 1.9), so it is held to the freeze budget only. */
function checkSlices(s, ms) {
  assert.ok(s.steps > 0 && s.p95 > 0, s.text);
  assert.ok(s.longest < 50, `longest slice ${s.longest} ms is not a long task (${s.text})`);
  if (quiet(s.load) && ms / 4 >= 40) {
    assert.ok(s.p95 <= CHUNK_BOUND_MS, `95th-percentile slice ${s.p95} ms ≤ ${CHUNK_BOUND_MS} ms`);
  }
}

/** Waits until the address bar's query is `q` (the link is written after
 *  a 250 ms debounce) and returns it. */
async function queryIs(app, q) {
  await app.page.waitForFunction((want) => location.search === want, q, { timeout: 4000 });
  return app.page.evaluate(() => location.search);
}

/** Fills the CSV box, ticks exactly `keys`, clicks Fit and waits for the
 *  result or the error. */
async function runFit(app, csv, keys) {
  await app.byId('fit-data').fill(csv);
  const boxes = await app.page.locator('[data-testid^="fit-key-"]').all();
  for (const b of boxes) {
    const key = (await b.getAttribute('data-testid')).slice('fit-key-'.length);
    await b.setChecked(keys.includes(key));
  }
  await app.byId('fit-run').click();
  await app.page.waitForFunction(
    () =>
      document.querySelector('[data-testid="fit-results"]') ||
      !document.querySelector('[data-testid="fit-error"]')?.hidden,
    null,
    { timeout: 10000 },
  );
  await app.settle();
}

test('a pasted CSV fits like `dea fit`, Apply moves the design, the residuals draw', async () => {
  // 8 exact points at 1–8 kV of a design with c1 = 0.016, Y = 0.3.
  const csv = dea(['sweep', 'c1=0.016&Y=0.3', '--from', '1', '--to', '8', '--steps', '8']);
  const file = join(mkdtempSync(join(tmpdir(), 'fit-ab-')), 'm.csv');
  writeFileSync(file, csv);
  const cli = JSON.parse(dea(['fit', 'ver=1', '--data', file, '--fit', 'c1,Y']));
  assert.equal(cli.status, 'ok');
  const app = await open('?ver=1');
  await runFit(app, csv, ['c1', 'Y']);
  assert.equal(await app.byId('fit-error').isHidden(), true, await app.text('fit-error'));
  for (const [k, truth] of [['c1', 0.016], ['Y', 0.3]]) {
    const v = await value(app, `fit-value-${k}`);
    // The same function on the same data: only wasm's libm against the
    // native one differs (ulps per solve), and the fit converges to the
    // exact constants (3e-14 in tests/fit.rs): 1e-9 relative is generous.
    assert.ok(rel(v, cli.fitted[k]) < 1e-9, `${k}: page ${v} vs dea fit ${cli.fitted[k]}`);
    assert.ok(rel(v, truth) < 1e-9, `${k}: ${v} recovers ${truth}`);
    const se = await app.byId(`fit-se-${k}`).getAttribute('data-value');
    assert.ok(se !== null && Number(se) >= 0 && Number(se) < 1e-6 * truth, `${k} std error ${se}`);
  }
  assert.equal(await value(app, 'fit-iterations'), cli.iterations);
  assert.ok((await value(app, 'fit-rms')) < 1e-9, 'exact data: residual RMS at rounding level');
  assert.equal(await app.text('fit-status'), 'ok');
  const ms = await value(app, 'fit-ms');
  console.log(`fit of 8 points, 2 keys: ${ms.toFixed(1)} ms, ${cli.solves} solves (CLI)`);
  // The page's freeze budget (50 ms for a long task) for this size.
  assert.ok(ms < 50, `fit took ${ms} ms`);
  // The residual chart draws: one point per line, not a blank canvas.
  const chart = app.byId('chart-residuals');
  // A chart draws when it is on screen: scrolled in first.
  await app.inView('chart-residuals');
  await app.page.waitForFunction(() => document.querySelector('[data-testid="chart-residuals"]').width > 0);
  await app.settle();
  assert.equal(await chart.getAttribute('data-points'), '8');
  const blank = await chart.evaluate((c) => {
    const d = document.createElement('canvas');
    d.width = c.width;
    d.height = c.height;
    return d.toDataURL() === c.toDataURL();
  });
  assert.equal(blank, false, 'residual chart painted');
  // Apply: the fitted design is the current one, and the link says so.
  await app.byId('fit-apply').click();
  await app.settle();
  assert.ok(rel(Number(await app.byId('param-c1').inputValue()), 0.016) < 1e-6);
  await app.page.waitForFunction(() => /[?&]c1=0\.01[56]/.test(location.search) && /[?&]Y=0\.(29|3)/.test(location.search), null, { timeout: 4000 });
  const theta = await app.theta();
  const solved = JSON.parse(dea(['solve', (await app.page.evaluate(() => location.search)).slice(1)]));
  assert.ok(Math.abs(theta - solved.theta_deg) < 0.01, `θ ${theta} vs dea solve ${solved.theta_deg}`);
});

test('a larger fit (a 301-point sweep export, three keys) is timed', async () => {
  const csv = dea(['sweep', 'c1=0.016&Y=0.3&eps_r=3', '--from', '0.1', '--to', '15', '--steps', '301']);
  const app = await open('?ver=1');
  await runFit(app, csv, ['c1', 'c2', 'Y']);
  assert.equal(await app.byId('fit-error').isHidden(), true, await app.text('fit-error'));
  const ms = await value(app, 'fit-ms');
  const sl = await slices(app, 'fit-progress');
  console.log(`fit of 301 points, 3 keys: ${ms.toFixed(1)} ms of work; ${sl.text}; ${await app.text('fit-results')}`);
  // In slices (src/ui/slices.rs): no task holds the fit, whatever its size.
  assert.equal(await app.byId('fit-progress').getAttribute('data-state'), 'done');
  checkSlices(sl, ms);
  // Not the freeze budget: docs/benchmarks.md reports this size; bounded so a
  // regression (a fit in seconds) fails.
  assert.ok(ms < 2000, `fit took ${ms} ms`);
});

test('a long fit runs in slices: V drags without a long task, a design change restarts it', async () => {
  // 400 points (the page's cap), three keys: ~50 000 solves.
  const csv = dea(['sweep', 'c1=0.016&Y=0.3&eps_r=3', '--from', '0.1', '--to', '15', '--steps', '400']);
  const file = join(mkdtempSync(join(tmpdir(), 'fit-ab-')), 'l.csv');
  writeFileSync(file, csv);
  const app = await open('?ver=1', undefined, { init: LONGTASKS });
  await dragV(app.page, 10); // warm-up
  await app.byId('fit-data').fill(csv);
  const boxes = await app.page.locator('[data-testid^="fit-key-"]').all();
  for (const b of boxes) {
    const key = (await b.getAttribute('data-testid')).slice('fit-key-'.length);
    await b.setChecked(['c1', 'c2', 'Y'].includes(key));
  }
  const MOVES = Number(process.env.MOVES ?? 40);
  await app.byId('fit-run').click();
  const r = await dragV(app.page, MOVES, 'fit-progress');
  const during = r.out.filter((s) => s.during);
  await app.page.waitForFunction(() => document.querySelector('[data-testid="fit-progress"]')?.dataset.state === 'done', null, { timeout: 20000 });
  await app.settle();
  const prog = app.byId('fit-progress');
  const sl = await slices(app, 'fit-progress');
  const w = stats(r.out.map((s) => s.work));
  const wd = during.length ? stats(during.map((s) => s.work)) : null;
  console.log(`V drag while a 400-point fit runs: ${during.length} of ${MOVES} inputs during the fit; work ${fmt(w)}${wd ? `; during the fit ${fmt(wd)}` : ''}; ${sl.text}; long tasks ${r.long.join(', ') || 'none'}`);
  // The fit is ~60 ms of work, cut into slices between frames, and a move
  // of the drag takes two frames: 3 inputs landed during it here, 2 on CI's
  // quieter machine. A fit run in one task on the click would leave none.
  assert.ok(during.length >= 1, `the fit was running during the drag (${during.length} inputs)`);
  // The bound of drag.mjs: a 4 ms slice, one step (32 solves), one preemption.
  checkSlices(sl, await value(app, 'fit-ms'));
  // What a long task would be: the fit, or a slice of it, holding the
  // page. None on a quiet machine; loaded, at most two (other processes).
  if (quiet(sl.load)) {
    assert.deepEqual(r.long, [], 'no long task (> 50 ms) while the fit runs and V is dragged');
  } else {
    assert.ok(r.long.length <= 2, `long tasks ${r.long.join(', ')} (loaded machine)`);
  }
  // V alone does not restart the fit (the points carry their own V), and
  // the result is the CLI's on the same data.
  assert.equal(await prog.getAttribute('data-restarts'), '0');
  const cli = JSON.parse(dea(['fit', 'ver=1', '--data', file, '--fit', 'c1,c2,Y']));
  for (const k of ['c1', 'c2', 'Y']) {
    const v = await value(app, `fit-value-${k}`);
    // The same Fitter on the same data: wasm's libm against the native one, 1e-9.
    assert.ok(rel(v, cli.fitted[k]) < 1e-9, `${k}: page ${v} vs dea fit ${cli.fitted[k]}`);
  }
  // A design change while it runs restarts it from the new design.
  await app.byId('fit-run').click();
  await app.page.waitForFunction(() => document.querySelector('[data-testid="fit-progress"]')?.dataset.state === 'running');
  await app.byId('param-h_a0').fill('0.45');
  await app.page.waitForFunction(() => document.querySelector('[data-testid="fit-progress"]')?.dataset.state === 'done', null, { timeout: 20000 });
  await app.settle();
  if ((await prog.getAttribute('data-restarts')) === '0') {
    // The fit ended before the change landed (a fast machine): nothing to check.
    console.log('the fit finished before the design change: restart not exercised');
    return;
  }
  assert.equal(await app.byId('fit-error').isHidden(), true, await app.text('fit-error'));
  const cli2 = JSON.parse(dea(['fit', 'ver=1&h_a0=0.45', '--data', file, '--fit', 'c1,c2,Y']));
  for (const k of ['c1', 'c2', 'Y']) {
    const v = await value(app, `fit-value-${k}`);
    assert.ok(rel(v, cli2.fitted[k]) < 1e-9, `restarted ${k}: page ${v} vs dea fit from h_a0 = 0.45 ${cli2.fitted[k]}`);
  }
});

test('bad data and bad keys are named', async () => {
  const app = await open('?ver=1');
  await runFit(app, 'V_kV,theta_deg\n1,0.5\n2,x\n3,4.5\n', ['c1']);
  assert.match(await app.text('fit-error'), /^line 3: /);
  assert.equal(await app.byId('fit-results').count(), 0);
  await runFit(app, 'V_kV,theta_deg\n1,0.5\n-2,2\n', ['c1']);
  assert.match(await app.text('fit-error'), /line 3/);
  await runFit(app, 'V_kV,theta_deg\n1,0.5\n', ['c1', 'Y']);
  assert.match(await app.text('fit-error'), /1 point for 2 parameters/);
  // E_b without the breakdown effect: θ does not depend on it.
  await runFit(app, 'V_kV,theta_deg\n1,0.5\n2,2\n3,4.4\n', ['E_b']);
  assert.equal(await app.byId('fit-error').getAttribute('data-key'), 'E_b');
  assert.match(await app.text('fit-error'), /E_b/);
  // Apply stays off without a fit.
  assert.equal(await app.byId('fit-apply').isDisabled(), true);
});

test('Pin as A: A on every chart, the difference table, the link round-trips, Unpin', async () => {
  const app = await open('?ver=1');
  const before = await app.allPixels();
  await app.byId('pin-a').click();
  await app.settle();
  await queryIs(app, '?ver=1&ab=1');
  assert.equal(await app.byId('ab-table').getAttribute('data-diffs'), '0');
  await app.type('h_a0', '0.4');
  await app.type('Y', '0.3');
  const q = await queryIs(app, '?ver=1&h_a0=0.4&Y=0.3&ab=1');
  // The table lists exactly the changed keys, A vs B.
  assert.equal(await app.byId('ab-table').getAttribute('data-diffs'), '2');
  assert.equal(await value(app, 'ab-row-a-h_a0'), 0.5);
  assert.equal(await value(app, 'ab-row-b-h_a0'), 0.4);
  assert.ok(Math.abs((await value(app, 'ab-row-d-h_a0')) + 0.1) < 1e-12);
  assert.ok(Math.abs((await value(app, 'ab-row-p-h_a0')) + 20) < 1e-9);
  assert.equal(await value(app, 'ab-row-b-Y'), 0.3);
  // Each row names its key with the unit and says in words what it is
  // (the schema's label, as `dea params` prints it).
  const params = new Map(dea(['params']).trim().split('\n').slice(1).map((l) => l.split('\t')).map((c) => [c[0], c[5]]));
  for (const [row, key, unit] of [['ab-row-h_a0', 'h_a0', 'mm'], ['ab-row-Y', 'Y', 'MPa']]) {
    const th = await app.byId(row).locator('th').evaluate((e) => [e.firstChild.textContent, e.querySelector('.row-label').textContent]);
    assert.deepEqual(th, [`${key} (${unit})`, params.get(key)], `${row} header`);
  }
  assert.equal(await app.byId('ab-out-theta_deg').locator('th .row-label').textContent(), 'Bending angle, each at its own V');
  // Outputs equal the CLI's for each design.
  // θ in each design's own scene (si); the limits as the `limits` scene.
  const a = JSON.parse(dea(['solve', 'ver=1&scene=limits']));
  const b = JSON.parse(dea(['solve', 'ver=1&h_a0=0.4&Y=0.3&scene=limits']));
  const a0 = JSON.parse(dea(['solve', 'ver=1']));
  const b0 = JSON.parse(dea(['solve', 'ver=1&h_a0=0.4&Y=0.3']));
  // wasm's libm against the native one: a few ulps, 1e-12.
  assert.ok(rel(await value(app, 'ab-out-a-theta_deg'), a0.theta_deg) < 1e-12);
  assert.ok(rel(await value(app, 'ab-out-b-theta_deg'), b0.theta_deg) < 1e-12);
  for (const [id, k] of [['V_breakdown_kV', 'V_breakdown_kV'], ['limit_kV', 'limit_kV']]) {
    // The table adds breakdown to the si scene (a check, not an energy);
    // the CLI's `limits` scene has it too: the same search, 1e-9.
    assert.ok(rel(await value(app, `ab-out-a-${id}`), a[k]) < 1e-9, `A ${id}`);
    assert.ok(rel(await value(app, `ab-out-b-${id}`), b[k]) < 1e-9, `B ${id}`);
  }
  // A is drawn on every chart of the scene.
  for (const sel of ['.chart-theta-v', '.chart-energy', '.chart-shape']) {
    assert.equal(await app.page.locator(sel).getAttribute('data-pinned'), '1', sel);
  }
  // Reload: the same link, the same table.
  await app.page.reload();
  await app.byId('ab-table').waitFor();
  await app.settle();
  assert.equal(await queryIs(app, q), q);
  assert.equal(await app.byId('ab-table').getAttribute('data-diffs'), '2');
  // Unpin: the prefixed keys leave the link, A leaves the charts.
  await app.byId('unpin-a').click();
  await app.settle();
  await queryIs(app, '?ver=1&h_a0=0.4&Y=0.3');
  assert.equal(await app.byId('ab-table').count(), 0);
  assert.equal(await app.page.locator('.chart-theta-v').getAttribute('data-pinned'), null);
  // And back to A's design: the pictures are the unpinned ones again.
  await app.type('h_a0', '0.5');
  await app.type('Y', '0.26');
  const again = await app.allPixels();
  assert.equal(again.thetaV, before.thetaV);
  assert.equal(again.energy, before.energy);
  assert.equal(again.shape, before.shape);
});

test('a link with both designs: A drawn, the table lists the keys, round-trips; bad a. keys named', async () => {
  const q = '?ver=1&h_a0=0.4&scene=limits&ab=1&a.material=vhb4910&a.eps_r=4.2';
  const app = await open(q);
  await app.byId('ab-table').waitFor();
  assert.equal(await queryIs(app, q), q);
  const unpinned = await open('?ver=1&h_a0=0.4&scene=limits');
  assert.notEqual(await app.pixels('chart-theta-v'), await unpinned.pixels('chart-theta-v'), 'A drawn on θ–V');
  assert.notEqual(await app.pixels('chart-energy'), await unpinned.pixels('chart-energy'), 'A drawn on energy');
  assert.notEqual(await app.pixels('chart-shape'), await unpinned.pixels('chart-shape'), 'A drawn on shape');
  for (const k of ['material', 'model', 'mu', 'Jm', 'eps_r', 'h_a0', 'scene']) {
    assert.equal(await app.byId(`ab-row-${k}`).count(), 1, `row ${k}`);
  }
  assert.equal(await app.byId('ab-row-a-material').getAttribute('data-value'), 'vhb4910');
  assert.equal(await app.byId('ab-row-b-material').getAttribute('data-value'), 'vhb4905');
  assert.equal(await value(app, 'ab-row-a-eps_r'), 4.2);
  const a = JSON.parse(dea(['solve', 'ver=1&material=vhb4910&eps_r=4.2']));
  assert.ok(rel(await value(app, 'ab-out-a-theta_deg'), a.theta_deg) < 1e-12);
  // The materials scene: A on the overlay too.
  const m = await open('?ver=1&scene=materials&ab=1&a.h_a0=0.4');
  assert.equal(await m.page.locator('.chart-materials').getAttribute('data-pinned'), '1');
  // The gripper scene: A's work curve on the force chart.
  const g = await open('?ver=1&scene=gripper&F_tip=2&ab=1&a.scene=gripper&a.F_tip=2&a.h_a0=0.4');
  assert.equal(await g.page.locator('.chart-force').getAttribute('data-pinned'), '1');
  const g0 = await open('?ver=1&scene=gripper&F_tip=2');
  assert.equal(await g0.page.locator('.chart-force').getAttribute('data-pinned'), null);
  assert.notEqual(await g.pixels('chart-force'), await g0.pixels('chart-force'), 'A drawn on the force chart');
  // Bad or unknown prefixed keys: the plain keys' notices, prefixed.
  const bad = await open('?ver=1&a.h_a0=-3&a.zzz=1&a.vmax=3');
  const notices = await bad.page.getByTestId('link-notice').allTextContents();
  assert.deepEqual(notices, [
    'a.h_a0 = -3: must be ≥ 0.001 and ≤ 5 mm; kept 0.5',
    'unknown key `a.zzz` ignored',
    'unknown key `a.vmax` ignored',
  ]);
  await queryIs(bad, '?ver=1&ab=1');
});
