// End-to-end: the 3D hand is a skinned mesh (the bundled WebXR generic hand) posed by the
// core's joint positions, rendered by SwiftShader in headless chromium: skin-coloured pixels
// cover a fair share of the view, the camera frames the hand, the mesh follows the playhead
// (the skin's 8 × 8 coverage grid changes between a rest and a grasp frame), the skeleton is
// still a choice, and a left hand is the right one mirrored. The model is one of the app's
// own files: no request leaves the origin.
import { assert, test } from './harness.mjs';
import { graspTrialText, openApp } from './fixtures.mjs';

const file = (name, text) => ({ name, mimeType: 'text/plain', buffer: Buffer.from(text) });
const ID = '01_11_ex03-rad-007-grasp-su03.txt';

/** Sum of the absolute differences of two coverage grids. */
const gridChange = (a, b) => a.reduce((s, v, k) => s + Math.abs(v - (b[k] ?? 0)), 0);
/** The hand's extent: the larger of its box's width and height, as a share of the view. */
const extent = (box) => (box ? Math.max(box[2] - box[0], box[3] - box[1]) : 0);

async function sampleAt(page, frame) {
  await page.evaluate((f) => window.__handseg.seek(f), frame);
  await page.waitForFunction((f) => window.__handseg.state().frame === f, frame);
  return page.evaluate(() => window.__handseg.sample());
}

test('the 3D hand is a skinned mesh that follows the frames; skeleton and left hand are choices', async ({ page, url }) => {
  const requests = [];
  page.on('request', (r) => requests.push(r.url()));
  await page.setViewportSize({ width: 1280, height: 720 });
  await openApp(page, url);
  await page.setInputFiles('input[type=file]', [file(ID, graspTrialText(240))]);
  await page.waitForFunction((id) => window.__handseg.state().selectedId === id && window.__handseg.state().nFrames === 240, ID);
  // The mesh loads once (a bundled file) and is drawn instead of the skeleton.
  await page.waitForFunction(() => window.__handseg.sample()?.drawn === 'mesh', null, { timeout: 20000 });
  const rest = await sampleAt(page, 10);
  assert(!rest.contextLost, 'WebGL context');
  assert(rest.skinPixels > 0.08 * rest.total, `skin covers ${(100 * rest.skinPixels / rest.total).toFixed(1)} % of the view`);
  assert(rest.featurePixels > 30, `feature points drawn over the skin: ${rest.featurePixels} px`);
  assert(extent(rest.handBox) > 0.5, `the camera frames the hand: it spans ${(100 * extent(rest.handBox)).toFixed(0)} % of the view`);
  const grasp = await sampleAt(page, 120);
  const change = gridChange(rest.skinGrid, grasp.skinGrid);
  assert(change > 0.4, `the mesh follows the frame: coverage grid changed by ${change.toFixed(2)}`);
  console.log(`    mesh: skin ${(100 * rest.skinPixels / rest.total).toFixed(1)} % of the view, hand spans ${(100 * extent(rest.handBox)).toFixed(0)} %, rest → grasp grid change ${change.toFixed(2)}`);
  const again = await sampleAt(page, 10);
  assert(gridChange(rest.skinGrid, again.skinGrid) < 1e-9, 'the same frame draws the same hand');
  await page.screenshot({ path: 'tests/e2e/artifacts/hand-mesh.png' });

  // The skeleton: spheres and cylinders, no skin.
  await page.getByRole('button', { name: 'Skeleton' }).click();
  const skel = await sampleAt(page, 10);
  assert(skel.drawn === 'skeleton' && skel.skinPixels < 0.01 * skel.total, `skeleton: ${JSON.stringify({ drawn: skel.drawn, skin: skel.skinPixels })}`);
  assert(skel.featurePixels > 30, 'the skeleton shows the feature points');
  assert(/3D hand \(right, skeleton\)/.test(await page.getAttribute('canvas.hand-canvas', 'aria-label') ?? ''), 'canvas label names the style');

  // A left hand: the mesh again, mirrored (the coverage grid flips left to right, near enough).
  await page.getByRole('button', { name: 'Mesh' }).click();
  await page.getByRole('button', { name: 'Left' }).click();
  await page.waitForFunction(() => /3D hand \(left, mesh\)/.test(document.querySelector('canvas.hand-canvas')?.getAttribute('aria-label') ?? ''), null, { timeout: 20000 });
  const left = await sampleAt(page, 10);
  assert(left.drawn === 'mesh' && left.skinPixels > 0.08 * left.total, `left hand skin ${left.skinPixels}`);
  const mirrored = rest.skinGrid.map((_, k) => rest.skinGrid[Math.floor(k / 8) * 8 + (7 - (k % 8))]);
  assert(gridChange(left.skinGrid, mirrored) < gridChange(left.skinGrid, rest.skinGrid),
    `the left hand is the right one mirrored: ${gridChange(left.skinGrid, mirrored).toFixed(2)} vs ${gridChange(left.skinGrid, rest.skinGrid).toFixed(2)}`);
  assert(requests.every((u) => u.startsWith(url)), `requests leave the origin: ${requests.filter((u) => !u.startsWith(url)).join(', ')}`);
  assert(requests.some((u) => /\/assets\/left-[\w-]+\.glb$/.test(u)) && requests.some((u) => /\/assets\/right-[\w-]+\.glb$/.test(u)), 'both bundled models loaded');
});
