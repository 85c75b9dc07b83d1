// θ against a design parameter: the chart option under the
// θ–V chart. Hidden it computes nothing (a V drag adds no sweep); shown it
// sweeps the chosen parameter's slider range at the current V, each point
// the θ `dea solve` prints for that design, with gaps named and the
// current design marked.
import { test, before, after, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { pageSuite } from './harness.mjs';

const open = pageSuite({ before, after, afterEach, assert });
const ROOT = join(fileURLToPath(new URL('.', import.meta.url)), '..', '..');
const DEA = process.env.DEA_BIN ?? join(ROOT, 'target', 'release', 'dea');
const solve = (q) => JSON.parse(execFileSync(DEA, ['solve', q], { encoding: 'utf8' }));

const attr = (app, name) => app.byId('chart-theta-p').getAttribute(name);
async function show(app, on = true) {
  const box = app.byId('theta-p-toggle');
  if ((await box.isChecked()) !== on) await box.click();
  await app.settle();
}

test('hidden, a V drag computes nothing; shown, it follows V', async () => {
  const app = await open('?ver=1');
  assert.equal(await app.byId('chart-theta-p').count(), 0, 'no canvas while hidden');
  await show(app);
  const first = Number(await attr(app, 'data-computes'));
  assert.ok(first >= 1);
  await show(app, false);
  for (const v of [6, 7, 8, 9]) await app.slide('V', v);
  await show(app);
  // One sweep on showing (V changed meanwhile), none for the four drags.
  assert.equal(Number(await attr(app, 'data-computes')), first + 1);
  assert.equal(await attr(app, 'data-v'), '9');
  // Shown: each V input reruns it, cheaply.
  await app.slide('V', 5);
  assert.equal(Number(await attr(app, 'data-computes')), first + 2);
  assert.equal(await attr(app, 'data-v'), '5');
  const ms = Number(await attr(app, 'data-ms'));
  assert.ok(ms >= 0 && ms < 50, `a sweep took ${ms} ms`);
});

test('each point is the θ of `dea solve` for that design; gaps named; current design marked', async () => {
  const app = await open('?ver=1');
  await show(app);
  assert.equal(await attr(app, 'data-key'), 'h_a0');
  const values = (await attr(app, 'data-values')).split(',');
  const thetas = (await attr(app, 'data-thetas')).split(',');
  assert.equal(values.length, 81);
  assert.equal(Number(await attr(app, 'data-points')), 81);
  assert.equal(values[0], '0.001');
  assert.equal(values[80], '5');
  // At 5 kV the thinnest layers are past pull-in: a named gap.
  assert.equal(thetas[0], 'gap');
  const gaps = app.byId('theta-p-gaps').locator('li');
  assert.ok((await gaps.count()) >= 1);
  assert.equal(await gaps.first().getAttribute('data-reason'), 'pull-in');
  assert.match(await gaps.first().textContent(), /^h_a0 = 0\.001–0\.0\d+ mm: the branch ends at .* pull-in$/);
  // Every fifth point against a cold `dea solve` (θ equal as numbers:
  // both shortest round-trip text).
  for (let i = 0; i < 81; i += 5) {
    const j = solve(`ver=1&h_a0=${values[i]}&V=5`);
    if (thetas[i] === 'gap') assert.equal(j.status, 'no_equilibrium', values[i]);
    else assert.equal(Number(thetas[i]), j.theta_deg, values[i]);
  }
  // The current design (h_a0 = 0.5 mm) carries the θ readout's value.
  const [p, t] = (await attr(app, 'data-current')).split(',');
  assert.equal(p, '0.5');
  assert.equal(Number(t), Number(await app.byId('theta-deg').getAttribute('data-value')));
});

test('another parameter: a linear range in exact decimals; the limits scene shows breakdown gaps', async () => {
  const app = await open('?ver=1');
  await show(app);
  await app.byId('theta-p-param').selectOption('l_opp');
  await app.settle();
  assert.equal(await attr(app, 'data-key'), 'l_opp');
  const values = (await attr(app, 'data-values')).split(',');
  // 10..200 mm in 81 points: 2.375 mm apart, each printed as its decimal.
  values.forEach((v, i) => assert.equal(v, String((10000 + 2375 * i) / 1000), `point ${i}`));
  const thetas = (await attr(app, 'data-thetas')).split(',');
  for (const i of [0, 40, 80]) {
    const j = solve(`ver=1&l_opp=${values[i]}&V=5`);
    assert.equal(Number(thetas[i]), j.theta_deg, values[i]);
  }
  const lim = await open('?ver=1&scene=limits&V=12');
  await show(lim);
  const reasons = await lim.byId('theta-p-gaps').locator('li').evaluateAll((ls) => ls.map((l) => l.dataset.reason));
  assert.ok(reasons.includes('breakdown'), reasons.join());
});

test('shown, and its parameter, are in the link (theta_p); a bad value is named', async () => {
  const app = await open('?ver=1');
  const param = () => app.page.evaluate(() => new URLSearchParams(location.search).get('theta_p'));
  assert.equal(await param(), null, 'hidden: not in the link');
  await show(app);
  await app.byId('theta-p-param').selectOption('l_opp');
  await app.settle();
  // The link is written after its debounce.
  await app.page.waitForFunction(() => new URLSearchParams(location.search).get('theta_p') === 'l_opp');
  const values = await attr(app, 'data-values');
  // The shared link opens with the chart shown against l_opp, the same points.
  const shared = await open(await app.page.evaluate(() => location.search));
  assert.equal(await shared.byId('theta-p-toggle').isChecked(), true);
  assert.equal(await shared.byId('theta-p-param').inputValue(), 'l_opp');
  assert.equal(await shared.byId('chart-theta-p').getAttribute('data-key'), 'l_opp');
  assert.equal(await shared.byId('chart-theta-p').getAttribute('data-values'), values);
  // Hidden again: out of the link; shown again: the same parameter.
  await show(app, false);
  await app.page.waitForFunction(() => !new URLSearchParams(location.search).has('theta_p'));
  await show(app);
  await app.page.waitForFunction(() => new URLSearchParams(location.search).get('theta_p') === 'l_opp');
  // A key the scene does not use falls back to h_a0; the drive is refused.
  const unused = await open('?ver=1&theta_p=E_b');
  assert.equal(await unused.byId('chart-theta-p').getAttribute('data-key'), 'h_a0', 'E_b is not in the si scene');
  // The same when the scene changes under it (this looped, freezing the
  // page, in a first version of the link key).
  const lim = await open('?ver=1&scene=limits&theta_p=E_b');
  assert.equal(await lim.byId('chart-theta-p').getAttribute('data-key'), 'E_b');
  await lim.byId('scene').selectOption('si');
  await lim.settle();
  assert.equal(await lim.byId('chart-theta-p').getAttribute('data-key'), 'h_a0');
  await lim.page.waitForFunction(() => new URLSearchParams(location.search).get('theta_p') === 'h_a0');
  const bad = await open('?ver=1&theta_p=V');
  const notices = (await bad.page.getByTestId('link-notice').allTextContents()).join(' ');
  assert.match(notices, /theta_p = V: V is the drive, held fixed by the chart; give a design key or `off`; kept off/);
  assert.equal(await bad.byId('chart-theta-p').count(), 0, 'hidden');
});

test('closed, the θ–p panel is one line across below the charts row, not an empty box beside the θ–V chart', async () => {
  const app = await open('?ver=1', { width: 1280, height: 900 });
  const box = (id) => app.byId(id).evaluate((e) => {
    const r = e.getBoundingClientRect();
    return { top: r.top, bottom: r.bottom, left: r.left, right: r.right, height: r.height };
  });
  const thetaV = await box('chart-theta-v');
  const energy = await box('chart-energy');
  const panel = await box('theta-p');
  // The energy chart sits beside the θ–V chart (the same row).
  assert.ok(Math.abs(energy.top - thetaV.top) < 80 && energy.left > thetaV.right, `energy beside θ–V: ${JSON.stringify({ thetaV, energy })}`);
  // The closed panel: below them, and a line or two tall.
  assert.ok(panel.top > energy.bottom, `closed θ–p below the row: ${JSON.stringify(panel)}`);
  assert.ok(panel.height < 120, `closed θ–p is ${panel.height} px tall`);
  assert.match(await app.text('theta-p-hint'), /81 values/);
  // Open, it takes its place beside the θ–V chart with its chart.
  await show(app);
  await app.inView('chart-theta-p');
  const open_ = await box('theta-p');
  // The θ–V chart's figure (its canvas carries the test id).
  const tv = await app.page.locator('#chart-theta-v').evaluate((e) => {
    const r = e.getBoundingClientRect();
    return { top: r.top, right: r.right };
  });
  assert.ok(open_.height > 250, `open θ–p is ${open_.height} px tall`);
  assert.ok(Math.abs(open_.top - tv.top) < 2 && open_.left > tv.right, `open θ–p beside θ–V: ${JSON.stringify({ open_, tv })}`);
});
