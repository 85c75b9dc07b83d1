// Browser tests of defects found by trying the page as a new user would
// (a second pass): a researcher typing into the design tools and
// the fit box, a teacher in presentation mode at 1024×768, someone on a
// phone. Each test fails on the build before its fix. Any page error or
// console error, or NaN/inf on the page, fails a test (pageSuite).
import { test, before, after, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { pageSuite } from './harness.mjs';

const open = pageSuite({ before, after, afterEach, assert });

/** The labels a chart published (`data-labels`), measured with the real
 *  font the way issue12.test.mjs measures them: boxes in device px. */
async function measuredLabels(app, id) {
  await app.inView(id);
  return app.byId(id).evaluate((c) => {
    const l = JSON.parse(c.getAttribute('data-labels'));
    const ctx = document.createElement('canvas').getContext('2d');
    return {
      plot: l.plot,
      labels: l.labels.map((b) => {
        ctx.font = `${b.font}px sans-serif`;
        return { text: b.text, x0: b.x, y0: b.y, x1: b.x + ctx.measureText(b.text).width, y1: b.y + b.font * 1.15 };
      }),
    };
  });
}

const overlaps = (a, b) => a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;

// Steps: ?scene=gripper (F_tip = 0, so the ring lies on the bottom of the
// plot), look at the work-curve chart; also in presentation mode at
// 1024×768. Seen: "F_tip = 0 mN, θ = 49.8°" drawn over the x ticks and
// the axis title. Expected: every label inside the plot, none on another.
test('force chart: its labels stay inside the plot and off each other', async () => {
  const cases = [
    ['?scene=gripper', { width: 1280, height: 900 }, false],
    ['?scene=gripper', { width: 1024, height: 768 }, true],
    ['?scene=gripper', { width: 390, height: 844 }, false],
    ['?scene=gripper&F_tip=1', { width: 1280, height: 900 }, false],
  ];
  for (const [q, vp, present] of cases) {
    const app = await open(q, vp);
    if (present) {
      await app.page.getByRole('button', { name: 'Presentation mode' }).click();
      await app.settle();
    }
    const m = await measuredLabels(app, 'chart-force');
    const what = `${q} ${vp.width}${present ? ' present' : ''}`;
    assert.ok(m.labels.some((b) => b.text.startsWith('F_tip = ')), `${what}: the state's label is published`);
    const [x0, y0, x1, y1] = m.plot;
    for (const b of m.labels) {
      assert.ok(b.x0 >= x0 && b.x1 <= x1 + 1 && b.y0 >= y0 && b.y1 <= y1 + 1, `${what}: "${b.text}" leaves the plot ${JSON.stringify(b)} ${m.plot}`);
    }
    for (let i = 0; i < m.labels.length; i++) {
      for (let j = i + 1; j < m.labels.length; j++) {
        assert.ok(!overlaps(m.labels[i], m.labels[j]), `${what}: "${m.labels[i].text}" on "${m.labels[j].text}"`);
      }
    }
  }
});

/** Types into a design-tool field the way a user does (fires `input`). */
async function typeInto(app, id, text) {
  await app.byId(id).fill(text);
  await app.settle();
}

// Steps: Design tools, target θ: type 0 (answer "V = 0 kV (θ = 0°)"),
// then 1e9 (or 9x); the same with the tip target (0, then -5). Seen: the
// error under the field and, beside it, the previous answer and its ◆
// mark on the θ–V chart, as if it answered the text now in the field.
// Expected: while the text is not a target, no answer and no mark.
test('design tools: an invalid target clears the previous answer and mark', async () => {
  const app = await open('?ver=1&V=5');
  const mark = app.byId('theta-v-target');
  for (const [field, answer, good, bads] of [
    ['target-theta', 'target-v', '90', ['1e9', '9x', '-']],
    ['target-tip', 'target-tip-v', '20', ['-5', 'abc']],
  ]) {
    for (const bad of bads) {
      await typeInto(app, field, good);
      assert.match(await app.text(answer), /^V = \d/, `${field} = ${good} is answered`);
      if (field === 'target-theta') assert.equal(await mark.getAttribute('display'), 'inline');
      await typeInto(app, field, bad);
      assert.equal(await app.byId(field).getAttribute('aria-invalid'), 'true', `${field} = ${bad} is flagged`);
      assert.equal(await app.text(answer), '', `${field} = ${bad}: no answer left from ${good}`);
      assert.equal(await app.byId(answer).getAttribute('data-value'), null);
      assert.equal(await mark.getAttribute('display'), 'none', `${field} = ${bad}: no mark on the θ–V chart`);
    }
  }
});

// Steps: Fit to measurements, paste "V_kV,theta_deg / 1e308,1 / 2,5",
// press Fit; or a 500-character cell. Seen: the error prints V_kV as a
// 309-digit decimal (or the whole cell), some 400 characters of one line.
// Expected: the number as typed in short form (1e308), long text clipped.
test('fit: an error echoes huge numbers and long cells short', async () => {
  const app = await open('?ver=1');
  await app.inView('fit-panel');
  for (const [csv, want] of [
    ['V_kV,theta_deg\n1e308,1\n2,5', /V_kV = 1e308 is past the fold/],
    ['V_kV,theta_deg\n-1e300,1\n2,5', /V_kV = -1e300 is negative/],
    ['V_kV,theta_deg,sigma_deg\n2,6.9,-1e-300', /sigma_deg = -1e-300 must be > 0/],
    [`V_kV,theta_deg\n${'7'.repeat(500)}x,1`, /V_kV = `7{40}…` is not a number/],
    [`${'h'.repeat(500)}\n2,5`, /found `h{40}…`/],
  ]) {
    await app.byId('fit-data').fill(csv);
    await app.settle();
    await app.byId('fit-run').click();
    // The fit runs in slices: wait (up to 10 s) for the error to name
    // this data (the previous case's error stays until then).
    let msg = '';
    for (let i = 0; i < 100 && !want.test(msg); i++) {
      await app.settle();
      msg = (await app.byId('fit-error').textContent()).trim();
      if (!want.test(msg)) await new Promise((ok) => setTimeout(ok, 100));
    }
    assert.match(msg, want, msg.slice(0, 200));
    assert.ok(msg.length < 220, `${msg.length} characters: ${msg.slice(0, 120)}…`);
  }
});

// Steps: on a 390×844 phone, A/B comparison: Pin as A, move V to 7.
// Seen: the table is 6 px wider than the screen; its Δ/A column is cut
// at the right edge and the page scrolls sideways. Expected: the table
// within its panel and no horizontal scroll.
test('phone: the A/B table fits the screen', async () => {
  const app = await open('?scene=gripper', { width: 390, height: 844 });
  await app.byId('pin-a').click();
  await app.slide('V', 7);
  await app.inView('ab-table');
  const [table, panel] = await app.page.evaluate(() => ['ab-table', 'compare-panel'].map((id) => {
    const r = document.querySelector(`[data-testid="${id}"]`).getBoundingClientRect();
    return { left: r.left, right: r.right };
  }));
  assert.ok(table.right <= panel.right + 0.5, `table right ${table.right} vs panel ${panel.right}`);
  const over = await app.page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
  assert.ok(over <= 0, `the page scrolls sideways by ${over} px`);
});

// Steps: open a shared link whose pinned design has a subnormal voltage,
// ?ver=1&ab=1&a.V=1e-320. Seen: the A/B table's Δ/A cell for V reads
// "—%" (100·Δ/A overflows to infinity). Expected: "—", no value, as
// where A is 0; every other cell a number or "—".
test('A/B: a relative difference that overflows shows as —, not —%', async () => {
  const app = await open('?ver=1&ab=1&a.V=1e-320');
  await app.inView('ab-table');
  assert.equal(await app.text('ab-row-p-V'), '—');
  assert.equal(await app.byId('ab-row-p-V').getAttribute('data-value'), null);
  const cells = await app.page.evaluate(() => [...document.querySelectorAll('[data-testid="ab-table"] td')].map((td) => td.textContent.trim()));
  for (const c of cells) assert.ok(!/—%/.test(c), `cell "${c}"`);
});

// Steps: open "Design map" (here on a 390 px phone). Seen: the only panel
// without a frame: its selects, range text and notes start at the very
// edge of the screen, on the page background. Expected: a panel like
// the A/B and fit panels, its content inset from its border.
test('design map: a framed panel with its content inset', async () => {
  for (const vp of [{ width: 390, height: 844 }, { width: 1280, height: 900 }]) {
    const app = await open('?ver=1', vp);
    await app.page.locator('[data-testid="map-details"] summary').click();
    await app.settle();
    const r = await app.page.evaluate(() => {
      const box = (s) => document.querySelector(s).getBoundingClientRect();
      const d = document.querySelector('[data-testid="map-details"]');
      const f = document.querySelector('[data-testid="fit-panel"]');
      return {
        inset: box('[data-testid="map-range"]').left - box('[data-testid="map-details"]').left,
        border: getComputedStyle(d).borderTopWidth,
        bg: getComputedStyle(d).backgroundColor,
        fitBg: getComputedStyle(f).backgroundColor,
      };
    });
    assert.ok(r.inset >= 8, `${vp.width}: the map's text is ${r.inset} px from its panel's edge`);
    assert.equal(r.border, '1px', `${vp.width}: framed`);
    assert.equal(r.bg, r.fitBg, `${vp.width}: the panels' background`);
  }
});

// Steps: Fit to measurements: paste three points, Fit, Apply (the note
// "Applied: the fitted design is now the current design."), then Undo
// (or edit c1). Seen: the design is back to c1 = 0.01407 but the note
// still says the fitted design is the current one. Expected: the note
// only while the fitted design is current (a V move keeps it).
test('fit: the "Applied" note goes when Undo or an edit leaves the fitted design', async () => {
  const app = await open('?ver=1');
  await app.inView('fit-panel');
  const fitAndApply = async () => {
    await app.byId('fit-data').fill('V_kV,theta_deg\n2,6.9\n4,27.1\n6,60');
    await app.byId('fit-run').click();
    await app.page.waitForFunction(() => !document.querySelector('[data-testid="fit-apply"]').disabled);
    await app.byId('fit-apply').click();
    await app.settle();
    assert.match(await app.text('fit-applied'), /^Applied/);
    assert.notEqual(await app.byId('param-c1').inputValue(), '0.01407', 'the fit moved c1');
  };
  await fitAndApply();
  await app.slide('V', 6);
  assert.match(await app.text('fit-applied'), /^Applied/, 'a V move keeps the fitted design');
  await app.byId('undo').click();
  await app.settle();
  // (Undo goes back through the V move or straight to the design before.)
  while ((await app.byId('param-c1').inputValue()) !== '0.01407' && !(await app.byId('undo').isDisabled())) {
    await app.byId('undo').click();
    await app.settle();
  }
  assert.equal(await app.byId('param-c1').inputValue(), '0.01407', 'undone');
  assert.equal(await app.text('fit-applied'), '', 'no "Applied" after Undo');
  await fitAndApply();
  await app.type('c1', '0.02');
  assert.equal(await app.text('fit-applied'), '', 'no "Applied" after an edit');
});

// Steps: at 1024×768 press "Presentation mode". Seen: the button looks
// and reads exactly as before, so a teacher in front of a class cannot
// tell it is on or see how to leave. Expected: a pressed look and a label
// that says how to leave; pressing it again leaves.
test('presentation mode: the toggle shows it is on and how to leave', async () => {
  const app = await open('?ver=1', { width: 1024, height: 768 });
  const btn = app.byId('present');
  const look = () => btn.evaluate((b) => getComputedStyle(b).backgroundColor);
  const off = await look();
  assert.equal(await app.text('present'), 'Presentation mode');
  await btn.click();
  await app.settle();
  assert.equal(await app.page.evaluate(() => document.body.dataset.mode), 'present');
  assert.equal(await btn.getAttribute('aria-pressed'), 'true');
  assert.equal(await app.text('present'), 'Exit presentation');
  assert.notEqual(await look(), off, 'pressed looks different');
  await btn.click();
  await app.settle();
  assert.notEqual(await app.page.evaluate(() => document.body.dataset.mode), 'present');
  assert.equal(await app.text('present'), 'Presentation mode');
  assert.equal(await look(), off);
});

// Steps: open the page (1280×900 or 1024×768, also in presentation mode)
// and look at the top-left corner. Seen: a blue bar along the top edge:
// the bottom of the hidden skip links (top: -3rem left a few px on
// screen, more with presentation mode's 19 px type). Expected: nothing
// until a skip link is focused; then it is fully on screen.
test('skip links: off screen until focused, then fully shown', async () => {
  for (const [vp, present] of [[{ width: 1280, height: 900 }, false], [{ width: 1024, height: 768 }, true]]) {
    const app = await open('?ver=1', vp);
    if (present) {
      await app.byId('present').click();
      await app.settle();
    }
    const boxes = () => app.page.evaluate(() => [...document.querySelectorAll('.skip-links a')].map((a) => {
      const r = a.getBoundingClientRect();
      return { top: r.top, bottom: r.bottom };
    }));
    const hidden = await boxes();
    assert.ok(hidden.length > 0, 'skip links exist');
    for (const b of hidden) assert.ok(b.bottom <= 0, `${vp.width}${present ? ' present' : ''}: a skip link shows ${b.bottom} px`);
    await app.page.evaluate(() => window.scrollTo(0, 0));
    await app.page.evaluate(() => document.querySelector('.skip-links a').focus());
    const shown = await boxes();
    assert.ok(shown.some((b) => b.top >= 0 && b.bottom > 0), 'the focused skip link is on screen');
  }
});

test('gripper past pull-in: the force chart says why its work curve is only the blocked force', async () => {
  // Steps: ?scene=gripper&V=25. Seen: an empty work-curve chart (a 0–0.08°
  // axis, only "blocked 29.86 mN") and nothing saying why. Expected: a note.
  const past = await open('?scene=gripper&V=25');
  const note = past.byId('force-no-free');
  assert.ok(await note.isVisible(), 'the note is shown past pull-in');
  assert.match(await note.textContent(), /past pull-in/);
  const ok = await open('?scene=gripper');
  assert.ok(!(await ok.byId('force-no-free').isVisible()), 'no note while the free angle exists');
});
