// Saves docs/screenshot-map.png: the design map open at the default
// design (θ over h_a0 × h_p0 at 5 kV, 100 × 100), fully computed, with
// the boundary lines and the optimiser's path, at 2× density.
// Run after a build: node tests/e2e/screenshot-map.mjs (DIST_DIR for another build)
import { mkdir } from 'node:fs/promises';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve, launch, Designer } from './harness.mjs';

const DOCS = resolve(fileURLToPath(new URL('.', import.meta.url)), '..', '..', 'docs');
await mkdir(DOCS, { recursive: true });
const server = await serve();
const browser = await launch({ width: 1280, height: 900, deviceScaleFactor: 2 });
let failed = false;
const done = () => document.querySelector('[data-testid="map-details"]').dataset.state === 'done'
  && document.querySelector('[data-testid="map-progress"]').dataset.value === '100';
try {
  const app = new Designer(await browser.context.newPage());
  await app.open(server.url + (process.env.QUERY ?? ''));
  await app.byId('map-details').locator('summary').click();
  await app.page.waitForFunction(done, null, { timeout: 120000 });
  await app.byId('map-optimize').click();
  await app.page.waitForFunction(
    () => document.querySelector('[data-testid="map-optimum"]')?.dataset.value !== undefined,
    null,
    { timeout: 120000 },
  );
  await app.page.waitForFunction(done, null, { timeout: 120000 });
  await app.settle();
  await app.byId('map-details').screenshot({ path: join(DOCS, 'screenshot-map.png') });
  console.log(await app.text('map-optimum'));
  console.log(`cells/s ${await app.byId('map-details').getAttribute('data-cells-per-s')}, longest chunk ${await app.byId('map-details').getAttribute('data-longest-chunk')} ms`);
  if (app.errors.length) {
    console.error(app.errors.join('\n'));
    failed = true;
  }
} finally {
  await browser.close();
  await server.close();
}
console.log(`screenshot in ${DOCS}/screenshot-map.png`);
process.exit(failed ? 1 : 0);
