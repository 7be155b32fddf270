// End-to-end: the layout of every page at 1024 × 700, 1280 × 720 and 1440 × 900 with the demo
// database and results on every page (an evaluation, a small sweep, a clustering, a simulated
// glove streaming). At each size, on each page: no horizontal scroll; no control, tab or
// heading outside the window or cut by a box that does not scroll; no button or tab text
// cut inside it (a list entry may end in an ellipsis when its title holds the whole text);
// no select or search field whose text does not fit; every tab in view; and
// the views large (the Workbench's SSSM and hand, the Live page's hand and SSSM). The
// library column is the Workbench's: folded on the other pages, opened by the Library button,
// remembered per page. The intervals table scrolls in its own box instead of squeezing the
// views, and the Fig. 7 matrix scrolls inside its panel with its headers sticky.
//
// HANDSEG_DOC_SHOTS=1 also writes a screenshot of each page at each size to docs/img/
// (`npm run docs:screenshots`); without it nothing under docs/ is touched.
import { mkdirSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { assert, test } from './harness.mjs';
import { openApp } from './fixtures.mjs';

const SIZES = [[1024, 700], [1280, 720], [1440, 900]];
const PAGES = ['workbench', 'compare', 'evaluate', 'sweep', 'cluster', 'live'];
const SHOTS = process.env.HANDSEG_DOC_SHOTS ? resolve('docs', 'img') : null;

/** Runs in the page: what is cut off or overflows, one line each. */
function layoutProblems() {
  const out = [];
  const W = document.documentElement.clientWidth;
  const de = document.documentElement, body = document.body;
  if (de.scrollWidth > de.clientWidth || body.scrollWidth > body.clientWidth) out.push(`the page scrolls sideways: ${de.scrollWidth} > ${de.clientWidth}`);
  const name = (el) => `${el.tagName.toLowerCase()}${el.id ? `#${el.id}` : ''}${el.className && typeof el.className === 'string' ? `.${el.className.trim().split(/\s+/).join('.')}` : ''}` +
    ` "${(el.getAttribute('aria-label') ?? el.textContent ?? '').trim().slice(0, 40)}"`;
  const ctx = document.createElement('canvas').getContext('2d');
  const textWidth = (el, text) => {
    const cs = getComputedStyle(el);
    ctx.font = `${cs.fontStyle} ${cs.fontWeight} ${cs.fontSize} ${cs.fontFamily}`;
    return ctx.measureText(text).width;
  };
  const inner = (el) => {
    const cs = getComputedStyle(el);
    return el.clientWidth - parseFloat(cs.paddingLeft) - parseFloat(cs.paddingRight);
  };
  for (const el of document.querySelectorAll('button, select, input, [role=tab], h1, h2, h3, summary, legend')) {
    const r = el.getBoundingClientRect();
    if (r.width === 0 || r.height === 0 || getComputedStyle(el).visibility === 'hidden' || el.closest('dialog')) continue;
    // Cut by a box that clips without scrolling; inside a box that scrolls sideways the user
    // reaches it by scrolling, so that box must be in the window instead.
    let reach = r, cut = false;
    for (let a = el.parentElement; a && a !== body; a = a.parentElement) {
      const ox = getComputedStyle(a).overflowX;
      if (ox === 'visible') continue;
      const ar = a.getBoundingClientRect();
      if (ox === 'auto' || ox === 'scroll') { reach = ar; break; }
      if (r.left < ar.left - 0.5 || r.right > ar.right + 0.5) { out.push(`${name(el)} is cut by ${name(a)}`); cut = true; break; }
    }
    if (cut) continue;
    if (reach.left < -0.5 || reach.right > W + 0.5) { out.push(`${name(el)} is outside the window (${reach.left.toFixed(0)}–${reach.right.toFixed(0)} of ${W})`); continue; }
    // (A list entry may end in an ellipsis when its title holds the whole text: the library's names.)
    const ellipsis = getComputedStyle(el).textOverflow === 'ellipsis' && (el.getAttribute('title') ?? '').includes((el.textContent ?? '').trim());
    if ((el.matches('button, [role=tab], summary')) && !ellipsis && el.scrollWidth > el.clientWidth + 1) out.push(`${name(el)}: its text is cut (${el.scrollWidth} > ${el.clientWidth})`);
    if (el.matches('select')) {
      const text = el.selectedOptions[0]?.text ?? '';
      const room = inner(el) - 18; // the menu's arrow
      if (textWidth(el, text) > room + 0.5) out.push(`${name(el)}: "${text}" does not fit (${textWidth(el, text).toFixed(0)} > ${room.toFixed(0)} px)`);
    }
    if (el.matches('input[type=search], input[type=text]')) {
      const text = el.value || el.placeholder;
      if (textWidth(el, text) > inner(el) + 0.5) out.push(`${name(el)}: "${text}" does not fit (${textWidth(el, text).toFixed(0)} > ${inner(el).toFixed(0)} px)`);
    }
  }
  const bar = document.querySelector('[role=tablist]')?.getBoundingClientRect();
  for (const t of document.querySelectorAll('[role=tab]')) {
    const r = t.getBoundingClientRect();
    if (bar && (r.left < bar.left - 0.5 || r.right > bar.right + 0.5)) out.push(`tab ${t.textContent} is not wholly in view`);
  }
  return out;
}

/** Runs in the page: sizes of the main views (css px; 0 when absent). */
function viewSizes() {
  const box = (sel) => {
    const el = [...document.querySelectorAll(sel)].find((e) => e.getBoundingClientRect().width > 0);
    const r = el?.getBoundingClientRect();
    return r ? [Math.round(r.width), Math.round(r.height)] : [0, 0];
  };
  return {
    sssm: box('#page-workbench .sssm-canvas'), hand: box('#page-workbench canvas.hand-canvas'),
    liveHand: box('#page-live canvas.hand-canvas'), liveSssm: box('#page-live canvas.live-sssm'),
    side: box('aside.side'), page: box('.pages'),
  };
}

async function show(page, id) {
  await page.locator(`#tab-${id}`).click();
  await page.waitForFunction((i) => document.querySelector(`#tab-${i}`)?.getAttribute('aria-selected') === 'true', id);
}

/** The simulated glove streams the trial open in the workbench (afresh: a trial lasts seconds) until 150 frames are in. */
async function stream(page) {
  if (await page.evaluate(() => window.__handsegLive.state().connected)) await page.getByRole('button', { name: 'Disconnect' }).click();
  await page.getByRole('button', { name: 'Connect', exact: true }).click();
  await page.waitForFunction(() => window.__handsegLive.state().connected);
  await page.getByRole('button', { name: 'Start stream' }).click();
  await page.waitForFunction(() => window.__handsegLive.state().nFrames > 150 && window.__handsegLive.state().rateHz > 0, null, { timeout: 30000 });
}

/** Waits for the resize observers and the redraws after a change of size or page. */
const settle = (page) => page.evaluate(() => new Promise((ok) => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(ok, 250)))));

