// Browser tests, "pictures that tell the truth" (issue 20): presentation
// mode fits a projector (#4), the energy chart holds still during a slow
// drag (#5), nothing moves while a slider is dragged and the actuator's
// scale changes in steps (#12).
import { test, before, after, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { pageSuite } from './harness.mjs';

const open = pageSuite({ before, after, afterEach, assert });

/** An element's box, CSS px. */
const box = (app, sel) =>
  app.page.evaluate((s) => {
    const r = document.querySelector(s).getBoundingClientRect();
    return { left: r.left, top: r.top, right: r.right, bottom: r.bottom, width: r.width, height: r.height };
  }, sel);

/** Sets V the way a drag does (value, `input`), waits one frame, and
 *  writes the charts' pending data-labels: a drag's state after each
 *  input, as a user sees it (no settling of the canvas worker between). */
async function dragTo(app, v) {
  await app.byId('slider-V').evaluate((el, v) => {
    el.value = v;
    el.dispatchEvent(new Event('input', { bubbles: true }));
  }, String(v));
  await app.page.evaluate(() => new Promise((ok) => requestAnimationFrame(() => setTimeout(ok, 0))).then(() => window.deaFlushLabels?.()));
}

const range = (app, id, axis) => app.byId(id).getAttribute(`data-${axis}-range`);

for (const [width, height] of [[1024, 768], [1920, 1080]]) {
  test(`presentation mode at ${width}×${height}: the readouts and the three charts on one screen, text scaled with them`, async () => {
    const app = await open('?ver=1&V=5', { width, height });
    const designFont = await app.byId('theta-deg').evaluate((e) => parseFloat(getComputedStyle(e).fontSize));
    await app.byId('present').click();
    await app.settle();
    await app.settle();
    assert.equal(await app.page.evaluate(() => window.scrollY), 0);
    for (const sel of ['[data-testid="theta-deg"]', '[data-testid="u-total"]', '[data-testid="slider-V"]',
      '[data-testid="chart-theta-v"]', '[data-testid="chart-energy"]', '[data-testid="chart-shape"]']) {
      const b = await box(app, sel);
      assert.ok(b.top >= 0 && b.left >= 0 && b.bottom <= height && b.right <= width, `${sel} whole on the first screen: ${JSON.stringify(b)}`);
    }
    // Each chart big enough to read across a room: a quarter of the
    // screen's width for the θ–V and energy charts, the actuator a tenth
    // of its height (it is wide and short by nature).
    for (const id of ['chart-theta-v', 'chart-energy']) {
      const b = await box(app, `[data-testid="${id}"]`);
      assert.ok(b.width >= width / 4 && b.height >= height / 5, `${id} ${b.width}×${b.height}`);
    }
    const shape = await box(app, '[data-testid="chart-shape"]');
    assert.ok(shape.height >= height / 10, `chart-shape ${shape.height} px tall`);
    // The energy and shape charts are drawn (they are on screen).
    for (const id of ['chart-energy', 'chart-shape']) assert.ok(await range(app, id, 'x'), `${id} drawn`);
    // Text scales with the charts: the readouts grow with the screen (at
    // 1024 px no smaller than in design mode), and the θ–V chart's tick
    // labels are drawn at the page's type size: their font (data-texts)
    // against the readouts' within 15 % (ticks are at the root size, the
    // readouts at 1.05 of it; device px round to whole pixels).
    const font = await app.byId('theta-deg').evaluate((e) => parseFloat(getComputedStyle(e).fontSize));
    assert.ok(font >= designFont, `readouts ${font} px in presentation ≥ ${designFont} px`);
    if (width === 1920) assert.ok(font >= 1.4 * designFont, `readouts ${font} px at 1920 px grow with the screen (design ${designFont} px)`);
    const ticks = JSON.parse(await app.byId('chart-theta-v').getAttribute('data-texts')).filter((t) => /^-?[0-9.]+$/.test(t.t));
    assert.ok(ticks.length >= 4, `θ–V tick labels published: ${ticks.length}`);
    for (const t of ticks) {
      assert.ok(Math.abs(t.f / font - 1) < 0.15, `tick "${t.t}" at ${t.f} px against readouts at ${font} px`);
    }
    // The V slider drives it, and the layout holds while it does.
    const before = await box(app, '[data-testid="chart-energy"]');
    for (const v of [9, 15, 19, 22]) await dragTo(app, v);
    await app.settle();
    // Within half a pixel: fractional font metrics move boxes by
    // hundredths of a pixel, which no one sees; a shift is ≥ 1 px.
    const after = await box(app, '[data-testid="chart-energy"]');
    for (const k of Object.keys(before)) {
      assert.ok(Math.abs(after[k] - before[k]) < 0.5, `the energy chart stays put during a drag: ${k} ${before[k]} → ${after[k]}`);
    }
  });
}

test('the energy chart holds its axes and its plot during a slow drag of V (0.05 kV steps, 0 → 20 kV)', async () => {
  const app = await open('?ver=1&V=0');
  await app.inView('chart-energy');
  const ranges = new Set();
  const lefts = new Set();
  const widths = new Set();
  let changes = 0;
  let last = null;
  let steps = 0;
  for (let i = 1; i <= 400; i++) {
    const v = (0.05 * i).toFixed(2);
    await dragTo(app, v);
    const y = await range(app, 'chart-energy', 'y');
    const x = await range(app, 'chart-energy', 'x');
    const plot = JSON.parse(await app.byId('chart-energy').getAttribute('data-labels')).plot;
    if (y === null || x === null || !plot) continue;
    steps++;
    const key = `${x}|${y}`;
    if (key !== last) changes++;
    last = key;
    ranges.add(key);
    lefts.add(plot[0]);
    widths.add(plot[2] - plot[0]);
  }
  assert.ok(steps >= 300, `the chart redrew along the drag (${steps} of 400 inputs read)`);
  // The axes change in steps: the energies grow ~V² (160 000× over the
  // drag) and each window holds while the data fill a quarter of it, so
  // a few dozen windows at most, against one per input before.
  assert.ok(changes <= 40, `axis windows changed ${changes} times over ${steps} inputs`);
  // The plot's left edge and width never move (fixed label areas, the
  // right one kept for the total's own axis).
  assert.equal(lefts.size, 1, `plot left edge took ${[...lefts]}`);
  assert.equal(widths.size, 1, `plot width took ${[...widths]}`);
});

test('nothing moves while V is dragged: the charts keep their place at 1024×768 and on a phone', async () => {
  for (const [q, vp] of [
    ['?ver=1&V=0', { width: 1024, height: 768 }],
    ['?ver=1&scene=limits&V=0', { width: 1024, height: 768 }],
    ['?ver=1&V=0', { width: 390, height: 844 }],
    ['?ver=1&scene=limits&V=0', { width: 390, height: 844 }],
  ]) {
    const app = await open(q, vp);
    // The chart's top in the page (the page may be scrolled).
    const top = () => app.byId('chart-theta-v').evaluate((e) => e.getBoundingClientRect().top + window.scrollY);
    const y0 = await top();
    const seen = new Set([y0]);
    for (let v = 0.25; v <= 25; v += 0.25) {
      await dragTo(app, v.toFixed(2));
      seen.add(await top());
    }
    assert.equal(seen.size, 1, `${q} at ${vp.width}×${vp.height}: the θ–V chart's top took ${[...seen]} px`);
  }
});

test('the actuator is redrawn at a few scales along a drag, not a new one per input', async () => {
  const app = await open('?ver=1&V=0');
  await app.inView('chart-shape');
  const spans = [];
  for (let i = 1; i <= 200; i++) {
    await dragTo(app, (0.1 * i).toFixed(1));
    const x = await range(app, 'chart-shape', 'x');
    if (x) {
      const [lo, hi] = x.split(',').map(Number);
      spans.push(hi - lo);
    }
  }
  assert.ok(spans.length >= 150, `the shape redrew along the drag (${spans.length} of 200)`);
  let changes = 0;
  for (let i = 1; i < spans.length; i++) if (Math.abs(spans[i] / spans[i - 1] - 1) > 1e-9) changes++;
  // The scale is rounded up on a 1-1.5-2-3-5-7.5 ladder: the drawing's
  // size changes about threefold over 0-20 kV, a handful of rungs.
  assert.ok(changes <= 10, `the shape's scale changed ${changes} times over ${spans.length} inputs`);
});
