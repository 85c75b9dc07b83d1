// Browser tests, third pass of "pictures that tell the truth" (issue 20,
// items 6 and 16): the design map opens around the design as it is now,
// its ring sits on a cell of the design's colour, a point off the map is
// an edge arrow with a sentence (never a ring on the edge), the optimiser
// stays within the map's ranges, "Use the optimum" leaves V within the
// new design's limit; a map click writes values rounded to the map's
// resolution; the readouts say "none (no pull-in on this branch)"; the
// work chart's A/B caption does not promise a curve A has not; the
// accuracy table says why its sweep error is not monotonic near the fold;
// a phone's sticky θ–V chart collapses and expands.
import { test, before, after, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { pageSuite } from './harness.mjs';

const open = pageSuite({ before, after, afterEach, assert });

const num = (s) => s.split(',').map(Number);

async function openMap(app, n) {
  await app.byId('map-details').locator('summary').click();
  await app.settle();
  if (n) {
    await app.byId('map-n').selectOption(String(n));
    await app.settle();
  }
}

async function waitDone(app, timeout = 120000) {
  await app.page.waitForFunction(
    () => document.querySelector('[data-testid="map-progress"]')?.dataset.value === '100'
      && document.querySelector('[data-testid="map-details"]')?.dataset.state === 'done',
    null,
    { timeout },
  );
  await app.inView('chart-map');
}

/** Types a parameter's value and commits it (Tab). */
async function typeParam(app, key, text) {
  await app.byId(`param-${key}`).fill(text);
  await app.byId(`param-${key}`).press('Tab');
  await app.settle();
}

async function optimise(app) {
  await app.byId('map-optimize').click();
  await app.page.waitForFunction(
    () => document.querySelector('[data-testid="map-optimum"]')?.dataset.value !== undefined,
    null,
    { timeout: 120000 },
  );
  await app.inView('chart-map');
}

/** The colour under the map's ring matched against the colour bar: the
 *  bar position u (0 bottom … 1 top) of the best-matching bar pixel and
 *  its RGB distance, over the pixels within 4 CSS px of the ring's centre
 *  (inside the ring, whose inner edge is 5 px out: plot/map.rs draws it at
 *  radius 7 with a 4 px casing). A line through the centre (a contour, 1
 *  px, or the breakdown line, 5 px wide, which passes through this design:
 *  V = 1 kV is its V_breakdown to 0.6 %) leaves pixels 3–4 px out clear
 *  and matches no bar colour itself, so the best match is the cell's own. */
async function ringColour(app) {
  return app.byId('chart-map').evaluate((c) => {
    const r = c.width / c.clientWidth;
    const t = document.createElement('canvas');
    t.width = c.width;
    t.height = c.height;
    const x = t.getContext('2d');
    x.drawImage(c, 0, 0);
    const at = (px, py) => Array.from(x.getImageData(Math.round(px), Math.round(py), 1, 1).data.slice(0, 3));
    const [cx, cy] = c.dataset.currentPx.split(',').map(Number);
    const [bl, bt, br, bb] = c.dataset.bar.split(',').map(Number);
    const bar = [];
    for (let y = Math.ceil(bt * r) + 1; y < Math.floor(bb * r) - 1; y++) {
      bar.push({ u: (bb * r - y) / ((bb - bt) * r), c: at(((bl + br) / 2) * r, y) });
    }
    let best = null;
    for (let dx = -4; dx <= 4; dx++) {
      for (let dy = -4; dy <= 4; dy++) {
        if (dx * dx + dy * dy > 16) continue;
        const p = at((cx + dx) * r, (cy + dy) * r);
        for (const b of bar) {
          const d = Math.hypot(p[0] - b.c[0], p[1] - b.c[1], p[2] - b.c[2]);
          if (!best || d < best.d) best = { d, u: b.u };
        }
      }
    }
    return { ...best, scale: c.dataset.scale };
  });
}

const unit = (scale, v) => {
  const [lo, hi, kind] = scale.split(',');
  const [a, b] = [Number(lo), Number(hi)];
  return kind === 'log' ? Math.log(v / a) / Math.log(b / a) : (v - a) / (b - a);
};

test('#6: the map opens around the design typed in, its ring on a cell of the design’s colour', async () => {
  // The issue's steps: h_a0 = 0.05 mm and V = 1 kV typed, then the map opened.
  const app = await open('?ver=1');
  await typeParam(app, 'h_a0', '0.05');
  await typeParam(app, 'V', '1');
  const theta = await app.theta();
  assert.ok(Math.abs(theta - 51.74) < 0.05, `θ ${theta}° (the issue's 51.7°)`);
  await openMap(app);
  await waitDone(app);
  // The range is ÷3…×3 of the current 0.05 mm (not of the default 0.5).
  assert.equal(await app.byId('map-x-from').inputValue(), '0.017');
  assert.equal(await app.byId('map-x-to').inputValue(), '0.15');
  const canvas = app.byId('chart-map');
  const axes = JSON.parse(await canvas.getAttribute('data-axes'));
  assert.deepEqual(axes.x, [0.017, 0.15]);
  assert.equal(await canvas.getAttribute('data-current-side'), '0,0', 'the design is on the map');
  assert.ok(await app.byId('map-offmap').isHidden(), 'no off-the-map note');
  // The ring is inside the plot, not pinned to its left edge.
  const [l, t, r, b] = num(await canvas.getAttribute('data-plot'));
  const [cx, cy] = num(await canvas.getAttribute('data-current-px'));
  const fx = (cx - l) / (r - l);
  const want = (0.05 - axes.x[0]) / (axes.x[1] - axes.x[0]);
  // Half a cell each side is plotted beyond the grid's ends (100 cells:
  // the plot is 100 cells wide over 99 spacings); 0.01 of the width: a
  // pixel or two of rounding on a ~600 px plot.
  const fWant = (want * 99 + 0.5) / 100;
  assert.ok(Math.abs(fx - fWant) < 0.01, `ring at ${fx.toFixed(3)} of the width, the design at ${fWant.toFixed(3)}`);
  assert.ok(t < cy && cy < b);
  // Its cell's colour is θ's: within 2 of the ramp's 48 levels (one for
  // the quantisation of the colours, one for the cell's centre being up to
  // half a cell, 0.0007 mm of h_a0, from the design).
  const ring = await ringColour(app);
  assert.ok(ring.d <= 10, `the ring's cell has a colour of the bar (RGB distance ${ring.d.toFixed(1)})`);
  const uTheta = unit(ring.scale, theta);
  console.log(`ring's cell: ${ring.u.toFixed(3)} of the bar (RGB distance ${ring.d.toFixed(1)}), θ = ${theta}° at ${uTheta.toFixed(3)}`);
  assert.ok(Math.abs(ring.u - uTheta) <= 2 / 48,
    `the ring's cell is coloured as ${ring.u.toFixed(3)} of the bar (${ring.scale}), θ = ${theta}° is ${uTheta.toFixed(3)}`);

  // Moved off the map (typed 0.01 mm): an arrow at the left edge and a
  // sentence, no ring; "Centre the map on this design" re-opens around it.
  await typeParam(app, 'h_a0', '0.01');
  await app.page.waitForFunction(
    () => document.querySelector('[data-testid="chart-map"]')?.dataset.currentSide === '-1,0',
    null,
    { timeout: 30000 },
  ).catch(() => {});
  await app.inView('chart-map');
  assert.equal(await canvas.getAttribute('data-current-side'), '-1,0');
  assert.equal(await canvas.getAttribute('data-current-px'), '', 'no ring drawn on the edge');
  assert.equal(await app.byId('map-offmap').getAttribute('data-design-on-map'), 'false');
  assert.match(await app.text('map-offmap'),
    /^This design is off the map: h_a0 = 0\.01 mm is below the map's 0\.017–0\.15 mm \(the arrow at the edge points to it\)\./);
  await app.byId('map-centre').click();
  await app.settle();
  await waitDone(app);
  assert.deepEqual(JSON.parse(await canvas.getAttribute('data-axes')).x, [0.003, 0.03]);
  assert.equal(await canvas.getAttribute('data-current-side'), '0,0');
  assert.ok(await app.byId('map-offmap').isHidden());
});

test('#6: the optimum is searched within the map’s ranges and marked on it; after "Use the optimum" V is within the new limit', async () => {
  // The limits scene shows the page's own limit readout to check V against.
  const app = await open('?ver=1&scene=limits');
  await typeParam(app, 'h_a0', '0.05');
  await typeParam(app, 'V', '1');
  await openMap(app, 25);
  await waitDone(app);
  const canvas = app.byId('chart-map');
  const axes = JSON.parse(await canvas.getAttribute('data-axes'));
  await optimise(app);
  const opt = app.byId('map-optimum');
  const text = await app.text('map-optimum');
  assert.match(text, /the best within the map's ranges \(h_a0 0\.017–0\.15, h_p0 0\.167–1\.5\)/, text);
  const [a0, p0] = num(await opt.getAttribute('data-at'));
  assert.ok(axes.x[0] <= a0 && a0 <= axes.x[1] && axes.y[0] <= p0 && p0 <= axes.y[1],
    `the optimum (${a0}, ${p0}) is within the map ${JSON.stringify(axes)} (the issue's was h_p0 = 0.001)`);
  // The optimum is marked where it is, on the map.
  assert.equal(await canvas.getAttribute('data-optimum-side'), '0,0');
  const [ox, oy] = num(await canvas.getAttribute('data-optimum-px'));
  const [l, t, r, b] = num(await canvas.getAttribute('data-plot'));
  assert.ok(l <= ox && ox <= r && t <= oy && oy <= b, `optimum marker at (${ox}, ${oy}) in the plot`);
  const limit = Number(await opt.getAttribute('data-limit-kv'));
  // V = 1 kV is below the optimum's limit: kept.
  await app.byId('map-apply').click();
  await app.settle();
  assert.equal(Number(await app.byId('param-V').inputValue()), 1);
  assert.ok(await app.byId('map-apply-note').isHidden());
  const pageLimit = Number(await app.byId('limit').getAttribute('data-value'));
  // The optimiser's limit and the page's, two limit searches of the same
  // model and accuracy: equal to 1e-9 relative.
  assert.ok(Math.abs(pageLimit - limit) <= 1e-9 * limit, `page limit ${pageLimit} kV vs optimum's ${limit} kV`);
  // V above the optimum's limit (3.5 kV, the design is past breakdown):
  // "Use the optimum" brings V one V-slider step (0.01 kV) below it, says so.
  await typeParam(app, 'V', '3.5');
  await app.byId('map-apply').click();
  await app.settle();
  const v = Number(await app.byId('param-V').inputValue());
  const lim = Number(await app.byId('limit').getAttribute('data-value'));
  assert.ok(v < lim && v >= lim - 0.01 - 1e-9, `V ${v} kV is within the new design's limit ${lim} kV, one step below it`);
  assert.match(await app.text('map-apply-note'), /^V lowered from 3\.5 to [\d.]+ kV: the optimum's limit \((breakdown|pull-in)\) is [\d.]+ kV\.$/);
  const bd = Number(await app.byId('v-breakdown').getAttribute('data-value'));
  assert.ok(v < bd, `V ${v} kV below V_breakdown ${bd} kV`);
});

test('#16c: a map click writes values rounded to the map’s resolution, not 16 digits', async () => {
  const app = await open('?ver=1');
  await openMap(app);
  await waitDone(app);
  const canvas = app.byId('chart-map');
  const [l, t, r, b] = num(await canvas.getAttribute('data-plot'));
  const axes = JSON.parse(await canvas.getAttribute('data-axes'));
  // Mid-cell (30.5 % across, 70.5 % up): a click on a cell's border could
  // pick either neighbour.
  const fx = 0.305, fy = 0.705;
  await canvas.click({ position: { x: l + fx * (r - l), y: b - fy * (b - t) } });
  await app.settle();
  const cell = (f) => Math.min(axes.n - 1, Math.floor(f * axes.n));
  const val = (rg, i) => rg[0] + (rg[1] - rg[0]) * (i / (axes.n - 1));
  for (const [key, rg, f] of [['h_a0', axes.x, fx], ['h_p0', axes.y, fy]]) {
    const text = await app.byId(`param-${key}`).inputValue();
    const want = val(rg, cell(f));
    const spacing = (rg[1] - rg[0]) / (axes.n - 1);
    // Rounded to a power of ten no coarser than a fifth of a cell: within
    // a tenth of a cell of the cell's value, in at most 4 figures here
    // (100 cells over 0.167–1.5 mm round to 0.001 mm).
    assert.ok(Math.abs(Number(text) - want) <= spacing / 10, `${key} ${text} vs the cell's ${want}`);
    assert.ok(text.replace(/^0\.0*|\./g, '').length <= 4, `${key} = "${text}" is short`);
  }
});

test('#16d: a readout with no pull-in reads "none (no pull-in on this branch)"', async () => {
  // VHB 4910 in the limits scene: the branch has no fold.
  const app = await open('?ver=1&scene=limits&material=vhb4910');
  assert.equal(await app.text('release'), 'none (no pull-in on this branch)');
  assert.equal(await app.text('pull-in'), 'none (no fold on this branch)');
});

test('#16b: the work chart’s caption does not promise A’s curve when A has no tip load', async () => {
  // A pinned in the default scene (no tip load), B in the gripper scene.
  const app = await open('?ver=1');
  await app.byId('pin-a').click();
  await app.settle();
  await app.byId('scene').selectOption('gripper');
  await app.settle();
  await app.inView('chart-force');
  const note = await app.text('force-ab-note');
  assert.equal(note, "A's scene has no tip load: A has no work curve to compare.");
  assert.equal(await app.byId('chart-force').evaluate((c) => c.closest('figure').dataset.pinned), undefined, 'no A curve drawn');
  // A pinned in the gripper scene has one, and the caption says so.
  await app.byId('pin-a').click();
  await app.settle();
  await app.inView('chart-force');
  assert.equal(await app.text('force-ab-note'), "Dashed: A's work curve at A's V.");
});

test('#16a: the accuracy table says why its sweep error is not monotonic near the fold', async () => {
  const app = await open('?ver=1');
  const note = (await app.byId('accuracy-sweep-note').textContent()).trim();
  assert.match(note, /need not fall as npts grows/);
  assert.match(note, /step past the fold differently/);
});

test('#16e: on a phone the sticky θ–V chart collapses to its heading and expands again', async () => {
  const app = await open('?ver=1', { width: 390, height: 844 });
  const fig = app.page.locator('figure.chart-theta-v');
  const h0 = (await fig.boundingBox()).height;
  // The control takes no extra height: the build before it kept 296.5 px
  // here (the issue measured 290 px); 0.5 px of sub-pixel rounding.
  assert.ok(h0 > 200 && h0 <= 297, `expanded: ${h0} px of 844`);
  const btn = app.byId('chart-collapse');
  assert.ok(await btn.isVisible(), 'the collapse control shows on a phone');
  const bb = await btn.boundingBox();
  assert.ok(bb.height >= 44, `a 44 px touch target (${bb.height} px)`);
  assert.equal(await btn.getAttribute('aria-expanded'), 'true');
  await btn.click();
  await app.settle();
  const h1 = (await fig.boundingBox()).height;
  // The heading alone: one 44 px control row plus padding.
  console.log(`θ–V chart on a phone: ${h0} px expanded, ${h1} px collapsed, of 844`);
  assert.ok(h1 < 90, `collapsed: ${h1} px`);
  assert.equal(await btn.getAttribute('aria-expanded'), 'false');
  assert.equal(await fig.evaluate((f) => getComputedStyle(f).position), 'sticky', 'still in view while scrolling');
  await btn.click();
  await app.settle();
  await app.settle();
  const h2 = (await fig.boundingBox()).height;
  assert.ok(Math.abs(h2 - h0) <= 1, `expanded again: ${h2} px (was ${h0})`);
  assert.ok(await app.inked('chart-theta-v') > 0.01, 'the chart is drawn again');
  // On a desktop the control is not shown.
  const desk = await open('?ver=1');
  assert.ok(await desk.byId('chart-collapse').isHidden());
});
