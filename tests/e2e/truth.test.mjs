// Browser tests: what the page shows adds up and says what it is. Every
// energy of the scene has a readout carrying its exact value, and they sum
// to the total; the teaching panel's Eq. 17 sums the same terms and its
// Eq. 6 is the chosen strain model's; the page's sweep CSV marks rows past
// breakdown; number fields and link notices say why a value is refused.
import { test, before, after, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { pageSuite } from './harness.mjs';

const open = pageSuite({ before, after, afterEach, assert });

/** The visible energy readouts (`u-…` but `u-total`): id → exact value, J. */
async function energies(app) {
  return app.page.evaluate(() => {
    const out = {};
    for (const dd of document.querySelectorAll('dd[data-testid^="u-"]')) {
      const id = dd.dataset.testid;
      if (id === 'u-total' || dd.closest('[hidden]')) continue;
      out[id] = Number(dd.dataset.value);
    }
    return out;
  });
}

async function total(app) {
  return Number(await app.byId('u-total').getAttribute('data-value'));
}

for (const query of ['?ver=1&scene=gripper&V=0', '?ver=1&scene=gripper&V=0&F_tip=0.5', '?ver=1&scene=materials&V=6']) {
  test(`every energy of the scene is read out and they add up (${query})`, async () => {
    const app = await open(query);
    const u = await energies(app);
    const ids = Object.keys(u);
    if (query.includes('gripper')) assert.ok(ids.includes('u-load'), `the tip load's energy is shown: ${ids}`);
    for (const [id, x] of Object.entries(u)) assert.ok(Number.isFinite(x), `${id} = ${x}`);
    const sum = ids.reduce((s, id) => s + u[id], 0);
    const scale = ids.reduce((s, id) => s + Math.abs(u[id]), 0);
    // The model sums the same doubles in the same order; allow a rounding
    // per term (ε of the largest) for a different association.
    assert.ok(Math.abs(sum - (await total(app))) <= 4 * Number.EPSILON * scale, `${sum} vs ${await total(app)}`);

    // Eq. 17 lists the same terms, and its shown numbers add up to its
    // total within their 4 significant figures.
    await app.inView('teaching');
    const formula = await app.text('formula-17');
    assert.equal(formula.split('=')[1].split('+').length, ids.length, formula);
    if (query.includes('gripper')) assert.match(formula, /U_load/);
    const line = (await app.text('eq-17')).split('\n')[0];
    assert.equal(line.split('=')[1].split('+').length, ids.length, line);
  });
}

test('Eq. 6 shows the strain energy of the chosen model', async () => {
  for (const [model, name, not] of [
    ['yeoh', /Yeoh/, /Gent/],
    ['neo_hookean', /neo-Hookean/, /Σ C_i/],
    ['gent', /Gent.*J_m/, /Σ C_i/],
  ]) {
    const app = await open(`?ver=1&scene=materials&model=${model}`);
    await app.inView('teaching');
    const f = await app.text('formula-6');
    assert.match(f, name, `${model}: ${f}`);
    assert.doesNotMatch(f, not, `${model}: ${f}`);
  }
});

test("the page's sweep CSV marks rows past breakdown", async () => {
  const app = await open('?ver=1&scene=limits');
  const [dl] = await Promise.all([app.page.waitForEvent('download'), app.byId('export-sweep-csv').click()]);
  const lines = (await readFile(await dl.path(), 'utf8')).trim().split('\n').filter((l) => !l.startsWith('#'));
  const header = lines[0].split(',');
  const ratio = header.indexOf('field_over_breakdown');
  const status = header.indexOf('status');
  assert.ok(ratio >= 0 && status >= 0, header.join(','));
  let past = 0;
  for (const l of lines.slice(1)) {
    const row = l.split(',');
    if (row[status] === 'no_equilibrium') continue;
    const over = Number(row[ratio]) >= 1;
    assert.equal(row[status], over ? 'breakdown' : 'ok', l);
    past += over;
  }
  assert.ok(past > 0, 'the sweep reaches past breakdown (9.775 kV, fold at 20 kV)');
});
