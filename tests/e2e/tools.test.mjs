// Browser tests of the design tools on the page:
// the tornado and Table 1 charts draw, and hold the numbers the CLI prints
// (`dea sensitivity`, `dea table1`); a target θ or tip displacement shows
// the voltage `dea inverse` prints for the page's own link, and marks it
// on the θ–V chart; a target past the fold (or above breakdown) shows the
// refusal; the ±σ band draws when toggled on and is not recomputed when
// only V moves. Any page error or console error, or NaN/inf on the page,
// fails a test (pageSuite).
import { test, before, after, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { pageSuite } from './harness.mjs';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const DEA = process.env.DEA_BIN ?? join(ROOT, 'target', 'release', 'dea');

const open = pageSuite({ before, after, afterEach, assert });

/** `dea <cmd> <query>` as JSON. */
function dea(cmd, query) {
  return JSON.parse(execFileSync(DEA, [cmd, query], { encoding: 'utf8' }));
}

/** The page's link as a query string (without '?'). */
function linkQuery(app) {
  return new URL(app.page.url()).search.slice(1);
}

/** Share of a canvas's pixels that are not white (0 for a blank canvas). */
const inked = (app, id) => app.inked(id, 235);

/** Opens the tornado and Table 1 sections (closed by default: they
 *  compute nothing until opened) and waits for the frame. */
async function openSections(app) {
  for (const id of ['sensitivity-details', 'table1-details']) {
    const open = await app.byId(id).evaluate((d) => d.open);
    if (!open) await app.byId(id).locator('summary').click();
  }
  await app.settle();
}

/** Types into a tools field (fires `input`) and waits for the frame. */
async function typeInto(app, id, text) {
  await app.byId(id).fill(text);
  await app.settle();
}

test('the tornado and Table 1 charts draw, with the CLI\'s numbers', async () => {
  const app = await open('?ver=1&V=5');
  // Closed on load: nothing drawn, nothing computed.
  assert.equal(await app.byId('chart-tornado').count(), 0, 'no tornado while closed');
  await openSections(app);
  for (const id of ['chart-tornado', 'chart-table1']) {
    await app.page.waitForFunction((i) => document.querySelector(`[data-testid="${i}"]`)?.width > 0, id);
    // Axes, labels and bars: far more than a few stray pixels (a blank
    // canvas is 0; the default drawings ink ~10 %).
    const share = await inked(app, id);
    assert.ok(share > 0.02, `${id} is drawn (${(share * 100).toFixed(1)} % inked)`);
  }
  const share0 = await inked(app, 'chart-tornado');
  const q = linkQuery(app);
  // Tornado: every bar is `dea sensitivity`'s relative value, from the same
  // function with the same inputs (so equal to the last bit), sorted by size.
  // data-bars: [key, value] pairs in drawing order, top first.
  const bars = JSON.parse(await app.byId('chart-tornado').getAttribute('data-bars'));
  const cli = dea('sensitivity', q);
  assert.deepEqual(bars.map((b) => b[0]).sort(), Object.keys(cli.relative).sort());
  for (const [k, v] of bars) assert.equal(v, cli.relative[k], `∂ln θ/∂ln ${k}`);
  const mags = bars.map((b) => Math.abs(b[1]));
  assert.ok(mags.every((m, i) => i === 0 || mags[i - 1] >= m), 'sorted by magnitude');
  const sigma = Number(await app.byId('theta-sigma').getAttribute('data-value'));
  assert.equal(sigma, cli.sigma_theta_deg, 'σ_θ as dea sensitivity prints it');
  // The numbers as a file: dea sensitivity's object, plus the design link.
  const [dl] = await Promise.all([app.page.waitForEvent('download'), app.byId('sensitivity-json').click()]);
  assert.equal(dl.suggestedFilename(), 'dea-sensitivity.json');
  const saved = JSON.parse(readFileSync(await dl.path(), 'utf8'));
  assert.equal(saved.design, await app.page.evaluate(() => location.href), 'the file names its design');
  delete saved.design;
  assert.deepEqual(saved, cli, 'the download is what dea sensitivity prints');
  // Table 1: this design's θ at its limit voltage is dea table1's last row.
  const rows = dea('table1', q).rows;
  const mine = Number(await app.byId('chart-table1').getAttribute('data-this'));
  assert.equal(rows.length, 10);
  assert.equal(mine, rows[9].bending_angle_deg, 'θ at the limit voltage = dea table1');
  // Past pull-in (20.05 kV) there is no state: no bars, said in words,
  // not the last state's bars left standing.
  await app.slide('V', 25);
  assert.equal(await app.byId('chart-tornado').getAttribute('data-bars'), '[]');
  assert.match(await app.text('theta-sigma'), /^No equilibrium at this voltage/);
  assert.ok((await inked(app, 'chart-tornado')) < share0 / 5, 'the bars are gone');
});

test('a target θ shows dea inverse\'s voltage and marks it on the θ–V chart', async () => {
  const app = await open('?ver=1&V=5');
  await typeInto(app, 'target-theta', '90');
  const v = Number(await app.byId('target-v').getAttribute('data-value'));
  const cli = dea('inverse', `theta_deg=90&${linkQuery(app)}`);
  assert.equal(cli.status, 'ok');
  // The same function on the same inputs: equal to the last bit.
  assert.equal(v, cli.V_kV, `page ${v} kV vs dea inverse ${cli.V_kV} kV`);
  assert.match(await app.text('target-v'), /^V = 7\.22\d+ kV/);
  const mark = app.byId('theta-v-target');
  assert.equal(await mark.getAttribute('display'), 'inline');
  assert.equal(Number(await mark.getAttribute('data-v')), v);
  // Moving V does not move the target's mark or its voltage.
  const before = await mark.innerHTML();
  await app.slide('V', 3);
  assert.equal(await mark.innerHTML(), before);
  assert.equal(Number(await app.byId('target-v').getAttribute('data-value')), v);
  // The tip target, the same way.
  await typeInto(app, 'target-tip', '20');
  const tip = Number(await app.byId('target-tip-v').getAttribute('data-value'));
  const cliTip = dea('inverse', `tip_mm=20&${linkQuery(app)}`);
  // The tip's distance takes cos and sin, which in wasm come from Rust's
  // libm and natively from the system's: they may differ in the last bit,
  // and the θ solved from them by a few ulps (2 ulps seen). 1e-14 allows that.
  assert.ok(Math.abs(tip - cliTip.V_kV) <= 1e-14 * cliTip.V_kV, `tip: page ${tip} vs dea inverse ${cliTip.V_kV}`);
  // Clearing a target removes its mark; text that is not a number is
  // flagged and not applied.
  await typeInto(app, 'target-theta', '');
  assert.equal(await mark.getAttribute('display'), 'none');
  await typeInto(app, 'target-theta', '9x');
  assert.equal(await app.byId('target-theta').getAttribute('aria-invalid'), 'true');
  assert.ok(await app.byId('error-target-theta').isVisible());
});

test('a target past the fold, or above breakdown, shows the refusal', async () => {
  const app = await open('?ver=1&V=5');
  await typeInto(app, 'target-theta', '5000');
  const out = app.byId('target-v');
  const cli = dea('inverse', `theta_deg=5000&${linkQuery(app)}`);
  assert.equal(cli.reason, 'pull_in');
  assert.equal(await out.getAttribute('data-reason'), 'pull_in');
  assert.equal(await out.getAttribute('data-value'), null, 'no voltage shown as an answer');
  assert.match(await app.text('target-v'), /^Impossible: past the fold/);
  assert.equal(await app.byId('theta-v-target').getAttribute('display'), 'none');
  // In the limits scene, 200° needs more than breakdown (docs/cli.md, `dea inverse`: 10.30 > 9.77 kV).
  const lim = await open('?ver=1&V=5&scene=limits');
  await typeInto(lim, 'target-theta', '200');
  const cliB = dea('inverse', `theta_deg=200&${linkQuery(lim)}`);
  assert.equal(cliB.reason, 'breakdown');
  assert.equal(await lim.byId('target-v').getAttribute('data-reason'), 'breakdown');
  assert.match(await lim.text('target-v'), /needs 10\.3\d* kV, breakdown at 9\.77\d* kV/);
});

test('the ±σ band draws when toggled on, once per design, not per V', async () => {
  const app = await open('?ver=1&V=5');
  const band = app.byId('theta-v-band');
  const note = app.byId('band-note');
  assert.equal(await band.getAttribute('points'), '', 'off by default: nothing drawn');
  assert.equal(await note.getAttribute('data-computes'), '0', 'off by default: nothing computed');
  // The stated uncertainties are the model's defaults.
  const text = await app.text('band-note');
  for (const s of ['±10 %: c1, c2, c3, Y', '±5 %: h_p0, h_c0, h_a0, eps_r', '±2 %: l_opp, w_c0, w_m0', '±1 %: V']) {
    assert.ok(text.includes(s), `states "${s}"`);
  }
  await app.byId('band-toggle').check();
  await app.settle();
  const n = Number(await band.getAttribute('data-points'));
  assert.ok(n >= 20, `the band's outline has ${n} points`);
  assert.equal(await note.getAttribute('data-computes'), '1');
  // The band encloses the current state: the ring's x lies within it.
  const [xs, ring] = await Promise.all([
    band.evaluate((p) => p.getAttribute('points').trim().split(/\s+/).map((s) => Number(s.split(',')[0]))),
    app.byId('theta-v-ring').getAttribute('cx'),
  ]);
  assert.ok(Math.min(...xs) <= Number(ring) && Number(ring) <= Math.max(...xs));
  const drawn = await band.getAttribute('points');
  await app.slide('V', 7);
  await app.slide('V', 4);
  assert.equal(await note.getAttribute('data-computes'), '1', 'a change of V does not recompute the band');
  assert.equal(await band.getAttribute('points'), drawn, 'nor moves it');
  // A design change does.
  await app.slide('h_a0', 0.4);
  assert.equal(await note.getAttribute('data-computes'), '2');
  await app.byId('band-toggle').uncheck();
  await app.settle();
  assert.equal(await band.getAttribute('points'), '', 'off: not drawn');
});
