// Shared by the browser tests and the latency benchmark: a static server
// for dist/, headless Debian chromium through playwright-core, and a page
// object for the designer. Nothing here downloads anything.
import { createServer } from 'node:http';
import { readFile, mkdtemp, rm } from 'node:fs/promises';
import { extname, join, normalize, resolve } from 'node:path';
import { tmpdir } from 'node:os';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const HERE = fileURLToPath(new URL('.', import.meta.url));
export const DIST = resolve(process.env.DIST_DIR ?? join(HERE, '..', '..', 'dist'));

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.wasm': 'application/wasm',
  '.css': 'text/css; charset=utf-8',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
};

/** Serves `root` on a free loopback port. Resolves to { url, close }. */
export async function serve(root = DIST) {
  const server = createServer(async (req, res) => {
    try {
      const path = decodeURIComponent(new URL(req.url, 'http://x').pathname);
      let file = normalize(join(root, path));
      if (!file.startsWith(root)) throw new Error('outside root');
      if (path.endsWith('/')) file = join(file, 'index.html');
      const body = await readFile(file);
      res.writeHead(200, { 'content-type': TYPES[extname(file)] ?? 'application/octet-stream' });
      res.end(body);
    } catch {
      res.writeHead(404, { 'content-type': 'text/plain' });
      res.end('not found');
    }
  });
  await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
  const { port } = server.address();
  return { url: `http://127.0.0.1:${port}/`, close: () => new Promise((ok) => server.close(ok)) };
}

/** Launch flags from TOOLCHAIN.md: no sandbox, no GPU, no background networking. */
export const CHROMIUM_ARGS = [
  '--no-sandbox',
  '--disable-gpu',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
];

/** Starts chromium with a throw-away profile (no caches). Resolves to
 *  { context, close }. EXTRA_ARGS (env,
 *  space-separated) adds flags for experiments, e.g.
 *  EXTRA_ARGS=--js-flags=--no-wasm-dynamic-tiering (TurboFan from the
 *  start: a V drag's first 30 moves were no faster, so their extra cost
 *  is not the wasm's baseline code). */
export async function launch({ width = 1280, height = 900, deviceScaleFactor = 1 } = {}) {
  const dir = await mkdtemp(join(tmpdir(), 'dea-e2e-'));
  const context = await chromium.launchPersistentContext(dir, {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: [...CHROMIUM_ARGS, ...(process.env.EXTRA_ARGS ? process.env.EXTRA_ARGS.split(' ') : [])],
    viewport: { width, height },
    deviceScaleFactor,
  });
  return {
    context,
    close: async () => {
      await context.close();
      await rm(dir, { recursive: true, force: true });
    },
  };
}

/** Page object: finds everything by data-testid, records page errors. */
export class Designer {
  constructor(page) {
    this.page = page;
    /** Every pageerror and console error seen; tests assert it stays empty. */
    this.errors = [];
    page.on('pageerror', (e) => this.errors.push(`pageerror: ${e.message}`));
    page.on('console', (m) => {
      if (m.type() === 'error') this.errors.push(`console.error: ${m.text()}`);
    });
  }

  /** Opens the app and waits until the first equilibrium is shown and drawn. */
  async open(url, { anyState = false } = {}) {
    await this.page.goto(url);
    await this.page.getByTestId('theta-deg').waitFor();
    // (anyState: a link past pull-in shows "no equilibrium", no digits.)
    await this.page.waitForFunction((any) => {
      const t = document.querySelector('[data-testid="theta-deg"]')?.textContent ?? '';
      const c = document.querySelector('[data-testid="chart-theta-v"]');
      // data-ready: the panels built after the first frame are built too
      // (a build without them has no data-ready).
      return (any ? t.trim().length > 0 : /\d/.test(t)) && c && c.width > 0 && document.body.dataset.ready !== '0';
    }, anyState);
    await this.settle();
  }

  byId(id) {
    return this.page.getByTestId(id);
  }

  async text(id) {
    return (await this.byId(id).textContent()).trim();
  }

