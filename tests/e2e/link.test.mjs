// Browser tests: the link is the state, notices for bad links,
// hostile links shown as text, Share, exports and import, and the CLI
// giving the same θ as the page for the same link.
// Run from the repo root with tests/e2e/run.sh (builds dist/ and the CLI).
import { test, before, after, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFile } from 'node:fs/promises';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve, launch, Designer } from './harness.mjs';

const ROOT = resolve(fileURLToPath(new URL('.', import.meta.url)), '..', '..');
const DEA = process.env.DEA_BIN ?? join(ROOT, 'target', 'release', 'dea');
const SWEEP_HEADER =
  'V_kV,theta_deg,lambda1,U_strain_J,U_electric_J,U_bending_J,U_total_J,field_V_per_m,status';
// Every numeric key of the schema, as the number fields are named.
const KEYS = ['V', 'l_opp', 'h_p0', 'h_c0', 'h_a0', 'w_c0', 'w_m0', 'eps_r', 'c1', 'c2', 'c3', 'Y'];

let server;
let browser;
let pages = [];

before(async () => {
  server = await serve();
  browser = await launch();
});

after(async () => {
  await browser?.close();
  await server?.close();
});

afterEach(async () => {
  for (const app of pages) {
    const text = await app.bodyText();
    await app.page.close();
    assert.deepEqual(app.errors, [], 'no page or console errors');
    assert.ok(!/NaN|Infinity/.test(text), 'no NaN or Infinity on the page');
  }
  pages = [];
});

/** Opens `query` (appended to the served URL) in a fresh page. */
async function open(query = '') {
  const app = new Designer(await browser.context.newPage());
  pages.push(app);
  await app.open(server.url + query);
  return app;
}

/** Everything the controls show, and θ exactly. */
async function snapshot(app) {
  const out = {};
  // (A parameter of a switched-off effect is not shown: skipped.)
  for (const k of KEYS) {
    if (await app.byId(`param-${k}`).count()) out[k] = await app.byId(`param-${k}`).inputValue();
  }
  out.bend_len = await app.byId('param-bend_len').inputValue();
  for (const e of ['strain', 'electric', 'bending']) out[e] = await app.byId(`effect-${e}`).isChecked();
  out.V_max = await app.byId('param-V_max').inputValue();
  out.method = await app.byId('method').inputValue();
  out.tol = await app.text('tol-value');
  out.theta = await app.text('theta-deg');
  out.thetaExact = await app.byId('theta-deg').getAttribute('data-value');
  return out;
}

/** The notice texts shown. */
async function notices(app) {
  return app.page.getByTestId('link-notice').allTextContents();
}

/** Clicks `testid` and returns the download's name and bytes. */
async function download(app, testid) {
  const [dl] = await Promise.all([app.page.waitForEvent('download'), app.byId(testid).click()]);
  const body = await readFile(await dl.path());
  return { name: dl.suggestedFilename(), body };
}

/** `dea solve LINK` as JSON. */
function cliSolve(link) {
  return JSON.parse(execFileSync(DEA, ['solve', link], { encoding: 'utf8' }));
}

test('edits go to the URL (one history entry per settled edit) and the URL restores them exactly', async () => {
  const app = await open();
  const historyBefore = await app.page.evaluate(() => history.length);
  await app.type('V', '6.789');
  await app.type('h_a0', '0.4321');
  await app.byId('param-bend_len').selectOption('opp');
  await app.byId('effect-bending').uncheck();
  await app.settle();
  await app.page.waitForFunction(() => {
    const q = new URLSearchParams(location.search);
    return q.get('V') === '6.789' && q.get('h_a0') === '0.4321' && q.get('bend_len') === 'opp' && q.has('effects');
  });
  const url = app.page.url();
  assert.match(url, /\?ver=1&V=6\.789&h_a0=0\.4321&bend_len=opp&effects=strain,electric$/, 'only the changed values, ver first');
  assert.equal(await app.page.evaluate(() => history.length), historyBefore + 1, 'one history entry for the edit (Back undoes it)');
  const before = await snapshot(app);
  assert.equal(before.V, '6.789');
  assert.match(before.thetaExact, /^\d+\.\d+/, 'θ data-value is a full-precision number');
  assert.notEqual(before.theta, '41.33°');

  const fresh = await open(url.slice(server.url.length));
  assert.deepEqual(await snapshot(fresh), before, 'same fields and the same θ, to the last digit');
  assert.equal(await fresh.byId('link-notices').isHidden(), true, 'a clean link has no notices');
});

