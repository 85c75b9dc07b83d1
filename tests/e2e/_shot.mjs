import { serve, launch, Designer } from './harness.mjs';
const server = await serve();
const [w, h, q, out, present] = [Number(process.argv[2]), Number(process.argv[3]), process.argv[4] ?? '', process.argv[5], process.argv[6] !== 'design'];
const browser = await launch({ width: w, height: h });
const app = new Designer(await browser.context.newPage());
await app.open(server.url + q);
if (present) { await app.byId('present').click(); await app.settle(); }
for (const id of ['chart-energy', 'chart-shape']) { try { await app.inView(id); } catch {} }
await app.page.evaluate(() => window.scrollTo(0, 0));
await app.settle();
await app.page.screenshot({ path: out });
const boxes = await app.page.evaluate(() => Object.fromEntries([...document.querySelectorAll('[data-testid^="chart-"], .readouts, .controls, .top')].map(e => { const r = e.getBoundingClientRect(); return [e.dataset.testid ?? e.className, [Math.round(r.left), Math.round(r.top), Math.round(r.width), Math.round(r.height)]]; })));
console.log(JSON.stringify(boxes));
console.log(app.errors.join('\n'));
await browser.close(); await server.close();