  /** Waits for effects (microtasks) and one painted frame, then for the
   *  canvas worker to draw and show every picture posted to it
   *  (`deaCanvasIdle`, src/ui/canvas.rs; immediate if none was posted),
   *  and writes the charts' pending `data-labels` (`deaFlushLabels`,
   *  src/ui/charts.rs). */
  async settle() {
    await this.page.evaluate(
      () => new Promise((ok) => setTimeout(() => requestAnimationFrame(() => setTimeout(ok, 0)), 0))
        .then(() => window.deaCanvasIdle?.())
        .then(() => window.deaFlushLabels?.()),
    );
  }

  /** Moves a slider the way a drag does, to `value` in the parameter's
   *  unit (a log slider's position is its log10): set value, fire `input`. */
  async slide(key, value) {
    await this.byId(`slider-${key}`).evaluate((el, v) => {
      el.value = el.dataset.scale === 'log' ? String(Math.log10(Number(v))) : v;
      el.dispatchEvent(new Event('input', { bubbles: true }));
    }, String(value));
    await this.settle();
  }

  /** Sets a slider's raw position (its min/max attributes). */
  async slideRaw(key, position) {
    await this.byId(`slider-${key}`).evaluate((el, v) => {
      el.value = v;
      el.dispatchEvent(new Event('input', { bubbles: true }));
    }, String(position));
    await this.settle();
  }

  /** Replaces the text in a number field (fires `input`). */
  async type(key, text) {
    await this.byId(`param-${key}`).fill(text);
    await this.settle();
  }

  /** Scrolls the element into view (if it is not) and waits for it to be
   *  drawn: a chart off screen is drawn only when it scrolls in. */
  async inView(id) {
    await this.byId(id).scrollIntoViewIfNeeded();
    // The IntersectionObserver reports in the next frame's rendering, and
    // the chart draws in the microtasks after it.
    await this.settle();
    await this.settle();
  }

  /** The canvas as a PNG data URL: any change in the drawing changes it. */
  async pixels(id) {
    await this.inView(id);
    return this.byId(id).evaluate((c) => c.toDataURL());
  }

  /** Share of the canvas's pixels that are inked: opaque and darker than
   *  `level` in a channel (0 for a blank canvas). The canvas is read
   *  through a copy: a page canvas is drawn by a worker, and its element
   *  has no 2D context of its own. */
  async inked(id, level = 250) {
    return this.byId(id).evaluate((c, level) => {
      if (!c.width || !c.height) return 0;
      const t = document.createElement('canvas');
      t.width = c.width;
      t.height = c.height;
      const x = t.getContext('2d');
      x.drawImage(c, 0, 0);
      const d = x.getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) {
        if (d[i + 3] > 0 && (d[i] < level || d[i + 1] < level || d[i + 2] < level)) n++;
      }
      return n / (c.width * c.height);
    }, level);
  }

  async allPixels() {
    return {
      thetaV: await this.pixels('chart-theta-v'),
      marker: await this.byId('chart-theta-v-marker').evaluate((e) => e.outerHTML),
      energy: await this.pixels('chart-energy'),
      shape: await this.pixels('chart-shape'),
    };
  }

  /** θ readout in degrees, or NaN if it is not a number. */
  async theta() {
    return Number.parseFloat((await this.text('theta-deg')).replace('°', ''));
  }

  async bodyText() {
    return this.page.evaluate(() => document.body.innerText);
  }
}

/**
 * The usual lifecycle of a browser-test file, installed on node:test's
 * hooks: one server and one browser for the file, and after each test
 * every page it opened is closed and checked for page/console errors and
 * for NaN, inf or Infinity in its text. Returns `open(query, viewport)`,
 * which opens the designer at `query` (any state, a link may be past
 * pull-in) in a fresh page, optionally at a viewport size, with
 * `{ init }` run before any page script (page.addInitScript); and
 * `open.base()`, the served app's address.
 */
export function pageSuite({ before, after, afterEach, assert }) {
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
      assert.ok(!/NaN|Infinity|\binf\b/.test(text), 'no NaN, inf or Infinity on the page');
    }
    pages = [];
  });
  async function open(query = '', viewport, { init } = {}) {
    const page = await browser.context.newPage();
    if (init) await page.addInitScript(init);
    const app = new Designer(page);
    if (viewport) await app.page.setViewportSize(viewport);
    pages.push(app);
    await app.open(server.url + query, { anyState: true });
    return app;
  }
  /** The served app's base address (ends in '/'). */
  open.base = () => server.url;
  return open;
}