test('view settings in the link: V_max, tol, method, npts and nth come back', async () => {
  const app = await open('?vmax=30&tol=3e-8&method=bisection&npts=50&nth=20');
  const s = await snapshot(app);
  assert.equal(s.V_max, '30');
  assert.equal(s.method, 'bisection');
  assert.equal(s.tol, '3e-8', 'the tolerance in use, not the slider\'s power of ten');
  const points = Number((await app.text('sweep-time')).split(' ')[0]);
  assert.ok(points > 10 && points <= 75, `${points}: at most 50 sweep points + 25 closing in on the fold`);
  const sweep = (await download(app, 'export-sweep-csv')).body.toString();
  assert.equal(sweep.trim().split('\n').length, 52, 'link comment + header + npts = 50 rows');
  const energy = (await download(app, 'export-energy-csv')).body.toString();
  assert.equal(energy.trim().split('\n').length, 22, 'link comment + header + nth = 20 rows');
  // Reset restores the format's defaults, and the URL follows.
  await app.byId('reset').click();
  await app.settle();
  await app.page.waitForFunction(() => location.search === '?ver=1');
  assert.equal(await app.byId('param-V_max').inputValue(), '25');
});

test('resolution fields: npts and nth apply, show their cost, and flag bad values', async () => {
  const app = await open();
  // Labelled fields in the accuracy panel, each next to its measured time.
  assert.equal(await app.page.getByRole('textbox', { name: /^npts/ }).getAttribute('data-testid'), 'param-npts');
  assert.equal(await app.page.getByRole('textbox', { name: /^nth/ }).getAttribute('data-testid'), 'param-nth');
  assert.equal(await app.byId('param-npts').inputValue(), '301');
  assert.equal(await app.byId('param-nth').inputValue(), '401');
  assert.match(await app.text('sweep-time'), /^\d+ points, \d+ evaluations, (< 0\.1|[\d.]+) ms$/);
  // The energy time is shown once input pauses (150 ms).
  await app.page.waitForFunction(() =>
    /^(< 0\.1|[\d.]+) ms per V change$/.test(document.querySelector('[data-testid="energy-time"]').textContent.trim()),
  );
  const before = await app.text('sweep-time');

  await app.type('npts', '40');
  await app.page.waitForFunction(() => new URLSearchParams(location.search).get('npts') === '40');
  assert.notEqual(await app.text('sweep-time'), before, 'the cost follows the resolution');
  const sweep = (await download(app, 'export-sweep-csv')).body.toString();
  assert.equal(sweep.trim().split('\n').length, 42, 'link comment + header + npts = 40 rows');
  await app.type('nth', '25');
  await app.page.waitForFunction(() => new URLSearchParams(location.search).get('nth') === '25');
  const energy = (await download(app, 'export-energy-csv')).body.toString();
  assert.equal(energy.trim().split('\n').length, 27, 'link comment + header + nth = 25 rows');

  // Out of range or not a whole number: flagged with why and the range,
  // not applied.
  for (const [key, bad, kept, why, range] of [
    ['npts', '1', '40', '', '≥ 2 and ≤ 5000'],
    ['npts', '2.5', '40', 'not a whole number; ', '≥ 2 and ≤ 5000'],
    ['npts', '5,5', '40', 'not a number: use a point for decimals; ', '≥ 2 and ≤ 5000'],
    ['nth', '9999', '25', '', '≥ 10 and ≤ 5000'],
    ['nth', 'abc', '25', 'not a number; ', '≥ 10 and ≤ 5000'],
  ]) {
    await app.type(key, bad);
    assert.equal(await app.byId(`param-${key}`).getAttribute('aria-invalid'), 'true', `${key}=${bad}`);
    assert.equal(await app.byId(`error-${key}`).isVisible(), true);
    assert.equal(await app.text(`error-${key}`), `${key} = ${bad}: ${why}must be a whole number ${range}`);
    await new Promise((ok) => setTimeout(ok, 400));
    assert.equal(new URL(app.page.url()).searchParams.get(key), kept, `${key}=${bad} not applied`);
    // Escape restores the applied value.
    await app.byId(`param-${key}`).press('Escape');
    await app.settle();
    assert.equal(await app.byId(`param-${key}`).inputValue(), kept);
    assert.equal(await app.byId(`param-${key}`).getAttribute('aria-invalid'), 'false');
  }
  // Reset brings the defaults back into the fields.
  await app.byId('reset').click();
  await app.settle();
  assert.equal(await app.byId('param-npts').inputValue(), '301');
  assert.equal(await app.byId('param-nth').inputValue(), '401');
});

