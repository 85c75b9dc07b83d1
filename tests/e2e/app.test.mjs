// Browser tests of the designer in real headless chromium.
// Run from the repo root with tests/e2e/run.sh (builds dist/ first).
import { test, before, after, beforeEach, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { pageSuite, launch, Designer } from './harness.mjs';

const open = pageSuite({ before, after, afterEach, assert });
let app;

beforeEach(async () => {
  app = await open();
});

// Table 2 values as the number fields show them.
const TABLE2 = {
  V: '5', l_opp: '60', h_p0: '0.5', h_c0: '0.5', h_a0: '0.5', w_c0: '20', w_m0: '5',
  eps_r: '3.21', c1: '0.01407', c2: '-0.00018493', c3: '4.042e-6', Y: '0.26',
};

test('page loads with the default θ shown', async () => {
  assert.equal(await app.text('theta-deg'), '41.33°');
  assert.equal(await app.text('lambda1'), '1.0150');
  assert.match(await app.text('status'), /^Stable equilibrium at 5\.000 kV/);
  assert.equal(await app.text('u-total'), '-864.9 µJ');
  assert.equal(await app.text('capacitance'), '70.24 pF');
  assert.equal(await app.text('field'), '10.15 V/µm');
  for (const [key, v] of Object.entries(TABLE2)) {
    assert.equal(await app.byId(`param-${key}`).inputValue(), v, key);
  }
  // Accessible labels carry key and unit.
  assert.equal(await app.page.getByLabel('V (kV)').first().getAttribute('data-testid'), 'slider-V');
  assert.equal(await app.page.getByRole('textbox', { name: 'V (kV)' }).getAttribute('data-testid'), 'param-V');
  assert.ok(Number(await app.text('iterations')) > 0);
  assert.ok(Number(await app.text('evaluations')) > 0);
});

test('teaching panel substitutes the current numbers', async () => {
  await app.byId('teaching').scrollIntoViewIfNeeded();
  await app.page.waitForFunction(() => /l = 60\.90 mm/.test(document.querySelector('[data-testid="eq-4"]').textContent));
  assert.match(await app.text('eq-6'), /U_strain = 7\.471 µJ/);
  assert.match(await app.text('eq-7'), /C = .* = 70\.24 pF/);
  assert.match(await app.text('eq-16'), /U_bend = ½ × .* = 5\.571 µJ/);
  assert.match(await app.text('eq-17'), /U_total = 7\.471 µJ \+ \(-878\.0 µJ\) \+ 5\.571 µJ = -864\.9 µJ/);
  // While visible it follows the design.
  await app.type('V', '10');
  await app.page.waitForFunction(() => !/l = 60\.90 mm/.test(document.querySelector('[data-testid="eq-4"]').textContent));
  assert.match(await app.text('eq-7'), /\(10\.00 kV\)²/);
});

test('moving the V slider changes the θ readout and every plot', async () => {
  const before = await app.allPixels();
  await app.slide('V', '10');
  assert.equal(await app.byId('param-V').inputValue(), '10');
  assert.equal(await app.text('theta-deg'), '186.6°');
  const after = await app.allPixels();
  assert.notEqual(after.marker, before.marker, 'θ–V marker moved');
  assert.equal(after.thetaV, before.thetaV, 'θ–V curve not redrawn: it does not depend on V');
  assert.notEqual(after.energy, before.energy, 'energy chart redrawn');
  assert.notEqual(after.shape, before.shape, 'shape redrawn');
  // Back again: the same pixels as at first (drawing is deterministic).
  await app.slide('V', '5');
  assert.equal(await app.text('theta-deg'), '41.33°');
  assert.equal((await app.allPixels()).marker, before.marker);
  // Another design changes the curve itself.
  await app.slide('h_a0', '0.3');
  assert.notEqual(await app.pixels('chart-theta-v'), before.thetaV);
});

test('typing a value into a number field applies it', async () => {
  await app.type('V', '18');
  assert.equal(await app.text('theta-deg'), '1091°');
  assert.equal(await app.byId('slider-V').inputValue(), '18');
  assert.match(await app.text('status'), /coils 3\.0 turns/);
  assert.match(await app.text('shape-note'), /turns/);
  await app.type('h_a0', '0.25');
  assert.equal(await app.byId('slider-h_a0').getAttribute('aria-valuetext'), '0.25 mm');
  assert.equal(await app.byId('param-h_a0').getAttribute('aria-invalid'), 'false');
  assert.notEqual(await app.text('theta-deg'), '1091°');
});

test('an invalid typed value is flagged and not applied', async () => {
  for (const bad of ['abc', '150', '-1']) {
    await app.type('V', bad);
    const field = app.byId('param-V');
    assert.equal(await field.getAttribute('aria-invalid'), 'true', bad);
    const msg = await app.text('error-V');
    assert.match(msg, /must be ≥ 0 and ≤ 100 kV/, bad);
    assert.ok(msg.startsWith('V = '), msg);
    assert.equal(await app.text('theta-deg'), '41.33°', `${bad} not applied`);
    assert.equal(await app.byId('slider-V').inputValue(), '5');
  }
  // Escape restores the applied value and clears the flag.
  await app.byId('param-V').press('Escape');
  await app.settle();
  assert.equal(await app.byId('param-V').inputValue(), '5');
  assert.equal(await app.byId('param-V').getAttribute('aria-invalid'), 'false');
  assert.ok(await app.byId('error-V').isHidden());
  // A thickness of zero is out of range too.
  // ("0" could still become 0.003: it is flagged once the field is left.)
  await app.type('h_a0', '0');
  await app.byId('param-h_a0').press('Tab');
  await app.settle();
  assert.equal(await app.byId('param-h_a0').getAttribute('aria-invalid'), 'true');
  assert.match(await app.text('error-h_a0'), /must be ≥ 0\.001 and ≤ 5 mm/);
  assert.equal(await app.text('theta-deg'), '41.33°');
});

test('a preset restores Table 2', async () => {
  await app.type('V', '12');
  await app.slide('l_opp', '100');
  await app.type('Y', '0.5');
  await app.byId('param-bend_len').selectOption('opp');
  await app.settle();
  assert.notEqual(await app.text('theta-deg'), '41.33°');
  await app.byId('preset').selectOption('table2');
  await app.settle();
  for (const [key, v] of Object.entries(TABLE2)) {
    assert.equal(await app.byId(`param-${key}`).inputValue(), v, key);
  }
  assert.equal(await app.byId('param-bend_len').inputValue(), 'deformed');
  assert.equal(await app.text('theta-deg'), '41.33°');
  // The menu goes back to its placeholder, so the preset can be chosen again.
  assert.equal(await app.byId('preset').inputValue(), '');
  // Another preset changes the design; Reset goes back.
  await app.byId('preset').selectOption('thin-active');
  await app.settle();
  assert.equal(await app.byId('param-h_a0').inputValue(), '0.25');
  await app.byId('reset').click();
  await app.settle();
  assert.equal(await app.byId('param-h_a0').inputValue(), '0.5');
  assert.equal(await app.text('theta-deg'), '41.33°');
});

test('past pull-in the branch end is described in words', async () => {
  await app.type('V', '22');
  assert.match(await app.text('status'), /No equilibrium: The branch ends at 20\.05 kV .*pull-in/);
  assert.equal(await app.text('theta-deg'), 'no equilibrium');
  assert.equal(await app.text('u-total'), 'no equilibrium');
  assert.match(await app.text('shape-note'), /end of the branch/);
});

test('switching an effect off changes the model', async () => {
  await app.byId('effect-electric').uncheck();
  await app.settle();
  assert.equal(await app.text('theta-deg'), '0°');
  assert.equal(await app.text('u-electric'), 'off');
  await app.byId('effect-electric').check();
  await app.byId('effect-bending').uncheck();
  await app.settle();
  assert.equal(await app.text('u-bend'), 'off');
  assert.ok((await app.theta()) > 41.33);
});

test('keyboard: arrow keys move a slider one step', async () => {
  await app.byId('slider-V').focus();
  for (let i = 0; i < 10; i++) await app.page.keyboard.press('ArrowRight');
  await app.settle();
  assert.equal(await app.byId('param-V').inputValue(), '5.1');
  assert.ok((await app.theta()) > 41.33);
});

test('accuracy panel: bisection costs more iterations than Newton', async () => {
  const newton = Number(await app.text('iterations'));
  await app.byId('method').selectOption('bisection');
  await app.settle();
  const bisection = Number(await app.text('iterations'));
  assert.ok(bisection > newton + 10, `${bisection} vs ${newton}`);
  // Loose tolerance: fewer iterations, θ still close.
  await app.byId('tol').evaluate((el) => {
    el.value = '-2';
    el.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await app.settle();
  assert.equal(await app.text('tol-value'), '1e-2');
  assert.ok(Number(await app.text('iterations')) < bisection);
  assert.ok(Math.abs((await app.theta()) - 41.33) < 1);
  // The time per solve is measured while "Accuracy vs time" is open
  // (accuracy.test.mjs tests the panel itself).
  await app.byId('accuracy-details').locator('summary').click();
  await app.page.waitForFunction(
    () => /µs/.test(document.querySelector('[data-testid="solve-time"]').textContent),
  );
});

test('every slider at either end: no NaN, no error, words where numbers fail', async () => {
  const keys = Object.keys(TABLE2);
  for (const key of keys) {
    const slider = app.byId(`slider-${key}`);
    for (const end of ['min', 'max']) {
      const v = await slider.getAttribute(end);
      await app.slideRaw(key, v);
      const text = await app.bodyText();
      assert.ok(!/NaN|Infinity/.test(text), `${key} at ${end} = ${v}`);
      const status = await app.text('status');
      assert.match(status, /^(Stable equilibrium|No equilibrium: )/, `${key}=${v}: ${status}`);
    }
    await app.byId('reset').click();
    await app.settle();
  }
});

test('a design nothing restores says so', async () => {
  for (const key of ['Y', 'c1', 'c2', 'c3']) await app.type(key, '0');
  assert.match(await app.text('status'), /nothing restores the actuator/i);
  assert.equal(await app.text('theta-deg'), 'no equilibrium');
  // V_max is validated like a parameter.
  await app.type('V_max', '0.5');
  assert.equal(await app.byId('param-V_max').getAttribute('aria-invalid'), 'true');
});

test('on a 2× screen the charts are drawn at device resolution', async () => {
  const hi = await launch({ deviceScaleFactor: 2 });
  try {
    const page = new Designer(await hi.context.newPage());
    await page.open(open.base());
    // A chart is drawn (its backing store sized) once it is on screen.
    for (const id of ['chart-theta-v', 'chart-energy', 'chart-shape']) await page.inView(id);
    const dims = await page.page.evaluate(() =>
      ['chart-theta-v', 'chart-energy', 'chart-shape'].map((id) => {
        const c = document.querySelector(`[data-testid="${id}"]`);
        return { id, w: c.width, h: c.height, cw: c.clientWidth, ch: c.clientHeight };
      }),
    );
    assert.equal(await page.page.evaluate(() => devicePixelRatio), 2);
    for (const d of dims) {
      assert.ok(d.cw > 100, d.id);
      assert.equal(d.w, 2 * d.cw, `${d.id} backing width`);
      assert.equal(d.h, 2 * d.ch, `${d.id} backing height`);
    }
    // The marker overlay uses the canvas's device pixels, its strokes scaled.
    const overlay = page.byId('chart-theta-v-marker');
    assert.equal(await overlay.getAttribute('viewBox'), `0 0 ${dims[0].w} ${dims[0].h}`);
    assert.equal(await overlay.locator('circle').getAttribute('r'), '12');
    const before = await page.pixels('chart-theta-v');
    await page.byId('theta-v-loglog').check();
    await page.settle();
    assert.notEqual(await page.pixels('chart-theta-v'), before);
    await page.slide('V', 8);
    assert.notEqual(await page.text('theta-deg'), '41.33°');
    assert.deepEqual(page.errors, []);
    await page.page.close();
  } finally {
    await hi.close();
  }
});

test('dragging V rewrites only what depends on V: no control elsewhere is rebuilt', async () => {
  // Every DOM change while V moves, by the element it lands on. The map
  // panel's two key selects rebuilt their 18 options on every V input
  // (they tracked the whole design) before their keys became a memo.
  const seen = await app.page.evaluate(async () => {
    const el = document.querySelector('[data-testid="slider-V"]');
    const frame = () => new Promise((ok) => requestAnimationFrame(() => ok()));
    const where = (n) => {
      const e = n.nodeType === 1 ? n : n.parentElement;
      return { tag: e.tagName, id: e.closest('[data-testid]')?.dataset.testid ?? '' };
    };
    const out = [];
    const mo = new MutationObserver((l) => { for (const m of l) out.push({ type: m.type, ...where(m.target) }); });
    mo.observe(document.body, { subtree: true, childList: true, attributes: true, characterData: true });
    for (let i = 0; i < 20; i++) {
      el.value = String(3 + 0.4 * i);
      el.dispatchEvent(new Event('input', { bubbles: true }));
      await frame();
    }
    await new Promise((ok) => setTimeout(ok, 0));
    mo.disconnect();
    return out;
  });
  // The test can see changes: θ's readout changed with every move.
  assert.ok(seen.filter((m) => m.id === 'theta-deg').length >= 20, 'θ readout updated');
  const options = seen.filter((m) => m.tag === 'OPTION' || m.tag === 'SELECT');
  assert.deepEqual(options, [], 'no select or option touched while V moves');
  // No element is added or removed except in the charts' legends and
  // the status line (their text is rebuilt when the state's kind changes).
  const built = seen.filter((m) => m.type === 'childList' && !/^(chart-|legend|status)/.test(m.id));
  assert.deepEqual(built, [], 'nothing rebuilt outside the charts');
});

test('charts drawn by the worker and, without OffscreenCanvas, on the main thread are the same pixels', async () => {
  // The page hands each canvas to a worker (src/ui/canvas.rs); a browser
  // without transferControlToOffscreen draws on the main thread instead.
  const links = ['?ver=1', '?ver=1&V=12&loglog=1', '?ver=1&bend_len=opp&vmax=100&V=100'];
  for (const q of links) {
    const worker = await open(q);
    const here = await open(q, undefined, {
      init: () => { delete HTMLCanvasElement.prototype.transferControlToOffscreen; },
    });
    assert.equal(await worker.page.evaluate(() => typeof window.deaCanvasIdle), 'function', 'worker path taken');
    assert.equal(await here.page.evaluate(() => typeof window.deaCanvasIdle), 'undefined', 'fallback path taken');
    for (const id of ['chart-theta-v', 'chart-energy', 'chart-shape']) {
      const a = await worker.pixels(id);
      assert.ok((await worker.inked(id)) > 0.01, `${q} ${id}: the worker drew it`);
      assert.equal(a, await here.pixels(id), `${q} ${id}: same pixels on both paths`);
    }
  }
});
