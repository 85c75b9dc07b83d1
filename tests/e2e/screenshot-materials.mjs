// Saves docs/screenshot-gripper.png (gripper scene under a tip load: the
// blocked force, the θ–V curve, the force–angle work curve with the load
// marked, the shape) and docs/screenshot-materials.png (materials scene:
// preset picker and the θ–V overlay of every preset), 1280 px wide; and
// docs/screenshot-work-curve.png, the gripper's work curve at 9.5 kV, which
// ends where the tip stops rising (133.6°) and keeps its axis on the
// blocked-force part.
// Run after a build: node tests/e2e/screenshot-materials.mjs
import { mkdir } from 'node:fs/promises';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve, launch, Designer } from './harness.mjs';

const DOCS = resolve(fileURLToPath(new URL('.', import.meta.url)), '..', '..', 'docs');
await mkdir(DOCS, { recursive: true });
const server = await serve();
const browser = await launch({ width: 1280, height: 1500 });
let failed = false;
const shots = [
  ['screenshot-gripper.png', '?ver=1&scene=gripper&V=6&F_tip=1', 'chart-force'],
  ['screenshot-materials.png', '?ver=1&scene=materials&material=vhb4910&vmax=15', 'chart-materials'],
];
try {
  for (const [name, query, chart] of shots) {
    const app = new Designer(await browser.context.newPage());
    await app.open(server.url + query, { anyState: true });
    await app.byId(chart).waitFor();
    await app.settle();
    await app.page.screenshot({ path: join(DOCS, name) });
    if (app.errors.length) {
      console.error(app.errors.join('\n'));
      failed = true;
    }
    console.log(`screenshot in ${DOCS}/${name}`);
  }
  const app = new Designer(await browser.context.newPage());
  await app.open(server.url + '?ver=1&scene=gripper&V=9.5', { anyState: true });
  await app.inView('chart-force');
  await app.page.locator('figure.chart', { has: app.byId('chart-force') }).screenshot({ path: join(DOCS, 'screenshot-work-curve.png') });
  if (app.errors.length) {
    console.error(app.errors.join('\n'));
    failed = true;
  }
  console.log(`screenshot in ${DOCS}/screenshot-work-curve.png`);
} finally {
  await browser.close();
  await server.close();
}
process.exit(failed ? 1 : 0);