test('every page at 1024 × 700, 1280 × 720 and 1440 × 900: no sideways scroll, nothing cut off, the views large', async ({ page, url }) => {
  await page.setViewportSize({ width: 1440, height: 900 });
  await openApp(page, url, { demo: true });
  await page.waitForFunction(() => window.__handseg.state().trials > 0 && window.__handseg.seg().status === 'done', null, { timeout: 60000 });
  // Results on every page: Table 2 and Fig. 6, a 3 × 5 sweep, Fig. 7 and Table 3, a live stream.
  await show(page, 'evaluate');
  await page.locator('.evaluate button.primary').click();
  await page.waitForSelector('.evaluate[data-status=done]', { timeout: 240000 });
  await show(page, 'sweep');
  await page.fill('#sweep-r1', '4');
  await page.getByRole('button', { name: 'Run sweep' }).click();
  await page.waitForSelector('.sweep[data-status=done]', { timeout: 240000 });
  await show(page, 'cluster');
  await page.getByRole('button', { name: 'Cluster', exact: true }).click();
  await page.waitForFunction(() => /clustered in/.test(document.querySelector('.cluster-status')?.textContent ?? ''), null, { timeout: 240000 });
  await show(page, 'compare');
  await page.waitForSelector('table.compare-tracks tbody tr', { timeout: 60000 });
  await show(page, 'live');
  await page.locator('#live-source').selectOption('simulate');
  await show(page, 'workbench');

  if (SHOTS) mkdirSync(SHOTS, { recursive: true });
  const problems = [];
  for (const [w, h] of SIZES) {
    await page.setViewportSize({ width: w, height: h });
    for (const id of PAGES) {
      await show(page, id);
      if (id === 'live') await stream(page);
      await settle(page);
      for (const p of await page.evaluate(layoutProblems)) problems.push(`${w} × ${h} ${id}: ${p}`);
      const v = await page.evaluate(viewSizes);
      if (id === 'workbench') {
        // Both views keep a useful size: the SSSM at least 220 px square, the hand wider still.
        if (Math.min(...v.sssm) < 220) problems.push(`${w} × ${h} workbench: the SSSM is ${v.sssm.join(' × ')} px`);
        if (v.hand[0] < 300 || v.hand[1] < 200) problems.push(`${w} × ${h} workbench: the hand is ${v.hand.join(' × ')} px`);
        if (v.side[0] === 0) problems.push(`${w} × ${h} workbench: no library column`);
      } else {
        if (v.side[0] !== 0) problems.push(`${w} × ${h} ${id}: the library column is open`);
        if (v.page[0] < w - 1) problems.push(`${w} × ${h} ${id}: the page is ${v.page[0]} px of ${w}`);
      }
      if (id === 'live') {
        // The hand and the SSSM first and large: side by side above the fold, each ≥ 300 px.
        if (Math.min(...v.liveSssm) < 300) problems.push(`${w} × ${h} live: the SSSM is ${v.liveSssm.join(' × ')} px`);
        if (v.liveHand[0] < 300 || v.liveHand[1] < 300) problems.push(`${w} × ${h} live: the hand is ${v.liveHand.join(' × ')} px`);
      }
      if (SHOTS) await page.screenshot({ path: join(SHOTS, `${id}-${w}x${h}.png`) });
    }
  }
  console.log(`    ${SIZES.length} sizes × ${PAGES.length} pages checked${SHOTS ? `, screenshots in ${SHOTS}` : ''}`);
  assert(problems.length === 0, `layout:\n      ${problems.join('\n      ')}`);

  // The live SSSM is drawn in the Workbench SSSM's colours: its empty colour and a populated grey, no white.
  await show(page, 'live');
  const px = await page.evaluate(() => {
    const c = document.querySelector('canvas.live-sssm');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let empty = 0, populated = 0, white = 0;
    for (let k = 0; k < d.length; k += 4) {
      const [r, g, b] = [d[k], d[k + 1], d[k + 2]];
      if (Math.abs(r - 35) + Math.abs(g - 60) + Math.abs(b - 150) < 6) empty++;
      else if (Math.abs(r - 158) + Math.abs(g - 158) + Math.abs(b - 158) < 6) populated++;
      else if (r > 250 && g > 250 && b > 250) white++;
    }
    return { empty, populated, white, total: d.length / 4, legend: document.querySelector('.live-sssm-legend')?.textContent ?? '' };
  });
  assert(px.empty > 0.1 * px.total && px.populated > 0.02 * px.total && px.white === 0, `live SSSM colours ${JSON.stringify(px)}`);
  assert(/d ≤ r \(populated\).*d > r \(empty\)/.test(px.legend), `live SSSM legend: ${px.legend}`);
});