test('θ–V log–log toggle: keyboard, canvas, URL, reload and exports follow it', async () => {
  const app = await open();
  const toggle = app.byId('theta-v-loglog');
  assert.equal(await toggle.isChecked(), false);
  assert.equal(await app.page.getByRole('checkbox', { name: 'log–log axes' }).getAttribute('data-testid'), 'theta-v-loglog');
  assert.equal(await app.byId('theta-v-note').isHidden(), true);
  const linear = await app.pixels('chart-theta-v');
  const linearMarker = await app.byId('chart-theta-v-marker').evaluate((e) => e.outerHTML);
  // Keyboard: focus and Space.
  await toggle.focus();
  await app.page.keyboard.press('Space');
  await app.settle();
  assert.equal(await toggle.isChecked(), true);
  assert.notEqual(await app.pixels('chart-theta-v'), linear, 'the canvas is redrawn on log axes');
  assert.notEqual(await app.byId('chart-theta-v-marker').evaluate((e) => e.outerHTML), linearMarker, 'the marker follows the axes');
  assert.match(await app.text('theta-v-note'), /^θ ∝ V² at low voltage/);
  await app.page.waitForFunction(() => new URLSearchParams(location.search).get('loglog') === '1');
  const logPixels = await app.pixels('chart-theta-v');
  const svg = (await download(app, 'export-svg-theta')).body.toString();
  assert.ok(svg.includes('θ ∝ V² at low voltage') && svg.includes('slope 2'), 'the SVG export is on log axes');
  const png = (await download(app, 'export-png-theta')).body;
  assert.ok(png.length > 5000);

  // Reloading the URL restores the toggle and the same drawing.
  const url = app.page.url();
  await app.page.reload();
  await app.page.getByTestId('theta-deg').waitFor();
  await app.page.waitForFunction(() => document.querySelector('[data-testid="chart-theta-v"]').width > 0);
  await app.settle();
  assert.equal(app.page.url(), url);
  assert.equal(await app.byId('theta-v-loglog').isChecked(), true);
  assert.equal(await app.pixels('chart-theta-v'), logPixels, 'same log–log drawing after reload');
  const fresh = await open(url.slice(server.url.length));
  assert.equal(await fresh.byId('theta-v-loglog').isChecked(), true);

  // Off again: linear, the key leaves the URL, the export is linear.
  await app.byId('theta-v-loglog').click();
  await app.settle();
  assert.equal(await app.pixels('chart-theta-v'), linear);
  await app.page.waitForFunction(() => !new URLSearchParams(location.search).has('loglog'));
  const svgLin = (await download(app, 'export-svg-theta')).body.toString();
  assert.ok(!svgLin.includes('θ ∝ V²'));
  // A bad value is named and the default kept.
  const bad = await open('?loglog=yes');
  assert.deepEqual(await notices(bad), ['loglog = yes: must be `0` or `1`; kept 0']);
  assert.equal(await bad.byId('theta-v-loglog').isChecked(), false);
});

test('a link with bad values names each in a notice and applies the rest', async () => {
  const app = await open('?h_a0=-3&V=7&zzz=1');
  const area = app.byId('link-notices');
  assert.equal(await area.isVisible(), true);
  assert.equal(await area.getAttribute('role'), 'status');
  const texts = await notices(app);
  assert.deepEqual(texts, ['h_a0 = -3: must be ≥ 0.001 and ≤ 5 mm; kept 0.5', 'unknown key `zzz` ignored']);
  assert.equal(await app.byId('param-V').inputValue(), '7', 'V = 7 applied');
  assert.equal(await app.byId('param-h_a0').inputValue(), '0.5', 'h_a0 kept');
  assert.notEqual(await app.text('theta-deg'), '41.33°');
  // The URL is rewritten to the state actually shown.
  await app.page.waitForFunction(() => location.search === '?ver=1&V=7');
  // Dismissed, the area goes away.
  await app.byId('dismiss-notices').click();
  await app.settle();
  assert.equal(await area.isHidden(), true);
});

