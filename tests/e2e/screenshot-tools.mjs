// Saves docs/screenshot-tools.png: the design tools at the default design
// in the limits scene, with a target θ of 90° (its voltage marked on the
// θ–V chart) and the ±σ band on: the θ–V chart down to the end of the
// "Design tools" section (target, band, tornado, Table 1), at 1280 px wide.
// Run after a build: node tests/e2e/screenshot-tools.mjs
import { mkdir } from 'node:fs/promises';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve, launch, Designer } from './harness.mjs';

const DOCS = resolve(fileURLToPath(new URL('.', import.meta.url)), '..', '..', 'docs');
await mkdir(DOCS, { recursive: true });
const server = await serve();
const browser = await launch({ width: 1280, height: 900 });
let failed = false;
try {
  const app = new Designer(await browser.context.newPage());
  await app.open(server.url + '?ver=1&scene=limits&V=5');
  await app.byId('target-theta').fill('90');
  await app.byId('band-toggle').check();
  await app.settle();
  // Page coordinates (fill() scrolled the page; a fullPage clip is in
  // page coordinates): from the θ–V chart to the end of the tools.
  const clip = await app.page.evaluate(() => {
    const box = (el) => {
      const r = el.getBoundingClientRect();
      return { x: r.x + scrollX, y: r.y + scrollY, x1: r.right + scrollX, y1: r.bottom + scrollY };
    };
    const a = box(document.getElementById('chart-theta-v'));
    const b = box(document.querySelector('[data-testid="tools"]'));
    const x = Math.floor(Math.min(a.x, b.x));
    const y = Math.floor(a.y);
    return { x, y, width: Math.ceil(Math.max(a.x1, b.x1)) - x, height: Math.ceil(b.y1) - y };
  });
  await app.page.screenshot({ path: join(DOCS, 'screenshot-tools.png'), clip, fullPage: true });
  if (app.errors.length) {
    console.error(app.errors.join('\n'));
    failed = true;
  }
} finally {
  await browser.close();
  await server.close();
}
console.log(`screenshot in ${DOCS}/screenshot-tools.png`);
process.exit(failed ? 1 : 0);