test('the library column belongs to the Workbench: folded elsewhere, the Library button opens it, remembered per page', async ({ page, url }) => {
  await page.setViewportSize({ width: 1024, height: 700 });
  await openApp(page, url);
  const side = page.locator('aside.side');
  const toggle = page.getByRole('button', { name: 'Library', exact: true });
  assert(await side.isVisible() && await toggle.getAttribute('aria-expanded') === 'true', 'open on the Workbench');
  await show(page, 'compare');
  assert(!(await side.isVisible()) && await toggle.getAttribute('aria-expanded') === 'false', 'folded on Compare');
  await toggle.click();
  assert(await side.isVisible() && await toggle.getAttribute('aria-expanded') === 'true', 'opened on Compare');
  assert((await page.evaluate(layoutProblems)).length === 0, `Compare with the library open: ${await page.evaluate(layoutProblems)}`);
  await show(page, 'sweep');
  assert(!(await side.isVisible()), 'still folded on Sweep');
  await show(page, 'compare');
  assert(await side.isVisible(), 'Compare remembers it open');
  await show(page, 'workbench');
  await toggle.click();
  assert(!(await side.isVisible()), 'folded on the Workbench by the button');
  const wide = await page.evaluate(viewSizes);
  await toggle.click();
  assert(await side.isVisible(), 'open again');
  assert(wide.page[0] >= 1023, `the Workbench takes the width without it: ${wide.page[0]}`);
});