test('every number field says why "5,5" is not a number', async () => {
  const app = await open();
  for (const [key, testid] of [['V', 'param-V'], ['V_max', 'param-V_max'], ['h_a0', 'param-h_a0']]) {
    await app.byId(testid).fill('5,5');
    await app.byId(testid).press('Tab');
    await app.settle();
    assert.equal(await app.byId(testid).getAttribute('aria-invalid'), 'true', key);
    const text = await app.page.locator(`#err-${key}`).textContent();
    assert.ok(text.startsWith(`${key} = 5,5: not a number: use a point for decimals; must be`), `${key}: ${text}`);
  }
});

test('a link cannot reverse or hide a notice with control or bidi characters', async () => {
  const app = await open('?ver=1&%E2%80%AE=1&V=5%E2%81%A6x');
  const texts = await notices(app);
  assert.equal(texts[0], 'unknown key `\\u{202e}` ignored');
  assert.ok(texts[1].startsWith('V = 5\\u{2066}x: not a number'), texts[1]);
  for (const t of texts) assert.ok(!/[\u202a-\u202e\u2066-\u2069\u200e\u200f\u061c]|[\x00-\x1f]/.test(t), JSON.stringify(t));
});

test('a link with <script> in a value shows it as text and runs nothing', async () => {
  const app = await open('?V=%3Cscript%3Ewindow.__xss%3D1%3C%2Fscript%3E&%3Cimg%20src%3Dx%20onerror%3Dwindow.__xss%3D2%3E=1');
  const texts = await notices(app);
  assert.equal(texts.length, 2);
  assert.ok(texts[0].startsWith('V = <script>window.__xss=1</script>: not a number'), texts[0]);
  assert.ok(texts[0].endsWith('kept 5'), texts[0]);
  assert.equal(texts[1], 'unknown key `<img src=x onerror=window.__xss=2>` ignored');
  await app.settle();
  const dom = await app.page.evaluate(() => ({
    xss: typeof window.__xss,
    scripts: [...document.querySelectorAll('script')].filter((s) => s.textContent.includes('__xss')).length,
    imgs: document.querySelectorAll('img').length,
    // Each notice is a bare text node.
    elementsInNotices: [...document.querySelectorAll('[data-testid="link-notice"]')].reduce((n, li) => n + li.children.length, 0),
  }));
  assert.deepEqual(dom, { xss: 'undefined', scripts: 0, imgs: 0, elementsInNotices: 0 });
  assert.equal(await app.text('theta-deg'), '41.33°', 'the default V kept');
});

test('an over-long link is rejected with a notice', async () => {
  const app = await open(`?V=${'1'.repeat(5000)}`);
  const texts = await notices(app);
  assert.equal(texts.length, 1);
  assert.match(texts[0], /^link rejected: .* exceeds the limit/);
  assert.equal(await app.text('theta-deg'), '41.33°');
});

test('Share copies the current link to the clipboard and confirms', async () => {
  const origin = new URL(server.url).origin;
  await browser.context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin });
  const app = await open();
  await app.type('V', '9.25');
  // Clicked at once: the link must be current even before the debounce.
  await app.byId('share').click();
  await app.page.waitForFunction(() => document.querySelector('[data-testid="share-status"]').textContent === 'Link copied');
  const copied = await app.page.evaluate(() => navigator.clipboard.readText());
  assert.equal(copied, `${server.url}?ver=1&V=9.25`);
  assert.equal(app.page.url(), copied, 'the address bar says the same');
  await browser.context.clearPermissions();
});

test('without a clipboard, Share shows the link in a read-only field', async () => {
  const page = await browser.context.newPage();
  await page.addInitScript(() => Object.defineProperty(navigator, 'clipboard', { value: undefined }));
  const app = new Designer(page);
  pages.push(app);
  await app.open(`${server.url}?V=4`);
  await app.byId('share').click();
  await app.settle();
  const field = app.byId('share-link');
  assert.equal(await field.inputValue(), `${server.url}?ver=1&V=4`);
  assert.equal(await field.getAttribute('readonly'), '');
  assert.equal(await app.text('share-status'), 'Copy this link:');
});

test('dea solve <full link> gives exactly the θ the page shows for it', async () => {
  const links = [
    '',
    '?ver=1&V=6.5&h_a0=0.4&bend_len=opp',
    '?V=3.3&l_opp=80&Y=0.4&effects=strain,electric&tol=1e-9&method=bisection',
    '?V=12.5&h_c0=0.7&w_c0=25&eps_r=4.1',
  ];
  for (const q of links) {
    const app = await open(q);
    const shown = await app.byId('theta-deg').getAttribute('data-value');
    const full = app.page.url();
    const cli = cliSolve(full);
    assert.equal(cli.status, 'ok', q);
    // Same parser, same model, same solver: the same f64. (The wasm and
    // native builds share the Rust code; the transcendental functions come
    // from Rust's libm on wasm and the system's on Linux, which agree on
    // these inputs; a 1-ulp difference would show up here.)
    assert.equal(Number(shown), cli.theta_deg, `θ for ${full}`);
  }
});

