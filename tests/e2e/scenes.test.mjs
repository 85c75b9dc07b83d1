// Browser tests (page side): the scene picker shows and hides
// the right controls, readouts and charts; the link round-trips the scene
// and its settings; the breakdown marker sits at the readout's voltage;
// past the limit the status warns; a change of V does not rerun the θ–V
// sweep (data-sweeps). Any page error or console error fails a test.
import { test, before, after, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { pageSuite } from './harness.mjs';

const open = pageSuite({ before, after, afterEach, assert });

const LIMIT_IDS = ['v-breakdown', 'pull-in', 'release', 'limit'];

/** Whether an element with this test id is on the page and visible. */
async function visible(app, id) {
  const el = app.byId(id);
  return (await el.count()) > 0 && (await el.first().isVisible());
}

/** Waits for the (debounced) link to match `re`; returns it. */
async function urlMatching(app, re) {
  await app.page.waitForFunction((src) => new RegExp(src).test(location.href), re.source, { timeout: 3000 });
  return app.page.url();
}

async function pick(app, key) {
  await app.byId('scene').selectOption(key);
  await app.settle();
}

/** The exact number a readout carries. */
async function value(app, id) {
  const v = await app.byId(id).getAttribute('data-value');
  assert.ok(v !== null, `${id} has a data-value`);
  const x = Number(v);
  assert.ok(Number.isFinite(x), `${id} data-value ${v} is a number`);
  return x;
}

test('the SI scene shows no limits; the limits scene shows them; the picker keeps shared values', async () => {
  const app = await open();
  assert.equal(await app.byId('scene').inputValue(), 'si');
  assert.match(await app.text('scene-about'), /three energy terms/);
  for (const id of ['param-E_b', 'param-E_b_exp', ...LIMIT_IDS, 'limit-summary', 'teach-stability']) {
    assert.equal(await visible(app, id), false, `${id} hidden in the SI scene`);
  }
  for (const id of ['chart-theta-v', 'chart-energy', 'chart-shape', 'param-h_a0', 'param-c1']) {
    assert.ok(await visible(app, id), `${id} shown in the SI scene`);
  }
  assert.equal(await app.byId('breakdown-mark').getAttribute('display'), 'none');

  // A value the scenes share survives the switch.
  await app.type('h_a0', '0.45');
  await pick(app, 'limits');
  await urlMatching(app, /[?&]scene=limits(&|$)/);
  assert.equal(await app.byId('param-h_a0').inputValue(), '0.45');
  assert.match(await app.text('scene-about'), /breakdown/);
  for (const id of ['param-E_b', 'param-E_b_exp', ...LIMIT_IDS, 'limit-summary', 'teach-stability']) {
    assert.ok(await visible(app, id), `${id} shown in the limits scene`);
  }
  for (const id of ['chart-theta-v', 'chart-energy', 'chart-shape']) {
    assert.ok(await visible(app, id), `${id} shown in the limits scene`);
  }
  assert.ok(await app.byId('effect-breakdown').isChecked());
  assert.ok(await app.byId('effect-stability').isChecked());
  for (const id of LIMIT_IDS) await value(app, id);
  // The sentence says what limits the design, with its numbers.
  const summary = await app.text('limit-summary');
  assert.match(summary, /^Limited by (breakdown|pull-in) at \d+(\.\d+)? kV, θ = \d+(\.\d+)?°\.$/);
  const limit = await value(app, 'limit');
  const by = await app.byId('limit-summary').getAttribute('data-limited-by');
  const expected = by === 'breakdown' ? await value(app, 'v-breakdown') : await value(app, 'pull-in');
  assert.equal(limit, expected, 'the limit is the lower of breakdown and pull-in');
  assert.equal(limit, Math.min(await value(app, 'v-breakdown'), await value(app, 'pull-in')));
  // The teaching text has the current numbers.
  const teach = await app.text('teach-stability');
  assert.match(teach, /Pull-in\./);
  assert.match(teach, /Snap-through\./);
  assert.ok(teach.includes((await app.text('pull-in')).split(' ')[0]), 'pull-in voltage in the teaching text');

  // Back to SI: the limits go, the shared value stays.
  await pick(app, 'si');
  assert.equal(await app.byId('param-h_a0').inputValue(), '0.45');
  for (const id of ['param-E_b', ...LIMIT_IDS, 'teach-stability']) {
    assert.equal(await visible(app, id), false, `${id} hidden again`);
  }
  await urlMatching(app, /^[^#]*\?(?![^#]*scene=)[^#]*h_a0=0\.45/);
});

test('a checkbox edit makes the scene custom, and shows only the enabled effects', async () => {
  const app = await open('?ver=1&scene=limits');
  await app.byId('effect-stability').setChecked(false);
  await app.settle();
  assert.equal(await app.byId('scene').inputValue(), 'custom');
  await urlMatching(app, /effects=strain(%2C|,)electric(%2C|,)bending(%2C|,)breakdown(&|$)/);
  assert.ok(await visible(app, 'v-breakdown'));
  assert.ok(await visible(app, 'limit'));
  assert.equal(await visible(app, 'pull-in'), false, 'no pull-in readout without stability');
  assert.equal(await visible(app, 'release'), false, 'no release readout without stability');
  assert.equal(await visible(app, 'teach-stability'), false);
  assert.equal(await app.byId('jump-snap').getAttribute('display'), 'none');
  assert.ok(await visible(app, 'param-E_b'));
  // An effect's settings go with it: strain owns the Yeoh constants.
  await app.byId('effect-strain').setChecked(false);
  await app.settle();
  assert.equal(await visible(app, 'param-c1'), false, 'c1 hidden without strain');
  assert.ok(await visible(app, 'param-h_a0'), 'geometry stays');
  assert.equal(await visible(app, 'u-strain'), false, 'no U_strain readout without strain');
  assert.ok(await visible(app, 'u-electric'));
  await app.byId('effect-breakdown').setChecked(false);
  await app.settle();
  assert.equal(await visible(app, 'param-E_b'), false, 'E_b hidden without breakdown');
  assert.equal(await visible(app, 'limits'), false, 'no limits section without breakdown or stability');
  // Choosing "custom" in the picker keeps the effects as they are.
  await pick(app, 'limits');
  await pick(app, 'custom');
  assert.ok(await app.byId('effect-stability').isChecked());
  assert.ok(await app.byId('effect-breakdown').isChecked());
  assert.ok(await visible(app, 'pull-in'));
});

test('the link round-trips the scene and its settings', async () => {
  const app = await open('?ver=1&scene=limits&E_b=30&E_b_exp=1');
  assert.equal(await app.byId('scene').inputValue(), 'limits');
  assert.equal(await app.byId('param-E_b').inputValue(), '30');
  assert.equal(await app.byId('param-E_b_exp').inputValue(), '1');
  // n = 1: the nominal field reaches E_b at V = E_b·h_a0 (30 V/µm × 0.5 mm).
  const vb = await value(app, 'v-breakdown');
  assert.ok(Math.abs(vb - 15) <= 1e-9 * 15, `V_breakdown ${vb} = E_b·h_a0 = 15 kV`);
  await app.type('E_b', '25');
  await app.type('E_b_exp', '0.5');
  await urlMatching(app, /[?&]E_b=25(&|$)/);
  const url = await urlMatching(app, /[?&]E_b_exp=0\.5(&|$)/);
  assert.match(url, /[?&]scene=limits(&|$)/);
  const vb2 = await value(app, 'v-breakdown');
  const summary = await app.text('limit-summary');

  const again = await open(url.slice(open.base().length));
  assert.equal(await again.byId('scene').inputValue(), 'limits');
  assert.equal(await again.byId('param-E_b').inputValue(), '25');
  assert.equal(await again.byId('param-E_b_exp').inputValue(), '0.5');
  assert.equal(await value(again, 'v-breakdown'), vb2, 'same V_breakdown, digit for digit');
  assert.equal(await again.text('limit-summary'), summary);

  // A custom scene round-trips through effects=.
  const custom = await open('?ver=1&effects=strain,electric,bending,breakdown&E_b=40');
  assert.equal(await custom.byId('scene').inputValue(), 'custom');
  assert.equal(await custom.byId('param-E_b').inputValue(), '40');
  assert.ok(await visible(custom, 'v-breakdown'));
  assert.equal(await visible(custom, 'release'), false);
});

test('the breakdown marker sits at the readout voltage, and the status warns past the limit', async () => {
  const app = await open('?ver=1&scene=limits');
  const vb = await value(app, 'v-breakdown');
  const mark = app.byId('breakdown-mark');
  assert.equal(await mark.getAttribute('display'), 'inline');
  assert.equal(Number(await mark.getAttribute('data-v')), vb);
  // The chart's plotting area (device px, the overlay's viewBox units) and
  // its linear V axis, 0 to V_max.
  const labels = JSON.parse(await app.byId('chart-theta-v').getAttribute('data-labels'));
  const [x0, , x1] = labels.plot;
  const vmax = Number(await app.byId('param-V_max').inputValue());
  assert.ok(vb < vmax, 'breakdown inside the chart');
  const want = x0 + ((x1 - x0) * vb) / vmax;
  const x = Number(await app.byId('breakdown-line').getAttribute('x1'));
  assert.ok(Math.abs(x - want) <= 1.5, `breakdown line at x=${x}, the axis puts ${vb} kV at ${want}`);
  // The shade runs from the line to the right edge of the plot.
  const shade = app.byId('breakdown-shade');
  assert.equal(Number(await shade.getAttribute('x')), x);
  assert.equal(Number(await shade.getAttribute('x')) + Number(await shade.getAttribute('width')), x1);
  // The overlay's pixels are the canvas's: same viewBox as the marker layer.
  assert.equal(
    await app.byId('chart-theta-v-limits').getAttribute('viewBox'),
    await app.byId('chart-theta-v-marker').getAttribute('viewBox'),
  );
  // With stability, the jumps are drawn and the note gives their numbers.
  // The automatic axis stops above the limit, below
  // the loop: set the θ range, as the note tells a user to, to see it.
  assert.match(await app.text('theta-v-limits-note'), /type 20000 in “θ axis to”/);
  await app.byId('theta-max').fill('20000');
  await app.settle();
  assert.equal(JSON.parse(await app.byId('chart-theta-v').getAttribute('data-window')).theta[1], 20000);
  assert.equal(await app.byId('jump-snap').getAttribute('display'), 'inline');
  assert.equal(await app.byId('jump-return').getAttribute('display'), 'inline');
  assert.match(await app.text('theta-v-limits-note'), /pull-in .* jumps from \d+° to \d+°/);
  // The snapped branch, followed down to release, is drawn (dashed).
  assert.ok(Number(await app.byId('upper-branch').getAttribute('data-points')) > 2, 'snapped branch has points');
  assert.ok((await app.byId('upper-branch').getAttribute('points')).split(' ').length > 2);

  // Below the limit the status is calm; at or past it, it warns.
  const status = app.byId('status');
  assert.equal(await status.getAttribute('data-past-limit'), null);
  const limit = await value(app, 'limit');
  await app.type('V', String(Math.ceil(limit * 100) / 100));
  assert.equal(await status.getAttribute('data-past-limit'), '1');
  assert.match(await status.getAttribute('class'), /\bwarn\b/);
  assert.match(await app.text('status'), /past the limit: the design is limited by/);
  await app.type('V', String(Math.floor(limit * 0.9 * 100) / 100));
  assert.equal(await status.getAttribute('data-past-limit'), null);
});

test('a change of V does not rerun the θ–V sweep (data-sweeps), a change of design does', async () => {
  for (const query of ['', '?ver=1&scene=limits']) {
    const app = await open(query);
    const canvas = app.byId('chart-theta-v');
    const before = await canvas.getAttribute('data-sweeps');
    assert.match(before ?? '', /^\d+$/, 'data-sweeps is a count');
    const theta0 = await app.theta();
    for (const v of [2, 3.5, 7, 9, 4]) await app.slide('V', v);
    assert.notEqual(await app.theta(), theta0, 'V moved the state');
    assert.equal(await canvas.getAttribute('data-sweeps'), before, `no sweep for a V change (${query || 'si'})`);
    await app.type('h_a0', '0.4');
    assert.ok(
      Number(await canvas.getAttribute('data-sweeps')) > Number(before),
      'a design change reruns the sweep (the counter is live)',
    );
  }
});