test('the intervals table scrolls in its own box: opening it leaves the views as they were', async ({ page, url }) => {
  await page.setViewportSize({ width: 1024, height: 700 });
  await openApp(page, url, { demo: true });
  await page.waitForFunction(() => window.__handseg.seg().status === 'done', null, { timeout: 60000 });
  await settle(page);
  const before = await page.evaluate(viewSizes);
  await page.locator('.annot-details summary').click();
  await settle(page);
  const after = await page.evaluate(viewSizes);
  const same = (a, b) => a.every((v, k) => Math.abs(v - b[k]) <= 1);
  assert(same(before.sssm, after.sssm) && same(before.hand, after.hand),
    `the views changed: ${JSON.stringify(before)} → ${JSON.stringify(after)}`);
  const box = await page.locator('.annot-details').evaluate((d) => ({ open: d.open, h: d.getBoundingClientRect().height, scrolls: d.scrollHeight > d.clientHeight }));
  assert(box.open && box.h <= 200, `the table's box: ${JSON.stringify(box)}`);
  assert((await page.evaluate(layoutProblems)).length === 0, `with the table open: ${await page.evaluate(layoutProblems)}`);
});

test('the Fig. 7 matrix scrolls inside its panel; its class column and cluster row stay in view', async ({ page, url }) => {
  await page.setViewportSize({ width: 1024, height: 700 });
  await openApp(page, url, { demo: true });
  await page.waitForFunction(() => window.__handseg.state().trials > 0);
  await show(page, 'cluster');
  // The whole demo as one set, classes by grasp: the widest matrix the demo gives.
  await page.locator('select[name=setup]').selectOption('all');
  await page.locator('select[name=grouping]').selectOption('one');
  await page.locator('select[name=class]').selectOption('grasp');
  await page.getByRole('button', { name: 'Cluster', exact: true }).click();
  await page.waitForFunction(() => /clustered in/.test(document.querySelector('.cluster-status')?.textContent ?? ''), null, { timeout: 240000 });
  const wrap = page.locator('.cluster-matrix-wrap');
  await wrap.waitFor();
  assert((await page.evaluate(layoutProblems)).length === 0, `clustering page: ${await page.evaluate(layoutProblems)}`);
  const inPanel = await page.evaluate(() => {
    const w = document.querySelector('.cluster-matrix-wrap').getBoundingClientRect();
    const p = document.querySelector('.cluster-page').getBoundingClientRect();
    return w.right <= p.right + 0.5 && w.left >= p.left - 0.5;
  });
  assert(inPanel, 'the matrix box stays inside the page');
  const wide = await wrap.evaluate((w) => { for (const tr of w.querySelectorAll('tr')) for (let k = 0; k < 40; k++) tr.append(tr.lastElementChild.cloneNode(true)); return w.scrollWidth > w.clientWidth; });
  assert(wide && (await page.evaluate(layoutProblems)).length === 0, `a wide matrix scrolls in its box: ${await page.evaluate(layoutProblems)}`);
  // The matrix as a larger database gives it (its last column repeated) in a small box: both
  // scrollbars; after scrolling, the headers are still at the box's edges.
  const r = await wrap.evaluate((w) => {
    for (const tr of w.querySelectorAll('tr')) for (let k = 0; k < 24; k++) tr.append(tr.lastElementChild.cloneNode(true));
    w.style.maxHeight = '120px';
    w.scrollLeft = 300;
    w.scrollTop = 60;
    const box = w.getBoundingClientRect();
    const colHead = w.querySelector('thead th:nth-child(2)').getBoundingClientRect();
    const rowHead = w.querySelector('tbody th[scope=row]').getBoundingClientRect();
    return { scrolled: w.scrollLeft > 0 && w.scrollTop > 0, top: colHead.top - box.top, left: rowHead.left - box.left, th: getComputedStyle(w.querySelector('thead th')).position };
  });
  assert(r.scrolled && Math.abs(r.top) < 2 && Math.abs(r.left) < 2 && r.th === 'sticky', `sticky headers: ${JSON.stringify(r)}`);
});
