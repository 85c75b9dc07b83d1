// Browser tests (page side): the gripper scene shows F_tip, the
// force–angle chart and the blocked force (equal to `dea solve` and to the
// closed form); choosing a material preset changes the material fields,
// marks later edits as modified, and the link round-trips both; the
// materials overlay draws one curve per preset and is not recomputed for a
// change of V; a tip load at V = 0 bends the actuator backwards (finite
// negative θ). Any page error or console error, or NaN/inf on the page,
// fails a test.
import { test, before, after, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { pageSuite } from './harness.mjs';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const DEA = process.env.DEA_BIN ?? join(ROOT, 'target', 'release', 'dea');

const open = pageSuite({ before, after, afterEach, assert });

async function visible(app, id) {
  const el = app.byId(id);
  return (await el.count()) > 0 && (await el.first().isVisible());
}

async function value(app, id) {
  const v = await app.byId(id).getAttribute('data-value');
  assert.ok(v !== null, `${id} has a data-value`);
  const x = Number(v);
  assert.ok(Number.isFinite(x), `${id} data-value ${v} is a number`);
  return x;
}

async function urlMatching(app, re) {
  await app.page.waitForFunction((src) => new RegExp(src).test(location.href), re.source, { timeout: 3000 });
  return app.page.url();
}

/** The query of the page's link (from `?`). */
function query(url) {
  return url.slice(url.indexOf('?'));
}

/** Relative difference. */
const rel = (a, b) => Math.abs(a - b) / Math.abs(b);

/** The closed form of the blocked force, mN, from Table 2 units (kV, mm):
 *  F_b = 2 ε0 ε_r w_c0 V² (h_p0 + h_c0 + h_a0/2)/(h_a0 l_opp). */
function blockedClosedForm({ V, eps_r = 3.21, w_c0 = 20, h_p0 = 0.5, h_c0 = 0.5, h_a0 = 0.5, l_opp = 60 }) {
  const EPS0 = 8.85e-12; // Supplementary Table 2, as the model uses
  const mm = 1e-3;
  const v = V * 1e3;
  return (
    ((2 * EPS0 * eps_r * w_c0 * mm * v * v * (h_p0 * mm + h_c0 * mm + (h_a0 * mm) / 2)) /
      (h_a0 * mm * l_opp * mm)) *
    1e3
  );
}

test('gripper: F_tip, the force chart and the blocked force (= dea solve = closed form)', async () => {
  // rho_e = rho_opp = 997 kg/m³: the laminate is neutrally buoyant in
  // water, its weight is exactly zero, so the closed form (which has no
  // weight term) applies exactly.
  const q = '?ver=1&scene=gripper&rho_e=997&rho_opp=997&F_tip=10';
  const app = await open(q);
  for (const id of ['param-F_tip', 'chart-force', 'blocked-force', 'choice-medium', 'param-rho_e']) {
    assert.ok(await visible(app, id), `${id} shown in the gripper scene`);
  }
  for (const V of [5, 3.3, 7.25]) {
    await app.type('V', String(V));
    const fb = await value(app, 'blocked-force');
    // 1e-9: the model evaluates F′(0) and P′(0) with dual numbers, the
    // closed form in a different order: both are rounding (~1e-15) apart.
    assert.ok(rel(fb, blockedClosedForm({ V })) < 1e-9, `V=${V}: ${fb} vs ${blockedClosedForm({ V })}`);
    assert.match(await app.text('blocked-force'), /mN/);
  }
  // The default gripper (weight on, underwater) against the CLI.
  const g = await open('?ver=1&scene=gripper&F_tip=10&V=6');
  const cli = JSON.parse(execFileSync(DEA, ['solve', 'ver=1&scene=gripper&F_tip=10&V=6'], { encoding: 'utf8' }));
  const fb = await value(g, 'blocked-force');
  assert.ok(Number.isFinite(cli.blocked_force_mN));
  assert.ok(rel(fb, cli.blocked_force_mN) < 1e-9, `page ${fb} vs dea solve ${cli.blocked_force_mN}`);
  // The force chart: a curve, and the current state (F_tip, θ) marked.
  const chart = g.byId('chart-force');
  assert.ok(Number(await chart.getAttribute('data-points')) > 10);
  const [f, t] = (await chart.getAttribute('data-current')).split(',').map(Number);
  assert.equal(f, 10);
  assert.ok(Math.abs(t - (await value(g, 'theta-deg'))) < 1e-9, 'marker at the readout θ');
  const before = await g.pixels('chart-force');
  await g.type('F_tip', '40');
  assert.notEqual(await g.pixels('chart-force'), before, 'a new load redraws the chart');
  // Teaching panel: θ underwater and in air, both finite; the bare
  // laminate is heavier than air, so in air it bends less.
  const water = await value(g, 'theta-water');
  const air = await value(g, 'theta-air');
  assert.ok(air < water, `in air ${air}° < underwater ${water}°`);
  // Said in words, with the size of the change (not "changes by -158°").
  assert.match(await g.text('teach-weight-diff'), /θ is [\d.]+° smaller than underwater\.$/);
  assert.ok(Math.abs((await value(g, 'theta-deg')) - water) < 1e-9, 'the scene is underwater');
  // Outside the gripper scene none of it shows.
  await g.byId('scene').selectOption('si');
  await g.settle();
  for (const id of ['param-F_tip', 'chart-force', 'blocked-force', 'teach-weight']) {
    assert.equal(await visible(g, id), false, `${id} hidden in the SI scene`);
  }
});

test('a preset changes the material fields, edits mark it modified, the link round-trips both', async () => {
  const app = await open('?ver=1&scene=materials');
  const pick = app.byId('material');
  assert.equal(await pick.getAttribute('data-key'), 'vhb4905');
  assert.equal(await pick.getAttribute('data-modified'), '0');
  assert.equal(await app.byId('choice-model').inputValue(), 'yeoh');
  assert.ok(await visible(app, 'param-c1'));
  assert.equal(await visible(app, 'param-mu'), false, 'mu is not used by Yeoh');
  // VHB 4910: the Gent model, μ and J_m; ε_r 4.7 (materials.rs).
  await pick.selectOption({ label: 'VHB 4910' });
  await app.settle();
  assert.equal(await pick.getAttribute('data-key'), 'vhb4910');
  assert.equal(await app.byId('choice-model').inputValue(), 'gent');
  assert.equal(await app.byId('param-eps_r').inputValue(), '4.7');
  assert.equal(await app.byId('param-mu').inputValue(), '0.045');
  assert.equal(await app.byId('param-Jm').inputValue(), '120');
  assert.equal(await visible(app, 'param-c1'), false, 'c1 is not used by Gent');
  assert.equal(await pick.getAttribute('data-modified'), '0');
  let url = await urlMatching(app, /material=vhb4910/);
  assert.ok(!/eps_r=/.test(url), `the preset's own values are not repeated: ${url}`);
  // An edit of a preset value: "(modified)".
  await app.type('eps_r', '4.5');
  assert.equal(await pick.getAttribute('data-modified'), '1');
  assert.match(await pick.locator('option:checked').textContent(), /VHB 4910 \(modified\)/);
  url = await urlMatching(app, /material=vhb4910.*eps_r=4\.5/);
  // Restore puts the preset's own values back (re-choosing the same
  // option fires no change event).
  assert.ok(await visible(app, 'material-restore'));
  // The link restores preset, override and marker.
  const back = await open(query(url));
  assert.equal(await back.byId('material').getAttribute('data-key'), 'vhb4910');
  assert.equal(await back.byId('material').getAttribute('data-modified'), '1');
  assert.equal(await back.byId('param-eps_r').inputValue(), '4.5');
  assert.equal(await back.byId('param-mu').inputValue(), '0.045');
  assert.equal(await back.byId('choice-model').inputValue(), 'gent');
  assert.equal(await value(back, 'theta-deg'), await value(app, 'theta-deg'));
  // A model choice shows its own constants only.
  await back.byId('choice-model').selectOption('mooney_rivlin');
  await back.settle();
  assert.ok(await visible(back, 'param-c10'));
  assert.ok(await visible(back, 'param-c01'));
  assert.equal(await visible(back, 'param-mu'), false);
  assert.equal(await back.byId('material').getAttribute('data-modified'), '1');
  await urlMatching(back, /model=mooney_rivlin/);
  await back.byId('material-restore').click();
  await back.settle();
  assert.equal(await back.byId('material').getAttribute('data-modified'), '0');
  assert.equal(await back.byId('choice-model').inputValue(), 'gent');
  assert.equal(await back.byId('param-eps_r').inputValue(), '4.7');
  assert.equal(await visible(back, 'material-restore'), false);
});

test('the materials overlay draws one curve per preset, once per design (not per V)', async () => {
  const app = await open('?ver=1&scene=materials');
  const presets = await app.byId('material').locator('option').count();
  assert.ok(presets >= 4, 'VHB 4905, VHB 4910 and at least two silicones');
  const chart = app.byId('chart-materials');
  assert.ok(await visible(app, 'chart-materials'));
  assert.equal(Number(await chart.getAttribute('data-curves')), presets);
  assert.equal(await app.byId('materials-legend').locator('li').count(), presets);
  const computes = await chart.getAttribute('data-computes');
  // Every preset's limits and sweep, once per design: it must not stall
  // the page (2-core machine, release build; measured ~tens of ms).
  const ms = Number(await chart.getAttribute('data-ms'));
  assert.ok(Number.isFinite(ms) && ms < 1000, `overlay took ${ms} ms`);
  const pixels = await app.pixels('chart-materials');
  await app.slide('V', 3);
  await app.slide('V', 7);
  assert.equal(await chart.getAttribute('data-computes'), computes, 'a change of V does not recompute it');
  assert.equal(await app.pixels('chart-materials'), pixels, 'nor redraw it');
  await app.type('h_a0', '0.3');
  assert.notEqual(await chart.getAttribute('data-computes'), computes, 'a new geometry does');
  assert.equal(Number(await chart.getAttribute('data-curves')), presets);
  assert.notEqual(await app.pixels('chart-materials'), pixels);
});

test('a tip load at V = 0 bends it backwards: finite negative θ on the readout, chart and shape', async () => {
  const app = await open('?ver=1&scene=gripper&V=0&F_tip=5');
  const theta = await value(app, 'theta-deg');
  assert.ok(theta < 0, `θ = ${theta}° < 0 under a load at V = 0`);
  assert.match(await app.text('theta-deg'), /^-\d/);
  assert.match(await app.text('shape-note'), /backwards/);
  // The θ–V marker sits on the chart (not off-scale): the axis goes below 0.
  const cy = Number(await app.byId('theta-v-ring').getAttribute('cy'));
  assert.ok(cy > 0, 'the current state is on the θ–V chart');
  assert.equal(await app.byId('theta-v-offscale').textContent(), '');
  // The force chart marks the same state.
  const [f, t] = (await app.byId('chart-force').getAttribute('data-current')).split(',').map(Number);
  assert.equal(f, 5);
  assert.ok(Math.abs(t - theta) < 1e-9);
  // At V = 0 the blocked force is zero (weight aside: q·l/3, tiny underwater).
  assert.ok(Math.abs(await value(app, 'blocked-force')) < 1, 'blocked force ≈ 0 mN at V = 0');
});
