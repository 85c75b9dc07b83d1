// Saves docs/screenshot-limits.png: the limits scene (scene picker, the
// limit readouts and the θ–V chart with breakdown marked and shaded and
// the whole hysteresis loop, θ axis to 20000°), at 1280×900; and
// docs/export-limits.png, the θ–V chart's PNG export of the limits scene
// as it opens (the chart on screen: its window, breakdown line and shade).
// Run after a build: node tests/e2e/screenshot-limits.mjs
import { mkdir, readFile } from 'node:fs/promises';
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
  await app.open(server.url + '?ver=1&scene=limits');
  const { writeFile } = await import('node:fs/promises');
  const [dl] = await Promise.all([app.page.waitForEvent('download'), app.byId('export-png-theta').click()]);
  await writeFile(join(DOCS, 'export-limits.png'), await readFile(await dl.path()));
  // θ axis to 20000°: the whole hysteresis loop (snap at 17824°) in view.
  await app.byId('theta-max').fill('20000');
  await app.settle();
  await app.page.screenshot({ path: join(DOCS, 'screenshot-limits.png') });
  if (app.errors.length) {
    console.error(app.errors.join('\n'));
    failed = true;
  }
} finally {
  await browser.close();
  await server.close();
}
console.log(`screenshot in ${DOCS}/screenshot-limits.png`);
process.exit(failed ? 1 : 0);
