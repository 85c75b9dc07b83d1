// Saves screenshots of the default page, of the θ–V chart on log–log axes,
// of a high-voltage state (V = 18 kV, the film coils about three turns),
// per viewport, and of presentation mode at 1920×1080 (9 kV) under docs/.
// Run after a build: node tests/e2e/screenshots.mjs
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
  await app.open(server.url);
  await app.page.screenshot({ path: join(DOCS, 'screenshot-default.png') });
  // A chart off screen is drawn when it scrolls in: scroll each in once,
  // then back to the top, before the whole-page picture.
  for (const id of ['chart-energy', 'chart-shape']) await app.inView(id);
  await app.page.evaluate(() => window.scrollTo(0, 0));
  await app.settle();
  await app.page.screenshot({ path: join(DOCS, 'screenshot-default-full.png'), fullPage: true });
  // The θ–V chart on log–log axes, with the slope-2 reference line.
  await app.byId('theta-v-loglog').check();
  await app.settle();
  await app.page.locator('figure.chart', { has: app.byId('chart-theta-v') }).screenshot({ path: join(DOCS, 'screenshot-loglog.png') });
  await app.byId('theta-v-loglog').uncheck();
  await app.settle();
  await app.type('V', '18');
  await app.page.screenshot({ path: join(DOCS, 'screenshot-high-v.png') });
  // A tablet in portrait: one column.
  await app.page.setViewportSize({ width: 820, height: 1180 });
  await app.page.evaluate(() => window.dispatchEvent(new Event('resize')));
  await app.settle();
  await app.type('V', '5');
  await app.page.screenshot({ path: join(DOCS, 'screenshot-tablet.png') });
  // One screenshot per viewport (phone, projector, wide screen).
  for (const [w, h, name] of [[390, 844, 'phone-390x844'], [1024, 768, 'projector-1024x768'], [1920, 1080, 'wide-1920x1080']]) {
    const page = new Designer(await browser.context.newPage());
    await page.page.setViewportSize({ width: w, height: h });
    await page.open(server.url);
    await page.page.screenshot({ path: join(DOCS, `screenshot-${name}.png`) });
    if (w === 390) {
      // Scrolled to the V slider: the θ–V chart stays in view above it.
      await page.byId('slider-V').scrollIntoViewIfNeeded();
      await page.slide('V', 9);
      await page.page.screenshot({ path: join(DOCS, `screenshot-${name}-dragging.png`) });
    }
    if (page.errors.length) {
      console.error(page.errors.join('\n'));
      failed = true;
    }
    await page.page.close();
  }
  // Presentation mode on a 1920×1080 projector: the readouts and the
  // three charts on one screen.
  const present = new Designer(await browser.context.newPage());
  await present.page.setViewportSize({ width: 1920, height: 1080 });
  await present.open(server.url + '?ver=1&V=9');
  await present.byId('present').click();
  await present.settle();
  await present.settle();
  await present.page.screenshot({ path: join(DOCS, 'screenshot-present-1920x1080.png') });
  if (present.errors.length) {
    console.error(present.errors.join('\n'));
    failed = true;
  }
  if (app.errors.length) {
    console.error(app.errors.join('\n'));
    failed = true;
  }
} finally {
  await browser.close();
  await server.close();
}
console.log(`screenshots in ${DOCS}`);
process.exit(failed ? 1 : 0);
