// Saves docs/screenshot-present-1920x1080.png: presentation mode on a
// 1920×1080 projector at 9 kV, the readouts and the θ–V, energy and shape
// charts on one screen.
// Run after a build: node tests/e2e/screenshot-present.mjs
import { mkdir } from 'node:fs/promises';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve, launch, Designer } from './harness.mjs';

const DOCS = resolve(fileURLToPath(new URL('.', import.meta.url)), '..', '..', 'docs');
await mkdir(DOCS, { recursive: true });
const server = await serve();
const browser = await launch({ width: 1920, height: 1080 });
let failed = false;
try {
  const app = new Designer(await browser.context.newPage());
  await app.open(server.url + '?ver=1&V=9');
  await app.byId('present').click();
  await app.settle();
  await app.settle();
  await app.page.screenshot({ path: join(DOCS, 'screenshot-present-1920x1080.png') });
  if (app.errors.length) {
    console.error(app.errors.join('\n'));
    failed = true;
  }
} finally {
  await browser.close();
  await server.close();
}
console.log(`screenshot in ${DOCS}/screenshot-present-1920x1080.png`);
process.exit(failed ? 1 : 0);
