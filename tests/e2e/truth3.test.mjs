// Browser tests, third pass of "pictures that tell the truth" (issue 20
// items 3, 7 and 11): the θ–V exports draw what the page shows (its
// window, the limits, the σ band); zoom stays on the data and about the
// state; no chart text overlaps another or is cut at the canvas's edge.
import { test, before, after, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { pageSuite } from './harness.mjs';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const DEA = process.env.DEA_BIN ?? join(ROOT, 'target', 'release', 'dea');

const open = pageSuite({ before, after, afterEach, assert });

/** Clicks `testid` and returns the download's bytes. */
async function download(app, testid) {
  const [dl] = await Promise.all([app.page.waitForEvent('download'), app.byId(testid).click()]);
  const path = await dl.path();
  const { readFileSync } = await import('node:fs');
  return readFileSync(path);
}

/** An element's published axis window as its two attribute strings. */
const ranges = (app, id) =>
  app.byId(id).evaluate((e) => [e.getAttribute('data-x-range'), e.getAttribute('data-y-range')]);

/** The SVG root's data-x-range/data-y-range. */
function svgRanges(svg) {
  const root = svg.match(/<svg\b[^>]*>/)[0];
  const a = (k) => root.match(new RegExp(`${k}="([^"]*)"`))?.[1] ?? null;
  return [a('data-x-range'), a('data-y-range')];
}

const window_ = async (app) => JSON.parse(await app.byId('chart-theta-v').getAttribute('data-window'));

/** Pixels of a PNG (bytes) near `rgb` (within 40 per channel), counted
 *  in the page on a canvas. */
async function pngPixelsNear(app, png, rgb) {
  return app.page.evaluate(
    async ([b64, [r, g, b]]) => {
      const img = new Image();
      img.src = `data:image/png;base64,${b64}`;
      await img.decode();
      const c = document.createElement('canvas');
      c.width = img.width;
      c.height = img.height;
      const ctx = c.getContext('2d');
      ctx.drawImage(img, 0, 0);
      const d = ctx.getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) {
        if (Math.abs(d[i] - r) < 40 && Math.abs(d[i + 1] - g) < 40 && Math.abs(d[i + 2] - b) < 40) n++;
      }
      return n;
    },
    [png.toString('base64'), rgb],
  );
}

// Steps: ?ver=1&scene=limits (and material=vhb4910&h_a0=0.3), export the
// θ–V chart. Seen: the page shows θ 0–250° with the breakdown line, label
// and shading; the exports run to 4000° (40 000°) with no breakdown.
// Expected: the exports draw the page's window and its overlays.
for (const q of ['scene=limits', 'material=vhb4910&h_a0=0.3&scene=limits']) {
  test(`defect 3: the θ–V export of ?${q} is the chart on the page`, async () => {
    const app = await open(`?ver=1&${q}`);
    await app.inView('chart-theta-v');
    const page = await ranges(app, 'chart-theta-v');
    assert.ok(page[0] && page[1], `the page publishes its window: ${page}`);
    const svg = (await download(app, 'export-svg-theta')).toString();
    assert.deepEqual(svgRanges(svg), page, 'the SVG has the page window');
    const label = (await app.page.locator('[data-testid^="breakdown-label-"]').allTextContents()).join(' ').trim();
    assert.match(label, /breakdown \d/);
    assert.ok(svg.includes('breakdown'), 'the SVG has the breakdown label');
    // The shade and the line, in the overlay's vermillion #D55E00.
    assert.ok(/fill="#D55E00"/i.test(svg) && /stroke="#D55E00"/i.test(svg), 'the SVG has the breakdown shade and line');
    // The PNG is drawn from the same picture: vermillion pixels (line,
    // shade blended over white is lighter; the line alone is 2 px × the
    // plot's height, > 300 px at 800×500).
    const png = await download(app, 'export-png-theta');
    const red = await pngPixelsNear(app, png, [0xd5, 0x5e, 0x00]);
    assert.ok(red > 300, `the PNG shows the breakdown line: ${red} px`);
    // Zoomed in, the export follows the zoom.
    await app.byId('theta-v-zoom-in').click();
    await app.settle();
    const zoomed = await ranges(app, 'chart-theta-v');
    assert.notDeepEqual(zoomed, page);
    assert.deepEqual(svgRanges((await download(app, 'export-svg-theta')).toString()), zoomed, 'the zoomed window');
  });
}

