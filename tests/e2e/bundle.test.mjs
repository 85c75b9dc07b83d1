// Browser tests of the split page (scripts/build-web.sh, src/ui/later.rs):
// the first download is the designer's module alone, each panel comes in
// a chunk of its own after it, and a chunk that does not arrive costs
// only its panel. Any other page error or console error, or NaN/inf on
// the page, fails a test (pageSuite).
import { test, before, after, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { pageSuite } from './harness.mjs';

const open = pageSuite({ before, after, afterEach, assert });

// The split points in src/ui/mod.rs, one chunk each.
const PANELS = [
  'accuracy_panel', 'export_panel', 'dynamics_panel', 'tools_panel', 'compare_panel',
  'fit_panel', 'map_panel', 'teaching_panel', 'weight_lesson', 'stability_lesson',
];

/** The page's wasm fetches: [file name, start, end] in ms. */
async function wasmFetches(app) {
  return app.page.evaluate(() => performance.getEntriesByType('resource')
    .filter((e) => new URL(e.name).pathname.endsWith('.wasm'))
    .map((e) => [new URL(e.name).pathname.split('/').pop(), e.startTime, e.responseEnd]));
}

test('the first download is the designer alone; each panel is fetched as a chunk of its own after it', async () => {
  const app = await open('?scene=dynamics');
  const fetches = await wasmFetches(app);
  const main = fetches.find(([f]) => f === 'dea-web_bg.wasm');
  assert.ok(main, `the designer's module is fetched: ${JSON.stringify(fetches)}`);
  for (const p of PANELS) {
    const chunk = fetches.find(([f]) => f === `split_${p}.wasm`);
    assert.ok(chunk, `${p}: its chunk is fetched (${fetches.map(([f]) => f).join(', ')})`);
    // A chunk's fetch starts once the designer's module has arrived and
    // run: it is not part of the first download.
    assert.ok(chunk[1] >= main[2], `${p}: fetched at ${chunk[1]} ms, before the designer arrived at ${main[2]} ms`);
  }
  // And each panel was built from its chunk (data-ready waits for all).
  for (const id of ['dynamics', 'map-details', 'fit-panel', 'compare-panel']) {
    assert.equal(await app.byId(id).count(), 1, `${id} is on the page`);
  }
});

test('a panel whose chunk does not arrive says so, the designer works on, and "Try again" builds it', async () => {
  const blocked = /\/split_map_panel\.wasm$/;
  let block = true;
  const app = await open('');
  // A fresh page whose map chunk fails the first time it is asked for.
  const page = await app.page.context().newPage();
  await page.route(blocked, (route) => (block ? route.abort('failed') : route.continue()));
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  await page.goto(open.base());
  await page.waitForFunction(() => document.body.dataset.ready === '1');
  const notice = page.getByTestId('panel-load-error');
  assert.equal(await notice.count(), 1, 'one panel says it could not be loaded');
  assert.match(await notice.textContent(), /^The design map could not be loaded/, 'the notice names the panel');
  assert.equal(await page.getByTestId('map-details').count(), 0, 'the map is not there');
  // The rest of the page is whole and live: the other panels, and θ
  // follows V.
  assert.equal(await page.getByTestId('fit-panel').count(), 1, 'the fit panel is built');
  const before = await page.getByTestId('theta-deg').textContent();
  await page.getByTestId('param-V').fill('7');
  await page.waitForFunction((b) => document.querySelector('[data-testid="theta-deg"]').textContent !== b, before);
  // The only errors are the failed fetch's, and no panic.
  assert.ok(errors.length > 0, 'the failed fetch is logged');
  assert.ok(!errors.some((e) => /panicked|unreachable|RuntimeError/.test(e)), `no panic: ${errors.join(' | ')}`);
  block = false;
  await notice.getByRole('button', { name: 'Try again' }).click();
  await page.getByTestId('map-details').waitFor();
  assert.equal(await notice.count(), 0, 'the notice is gone once the map is built');
  await page.close();
});
