// Saves docs/screenshot-ab.png (A/B comparison: Table 2 pinned as A, the
// live design B with a thinner active layer and a stiffer film; A dashed
// on every chart; docs/screenshot-ab-table.png, the difference table) and docs/screenshot-fit.png (the
// fit panel after fitting c1 and Y to 12 noisy points of a `dea sweep` of
// c1 = 0.016, Y = 0.3, with the residual plot). Run after a build and
// `cargo build --release --bin dea`:
//   node tests/e2e/screenshot-fit-ab.mjs      (DIST_DIR, DEA_BIN as for the tests)
import { mkdir } from 'node:fs/promises';
import { execFileSync } from 'node:child_process';
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { serve, launch, Designer } from './harness.mjs';

const ROOT = resolve(fileURLToPath(new URL('.', import.meta.url)), '..', '..');
const DOCS = join(ROOT, 'docs');
const DEA = process.env.DEA_BIN ?? join(ROOT, 'target', 'release', 'dea');
await mkdir(DOCS, { recursive: true });

// Noisy synthetic data: the sweep's θ plus a fixed pseudo-random offset
// (σ = 0.5°), so the residual plot shows scatter rather than rounding.
const sweep = execFileSync(DEA, ['sweep', 'c1=0.016&Y=0.3', '--from', '1', '--to', '12', '--steps', '12'], {
  encoding: 'utf8',
});
const noise = [0.31, -0.52, 0.12, 0.44, -0.27, -0.61, 0.08, 0.55, -0.12, 0.29, -0.4, 0.18];
const rows = sweep
  .trim()
  .split('\n')
  .slice(1)
  .map((l, i) => {
    const [v, t] = l.split(',');
    return `${v},${(Number(t) + noise[i]).toFixed(3)},0.5`;
  });
const csv = ['V_kV,theta_deg,sigma_deg', ...rows].join('\n');

const server = await serve();
const browser = await launch({ width: 1280, height: 1900 });
let failed = false;
try {
  const ab = new Designer(await browser.context.newPage());
  await ab.open(server.url + '?ver=1&h_a0=0.4&Y=0.3&scene=limits&ab=1&a.scene=limits', { anyState: true });
  await ab.byId('ab-table').waitFor();
  await ab.settle();
  await ab.page.screenshot({ path: join(DOCS, 'screenshot-ab.png') });
  await ab.byId('compare-panel').screenshot({ path: join(DOCS, 'screenshot-ab-table.png') });
  const fit = new Designer(await browser.context.newPage());
  await fit.open(server.url + '?ver=1', { anyState: true });
  await fit.byId('fit-data').fill(csv);
  await fit.byId('fit-key-Y').setChecked(true);
  await fit.byId('fit-run').click();
  await fit.byId('fit-results').waitFor();
  await fit.page.waitForTimeout(300);
  await fit.settle();
  await fit.byId('fit-panel').screenshot({ path: join(DOCS, 'screenshot-fit.png') });
  console.log(await fit.text('fit-results'));
  for (const app of [ab, fit]) {
    if (app.errors.length) {
      console.error(app.errors.join('\n'));
      failed = true;
    }
  }
  console.log(`screenshots in ${DOCS}/screenshot-ab.png, screenshot-fit.png`);
} finally {
  await browser.close();
  await server.close();
}
process.exit(failed ? 1 : 0);
