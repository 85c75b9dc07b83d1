import { serve, launch, Designer } from './harness.mjs';
const server = await serve();
const [w, h] = [Number(process.argv[2]), Number(process.argv[3])];
const browser = await launch({ width: w, height: h });
const app = new Designer(await browser.context.newPage());
await app.open(server.url + (process.argv[4] ?? '?ver=1&V=0'));
const top = () => app.page.evaluate(() => { const c = document.querySelector('[data-testid="chart-theta-v"]'); const s=document.querySelector('.status'); return [Math.round(c.getBoundingClientRect().top), s?.textContent, Math.round(s?.getBoundingClientRect().height)]; });
const seen = new Map();
for (let v = 0; v <= 25.0001; v += 0.25) {
  await app.page.evaluate((v) => { const s = document.querySelector('[data-testid="slider-V"]'); s.value = String(v); s.dispatchEvent(new Event('input', { bubbles: true })); }, v);
  await app.page.evaluate(() => new Promise(r => requestAnimationFrame(() => r())));
  const t = await top();
  const k = t[0] + ' ' + t[2];
  if (!seen.has(k)) { seen.set(k, v); console.log(v.toFixed(2), JSON.stringify(t)); }
}
await browser.close(); await server.close();