test('exports: JSON, CSV, SVG and PNG files with the expected contents', async () => {
  const app = await open('?V=6.5');
  const json = await download(app, 'export-json');
  assert.equal(json.name, 'dea-params.json');
  const params = JSON.parse(json.body.toString());
  assert.equal(params.ver, 1);
  assert.equal(params.V, 6.5);
  assert.equal(params.bend_len, 'deformed');

  const sweep = await download(app, 'export-sweep-csv');
  assert.equal(sweep.name, 'dea-sweep.csv');
  const rows = sweep.body.toString().trim().split('\n');
  assert.ok(rows[0].startsWith('# design: http'), rows[0]);
  assert.equal(rows[1], SWEEP_HEADER);
  assert.equal(rows.length, 303, 'link comment + header + 301 voltages');
  assert.ok(rows[2].startsWith('0,0,1,'), rows[2]);

  const energy = await download(app, 'export-energy-csv');
  const energyRows = energy.body.toString().trim().split('\n');
  assert.ok(energyRows[0].startsWith('# design: http'));
  assert.equal(energyRows[1], 'theta_deg,dU_strain_J,dU_electric_J,dU_bending_J,dU_total_J');
  assert.equal(energyRows.length, 403);

  for (const chart of ['theta', 'energy', 'shape']) {
    const svg = await download(app, `export-svg-${chart}`);
    assert.equal(svg.name, `dea-${chart}.svg`);
    assert.ok(svg.body.toString().startsWith('<svg'), chart);
    assert.ok(svg.body.toString().includes('<metadata>'), chart);
    assert.ok(svg.body.toString().trim().endsWith('</svg>'), chart);
    const png = await download(app, `export-png-${chart}`);
    assert.equal(png.name, `dea-${chart}.png`);
    assert.deepEqual([...png.body.subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a], `${chart} PNG signature`);
    assert.ok(png.body.length > 5000, `${chart} PNG has a drawing`);
  }
  assert.match(await app.text('export-status'), /^Saved dea-shape\.png$/);
});

test('JSON import applies the file through the link rules and names bad values', async () => {
  const app = await open();
  await app.byId('import-json').setInputFiles({
    name: 'design.json',
    mimeType: 'application/json',
    buffer: Buffer.from(JSON.stringify({ ver: 1, V: 8, h_a0: -1, bend_len: 'opp', zzz: 2 })),
  });
  await app.page.waitForFunction(() => document.querySelector('[data-testid="param-V"]').value === '8');
  await app.settle();
  assert.equal(await app.byId('param-bend_len').inputValue(), 'opp');
  assert.equal(await app.byId('param-h_a0').inputValue(), '0.5');
  const texts = await notices(app);
  assert.deepEqual(texts, ['h_a0 = -1: must be ≥ 0.001 and ≤ 5 mm; kept 0.5', 'unknown key `zzz` ignored']);
  assert.match(await app.text('link-notices'), /Imported design\.json/);
  await app.page.waitForFunction(() => location.search === '?ver=1&V=8&bend_len=opp');
  // An exported file imports back to the same state.
  const exported = await download(app, 'export-json');
  await app.byId('reset').click();
  await app.settle();
  await app.byId('import-json').setInputFiles({ name: 'dea-params.json', mimeType: 'application/json', buffer: exported.body });
  await app.page.waitForFunction(() => document.querySelector('[data-testid="param-V"]').value === '8');
  await app.settle();
  assert.equal(await app.byId('link-notices').isHidden(), true, 'a clean file has no notices');
  // Not JSON at all: said so, nothing changed.
  await app.byId('import-json').setInputFiles({ name: 'junk.json', mimeType: 'application/json', buffer: Buffer.from('<b>not json') });
  await app.page.waitForFunction(() => /junk\.json was not imported/.test(document.querySelector('[data-testid="link-notices"]').textContent));
  assert.match((await notices(app))[0], /^not JSON: /);
  assert.equal(await app.byId('param-V').inputValue(), '8');
});