test('defect 3: the σ band and a target guide are in the export as on the page', async () => {
  const app = await open('?ver=1&material=vhb4910&h_a0=0.3&scene=limits');
  await app.byId('band-toggle').check();
  await app.byId('target-theta').fill('30');
  await app.page.waitForFunction(() => document.querySelector('[data-testid="target-v"]')?.dataset.value);
  await app.settle();
  await app.inView('chart-theta-v');
  assert.notEqual(await app.byId('theta-v-target').getAttribute('display'), 'none', 'the page shows the target');
  const svg = (await download(app, 'export-svg-theta')).toString();
  // The band's sky blue #56B4E9 fill; the target's reddish purple #CC79A7.
  assert.ok(/fill="#56B4E9"/i.test(svg), 'the band is exported');
  assert.ok(/#CC79A7/i.test(svg) && svg.includes('target θ:'), 'the target is exported');
});

// Steps: ?ver=1&material=vhb4910&h_a0=0.3&scene=limits; "+" once, twice;
// "−" ×30 then "+" ×60. Seen: a stub of curve, then an empty window,
// wholly past breakdown but unshaded; 409 600 kV and 4 096 000° at the
// end, tick labels overlapping. Expected: zoom about the state, within
// the data and V's range, the shade kept, ticks thinned.
test('defect 7: zoom stays on the data and about the state, the shade kept', async () => {
  const app = await open('?ver=1&material=vhb4910&h_a0=0.3&scene=limits');
  await app.inView('chart-theta-v');
  const vmax = Number(await app.byId('param-V_max').inputValue());
  const state = { v: Number(await app.byId('param-V').inputValue()), t: Number(await app.byId('theta-deg').getAttribute('data-value')) };
  const auto = await window_(app);
  const inside = (w, p) => w.v[0] <= p.v && p.v <= w.v[1] && w.theta[0] <= p.t && p.t <= w.theta[1];
  for (let i = 0; i < 3; i++) {
    await app.byId('theta-v-zoom-in').click();
    await app.settle();
    const w = await window_(app);
    assert.ok(inside(w, state), `"+" ×${i + 1} keeps the state ${JSON.stringify(state)} in ${JSON.stringify(w)}`);
  }
  for (let i = 0; i < 30; i++) await app.byId('theta-v-zoom-out').click();
  await app.settle();
  const out = await window_(app);
  assert.ok(out.v[0] >= 0 && out.v[1] <= vmax, `V within [0, V_max = ${vmax}]: ${out.v}`);
  assert.ok(out.theta[1] <= Math.max(auto.theta[1], 1e5), `θ on the data: ${out.theta}`);
  for (let i = 0; i < 60; i++) await app.byId('theta-v-zoom-in').click();
  await app.settle();
  const z = await window_(app);
  assert.ok(z.v[0] >= 0 && z.v[1] <= vmax && inside(z, state), `in on the state, in V's range: ${JSON.stringify(z)}`);
  await noOverlaps(app, 'chart-theta-v');

  // A window wholly past breakdown is shaded, and says where breakdown is.
  const past = await open('?ver=1&material=vhb4910&h_a0=0.3&scene=limits&V=11');
  await past.inView('chart-theta-v');
  for (let i = 0; i < 4; i++) {
    await past.byId('theta-v-zoom-in').click();
    await past.settle();
  }
  const pw = await window_(past);
  const bv = Number(await past.byId('breakdown-mark').getAttribute('data-v'));
  assert.ok(pw.v[0] > bv, `the window ${pw.v} lies past breakdown ${bv}`);
  const shade = Number(await past.byId('breakdown-shade').getAttribute('width'));
  assert.ok(shade > 0, 'the plot is shaded');
  const label = (await past.page.locator('[data-testid^="breakdown-label-"]').allTextContents()).join(' ');
  assert.match(label, /← breakdown/);
  // Zoomed in on a state above the window, its off-scale value and the
  // breakdown label do not overlap (both overlays share the canvas's
  // device px as user units).
  const z2 = await open('?ver=1&material=vhb4910&h_a0=0.3&scene=limits&V=11&zoom=10.5:12,0:300');
  await z2.inView('chart-theta-v');
  const boxes = await z2.page.evaluate(() =>
    [...document.querySelectorAll('[data-testid^="breakdown-label-"], [data-testid="theta-v-offscale"]')]
      .filter((t) => t.textContent.trim())
      .map((t) => {
        const b = t.getBBox();
        return { t: t.textContent, x0: b.x, y0: b.y, x1: b.x + b.width, y1: b.y + b.height };
      }),
  );
  assert.ok(boxes.some((b) => /breakdown/.test(b.t)) && boxes.some((b) => /θ = /.test(b.t)), JSON.stringify(boxes));
  for (const a of boxes) {
    for (const b of boxes) {
      if (a === b || (/θ = /.test(a.t) === /θ = /.test(b.t))) continue;
      const apart = a.x1 <= b.x0 || b.x1 <= a.x0 || a.y1 <= b.y0 || b.y1 <= a.y0;
      assert.ok(apart, `"${a.t}" overlaps "${b.t}": ${JSON.stringify([a, b])}`);
    }
  }
});

/** Every text a canvas drew (`data-texts`), as boxes measured with the
 *  page's own font, device px. */
async function textBoxes(app, id) {
  await app.page.evaluate(() => window.deaFlushLabels?.());
  return app.byId(id).evaluate((c) => {
    const texts = JSON.parse(c.getAttribute('data-texts') || '[]');
    const ctx = document.createElement('canvas').getContext('2d');
    return texts.map((t) => {
      ctx.font = `${t.f}px sans-serif`;
      const w = ctx.measureText(t.t).width;
      // The em box, as the canvas sets the text (its anchor and baseline).
      const h = t.f;
      const x0 = t.a === 'c' ? -w / 2 : t.a === 'r' ? -w : 0;
      const y0 = t.b === 'm' ? -h / 2 : t.b === 'b' ? -h : 0;
      const a = (t.r * Math.PI) / 180;
      const pts = [[x0, y0], [x0 + w, y0], [x0, y0 + h], [x0 + w, y0 + h]].map(([x, y]) => [
        t.x + x * Math.cos(a) - y * Math.sin(a),
        t.y + x * Math.sin(a) + y * Math.cos(a),
      ]);
      const xs = pts.map((p) => p[0]);
      const ys = pts.map((p) => p[1]);
      return { t: t.t, x0: Math.min(...xs), y0: Math.min(...ys), x1: Math.max(...xs), y1: Math.max(...ys), W: c.width, H: c.height };
    });
  });
}

/** No two texts of the canvas overlap and none is cut at its edge. The
 *  em box is taller than the ink (ascent + descent ≈ 0.9 em in the
 *  page's sans-serif): 15 % of the font size is allowed as overlap, and
 *  1 px at the edge for anti-aliasing. */
async function noOverlaps(app, id) {
  const boxes = await textBoxes(app, id);
  assert.ok(boxes.length > 0, `${id} publishes its texts`);
  for (const b of boxes) {
    assert.ok(b.x0 >= -1 && b.y0 >= -1 && b.x1 <= b.W + 1 && b.y1 <= b.H + 1, `${id}: "${b.t}" cut at the edge: ${JSON.stringify(b)}`);
  }
  for (let i = 0; i < boxes.length; i++) {
    for (let j = i + 1; j < boxes.length; j++) {
      const [a, b] = [boxes[i], boxes[j]];
      const slack = 0.15 * Math.min(a.y1 - a.y0, a.x1 - a.x0, b.y1 - b.y0, b.x1 - b.x0);
      const ox = Math.min(a.x1, b.x1) - Math.max(a.x0, b.x0);
      const oy = Math.min(a.y1, b.y1) - Math.max(a.y0, b.y0);
      assert.ok(!(ox > slack && oy > slack), `${id}: "${a.t}" overlaps "${b.t}": ${JSON.stringify([a, b])}`);
    }
  }
}

// Steps: the fit's residual chart, the accuracy chart, the energy chart's
// equilibrium label, the shape's "tip" on a coiled actuator, the
// breakdown label on a phone. Seen: a 5.55×10⁻¹⁷ zero tick over the
// title, the title overprinted by ticks, labels on their marks, the
// breakdown label cut at the left edge. Expected: none overlaps or is cut.
test('defect 11: no chart text overlaps another or is cut at the edge', async () => {
  const app = await open('?ver=1');
  for (const id of ['chart-theta-v', 'chart-energy', 'chart-shape']) {
    await app.inView(id);
    await noOverlaps(app, id);
  }
  // A coil: the tip winds back near the clamp.
  const coil = await open('?ver=1&V=18');
  await coil.inView('chart-shape');
  await noOverlaps(coil, 'chart-shape');
  await coil.inView('chart-energy');
  await noOverlaps(coil, 'chart-energy');
  // The fit's residuals, from a sweep with ±0.2° added: ticks about 0.
  const csv = execFileSync(DEA, ['sweep', 'c1=0.016&Y=0.3', '--from', '1', '--to', '8', '--steps', '8'], { encoding: 'utf8' })
    .trim()
    .split('\n');
  const head = csv.findIndex((l) => l.startsWith('V_kV') || l.startsWith('V'));
  const noisy = csv
    .map((l, i) => {
      if (i <= head || l.startsWith('#')) return l;
      const c = l.split(',');
      c[1] = String(Number(c[1]) + (i % 2 ? 0.2 : -0.2));
      return c.join(',');
    })
    .join('\n');
  const fit = await open('?ver=1');
  await fit.byId('fit-data').fill(noisy);
  const boxes = await fit.page.locator('[data-testid^="fit-key-"]').all();
  for (const b of boxes) {
    const key = (await b.getAttribute('data-testid')).slice('fit-key-'.length);
    await b.setChecked(key === 'c1');
  }
  await fit.byId('fit-run').click();
  await fit.page.waitForFunction(() => document.querySelector('[data-testid="chart-residuals"]')?.width > 0, null, { timeout: 15000 });
  await fit.inView('chart-residuals');
  await fit.settle();
  const ticks = (await textBoxes(fit, 'chart-residuals')).map((b) => b.t);
  assert.ok(!ticks.some((t) => /×10⁻¹[⁰¹²³⁴⁵⁶⁷⁸⁹]/.test(t)), `round-off zeros print as 0: ${ticks}`);
  await noOverlaps(fit, 'chart-residuals');
  // The accuracy chart.
  const acc = await open('?ver=1');
  await acc.byId('accuracy-details').locator('summary').click();
  await acc.page.waitForFunction(() => document.querySelector('[data-testid="chart-accuracy"]')?.dataset.points === '35', null, { timeout: 30000 });
  await acc.inView('chart-accuracy');
  await acc.settle();
  await noOverlaps(acc, 'chart-accuracy');
  // A phone: the breakdown label inside the canvas, past breakdown too.
  for (const extra of ['', '&V=11&zoom=10.5:12,0:200']) {
    const phone = await open(`?ver=1&material=vhb4910&h_a0=0.3&scene=limits${extra}`, { width: 390, height: 844 });
    await phone.inView('chart-theta-v');
    const plot = JSON.parse(await phone.byId('chart-theta-v').getAttribute('data-labels')).plot;
    const lb = await phone.page.evaluate(() =>
      [...document.querySelectorAll('[data-testid^="breakdown-label-"]')]
        .filter((t) => t.textContent.trim())
        .map((t) => {
          const b = t.getBBox();
          return { text: t.textContent, x0: b.x, y0: b.y, x1: b.x + b.width, y1: b.y + b.height };
        }),
    );
    assert.ok(lb.length >= 1, `the breakdown label is drawn (${extra})`);
    await noOverlaps(phone, 'chart-theta-v');
    for (const b of lb) {
      assert.ok(b.x0 >= plot[0] && b.x1 <= plot[2] && b.y0 >= plot[1] && b.y1 <= plot[3], `${JSON.stringify(b)} in ${plot}`);
    }
  }
});
