// End-to-end: the Live page with a fake `navigator.serial` injected by
// `page.addInitScript`. The fake port streams the bytes a CyberGlove (8-bit, 22 sensors,
// status byte) would send for a generated GraspDB14 trial — encoded in Node by the same WASM
// core — once it receives the start command `S`, in chunks cut at random byte offsets. The
// recording must land in the library with the source's samples (within the 8-bit
// quantisation: half a count of each sensor's gain), and its online segmentation must equal
// the workbench's offline segmentation of the saved trial at R as given. A mid-stream disconnect and a
// reload keep what was received; axe-core finds nothing serious on the page; without Web
// Serial the page says so.
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { assert, assertAxeClean, test } from './harness.mjs';
import { openApp } from './fixtures.mjs';
import { default_calibration_json, GloveBytes, initSync, SynthPlan } from '../../web/src/wasm/pkg/handseg.js';

initSync({ module: readFileSync(resolve('web/src/wasm/pkg/handseg_bg.wasm')) });

const PROTOCOL = { kind: 'cyber8', sensors: 22, status_byte: true };
// A generated controlled-transport trial (the synthetic database, subject 1, seed 11).
const plan = new SynthPlan(1, 'controlled', 11n);
const [SOURCE_NAME, SOURCE_TEXT] = plan.generate(0);
plan.free();
const glove = GloveBytes.simulate(SOURCE_NAME, SOURCE_TEXT, JSON.stringify(PROTOCOL), '');
const BYTES = glove.bytes();
const ENDS = [...glove.record_ends()];
glove.free();
const GAIN = JSON.parse(default_calibration_json(JSON.stringify(PROTOCOL), '', '')).gain_rad_per_count;
const I_AA = 7;

/** Rows of a GraspDB14 text: { switch, angles[23] } per frame. */
function rows(text) {
  return text.trim().split('\n').map((l) => {
    const v = l.trim().split(/\s+/).map(Number);
    return { switch: v[6], angles: v.slice(7, 30) };
  });
}
const SOURCE = rows(SOURCE_TEXT);

/** The fake Web Serial, run in the page before the app (serialised by addInitScript). */
function fakeSerial({ bytes, ends, rateHz, disconnectAfter, seed }) {
  const data = Uint8Array.from(atob(bytes), (c) => c.charCodeAt(0));
  let rnd = seed;
  const random = () => ((rnd = (rnd * 1103515245 + 12345) % 2147483648) / 2147483648);
  const target = new EventTarget();
  const log = { writes: [], sentRecords: 0, sentBytes: 0, opened: null };
  class FakePort {
    constructor() { this.readable = null; this.writable = null; this.timer = null; }
    getInfo() { return { usbVendorId: 0x0403, usbProductId: 0x6001 }; }
    async open(options) {
      log.opened = options;
      this.readable = new ReadableStream({ start: (c) => { this.controller = c; }, cancel: () => clearInterval(this.timer) });
      this.writable = new WritableStream({ write: (chunk) => {
        const b = [...chunk];
        log.writes.push(b);
        if (b.length === 1 && b[0] === 0x53) this.stream();
        if (b.length === 1 && b[0] === 0x03) clearInterval(this.timer);
      } });
    }
    stream() {
      const t0 = performance.now();
      const stop = Math.min(ends.length, disconnectAfter ?? ends.length);
      this.timer = setInterval(() => {
        const due = Math.min(stop, Math.floor(((performance.now() - t0) / 1000) * rateHz));
        const until = due > 0 ? ends[due - 1] : 0;
        // Chunks cut at random offsets (not at record boundaries).
        while (log.sentBytes < until) {
          const n = Math.min(until - log.sentBytes, 1 + Math.floor(random() * 97));
          this.controller.enqueue(data.slice(log.sentBytes, log.sentBytes + n));
          log.sentBytes += n;
        }
        log.sentRecords = due;
        if (due >= stop) {
          clearInterval(this.timer);
          if (disconnectAfter !== null && disconnectAfter !== undefined) {
            const ev = new Event('disconnect');
            Object.defineProperty(ev, 'port', { value: this });
            target.dispatchEvent(ev);
            // The device is gone: what was sent is read, then the stream fails.
            setTimeout(() => this.controller.error(new DOMException('The device has been lost.', 'NetworkError')), 100);
          }
        }
      }, 20);
    }
    async close() { clearInterval(this.timer); }
  }
  const port = new FakePort();
  const serial = {
    requestPort: async (opts) => { log.requestOptions = opts; return port; },
    getPorts: async () => [port],
    addEventListener: (t, l) => target.addEventListener(t, l),
    removeEventListener: (t, l) => target.removeEventListener(t, l),
  };
  Object.defineProperty(Navigator.prototype, 'serial', { configurable: true, get: () => serial });
  window.__fakeSerial = log;
}

const fake = (extra = {}) => ({ bytes: Buffer.from(BYTES).toString('base64'), ends: ENDS, rateHz: 240, disconnectAfter: null, seed: 7, ...extra });

async function openLive(page, url) {
  await openApp(page, url);
  await page.getByRole('tab', { name: 'Live' }).click();
  await page.locator('#page-live').waitFor();
}

const liveState = (page) => page.evaluate(() => window.__handsegLive.state());

/** The stored trial text and raw sidecar of library trial `id`. */
function stored(page, id) {
  return page.evaluate((id) => new Promise((ok, fail) => {
    const r = indexedDB.open('handseg');
    r.onerror = () => fail(r.error);
    r.onsuccess = () => {
      const tx = r.result.transaction(['sources', 'rawSidecars']);
      const a = tx.objectStore('sources').get(id), b = tx.objectStore('rawSidecars').get(id);
      tx.oncomplete = () => { ok({ text: a.result?.trialText ?? null, raw: b.result?.csv ?? null }); r.result.close(); };
    };
  }), id);
}

/** Largest |recorded − source| per column class over the first `n` frames; asserts the quantisation bound. */
function compareSamples(text, n) {
  const got = rows(text);
  assert(got.length === n, `recorded ${got.length} frames, expected ${n}`);
  let maxErr = 0, maxRel = 0;
  for (let f = 0; f < n; f++) {
    const a = got[f].angles, b = SOURCE[f].angles;
    assert(got[f].switch === SOURCE[f].switch, `frame ${f + 1}: switch ${got[f].switch} vs ${SOURCE[f].switch}`);
    for (let c = 0; c < 23; c++) {
      if (c === I_AA) {
        // Never measured: the database's rule from MI-AA and RM-AA (calibration.rs).
        const rule = -2.03226 * a[11] - a[15];
        assert(Math.abs(a[c] - rule) <= 1.5e-5, `frame ${f + 1}: I-AA ${a[c]} vs rule ${rule}`);
        continue;
      }
      const err = Math.abs(a[c] - b[c]);
      maxErr = Math.max(maxErr, err);
      maxRel = Math.max(maxRel, err / GAIN[c]);
      assert(err <= GAIN[c] / 2 + 1e-5, `frame ${f + 1} column ${c}: ${a[c]} vs ${b[c]} (gain ${GAIN[c]})`);
    }
  }
  return { maxErr, maxRel };
}

async function connectAndRecord(page) {
  await page.locator('#live-protocol').selectOption('cyber8-22');
  await page.locator('#live-subject').fill('3');
  await page.locator('#live-subject').dispatchEvent('change');
  await page.locator('#live-setup').selectOption('controlled');
  await page.locator('#live-object').fill('5');
  await page.locator('#live-grasp').fill('11');
  await page.getByRole('button', { name: 'Connect' }).click();
  await page.waitForFunction(() => window.__handsegLive.state().connected);
  await page.getByRole('button', { name: 'Record' }).click();
  await page.waitForFunction(() => window.__handsegLive.state().recording !== null);
  await page.getByRole('button', { name: 'Start stream' }).click();
}

test('live: a fake glove streams a generated trial; the recording equals the source and its online segments the offline ones', async ({ page, url, context }) => {
  await context.addInitScript(fakeSerial, fake());
  await openLive(page, url);
  const note = await page.locator('.serial-note').textContent();
  assert(/Web Serial is available/.test(note ?? ''), `note ${note}`);
  await connectAndRecord(page);
  const log0 = await page.evaluate(() => window.__fakeSerial);
  assert(log0.opened?.baudRate === 115200, `opened ${JSON.stringify(log0.opened)}`);
  assert(Array.isArray(log0.requestOptions?.filters) && log0.requestOptions.filters.some((f) => f.usbVendorId === 0x0403), 'USB filters passed');
  // Segments appear while streaming, before the end.
  await page.waitForFunction(() => window.__handsegLive.state().segments.length > 0, null, { timeout: 30000 });
  const during = await liveState(page);
  assert(during.nFrames < ENDS.length, `a segment appeared while streaming (frame ${during.nFrames} of ${ENDS.length})`);
  await page.waitForFunction((n) => window.__handsegLive.state().nFrames === n, ENDS.length, { timeout: 60000 });
  const streamed = await liveState(page);
  assert(streamed.bad === 0 && streamed.dropped === 0 && streamed.discardedBytes === 0, `counters ${JSON.stringify(streamed)}`);
  assert(streamed.rateHz > 100, `rate ${streamed.rateHz}`);
  assert(streamed.storedChunks > 0, 'chunks stored while recording');
  await page.getByRole('button', { name: 'Stop recording' }).click();
  await page.waitForFunction(() => window.__handsegLive.state().saved.length === 1 && window.__handsegLive.state().last !== null);
  const s0 = await liveState(page);
  const name = s0.saved[0];
  const s = s0.last;
  assert(name === '05_11_ex03-rad-001-grasp-su03.txt', `name ${name}`);
  assert(s.segments.length > 0 && s.segments.every((x) => x.final), 'all segments final after the end');
  const writes = (await page.evaluate(() => window.__fakeSerial.writes)).map((w) => w.join(','));
  assert(writes.includes('83') && writes.includes([0x54, 0x07, 0x80, 0x00, 0x01].join(',')) && writes.includes('85,1'), `commands ${writes.join(' | ')}`);
  const { text, raw } = await stored(page, name);
  assert(text, 'trial text stored');
  const q = compareSamples(text, ENDS.length);
  assert(raw && raw.split('\n').filter(Boolean).length === ENDS.length + 1, 'raw sidecar kept beside the trial');
  console.log(`    samples: ${ENDS.length} frames, max |Δ| ${q.maxErr.toExponential(2)} rad = ${q.maxRel.toFixed(3)} counts (bound 0.5 count)`);
  // The offline segmentation of the saved trial (the workbench) equals the online one.
  await page.getByRole('tab', { name: 'Workbench' }).click();
  await page.locator(`tr[data-id="${name}"]`).dblclick();
  await page.waitForFunction((id) => window.__handseg.state().selectedId === id, name, { timeout: 20000 })
    .catch(async (e) => { throw new Error(`${e.message}\n    state ${JSON.stringify(await page.evaluate(() => window.__handseg.state()))}`); });
  await page.waitForFunction(() => ['done', 'counting'].includes(window.__handseg.seg().status), null, { timeout: 60000 })
    .catch(async (e) => { throw new Error(`${e.message}\n    seg ${JSON.stringify(await page.evaluate(() => window.__handseg.seg()))}`); });
  // Live, R is as given (the radius adapted to the trial needs the whole trial): offline the
  // same with the adaptation off.
  const adapted = await page.evaluate(() => window.__handseg.seg().key);
  await page.locator('input[name=adapt-radius]').uncheck();
  await page.waitForFunction((k) => { const g = window.__handseg.seg(); return g.key !== k && g.key !== null && ['done', 'counting'].includes(g.status); }, adapted, { timeout: 60000 });
  const offline = (await page.evaluate(() => window.__handseg.seg().segments)).map((x) => `${x.startFrame}-${x.endFrame}`).join(' ');
  const online = s.segments.map((x) => `${x.startFrame}-${x.endFrame}`).join(' ');
  assert(offline === online, `online ${online}\n    offline ${offline}`);
  console.log(`    segments: ${s.segments.length} online = offline at R as given`);
});

test('live: a disconnect mid-stream keeps every sample received', async ({ page, url, context }) => {
  const K = Math.floor(ENDS.length / 2);
  await context.addInitScript(fakeSerial, fake({ disconnectAfter: K }));
  await openLive(page, url);
  await connectAndRecord(page);
  await page.waitForFunction(() => window.__handsegLive.state().saved.length === 1 && window.__handsegLive.state().last !== null, null, { timeout: 60000 });
  const s = await liveState(page);
  assert(s.last?.nFrames === K, `last recording ${s.last?.nFrames} frames`);
  assert(!s.connected && s.recording === null, `after the disconnect ${JSON.stringify({ c: s.connected, r: s.recording })}`);
  assert(/disconnected/.test(await page.locator('.live-status').textContent() ?? ''), 'says disconnected');
  const { text } = await stored(page, s.saved[0]);
  compareSamples(text, K);
});

test('live: the live worker runs out of memory mid-recording: replaced, the user told, the recording saved from its stored chunks', async ({ page, url, context }) => {
  // At 20 records a second the source (≈ 5 s at 60 Hz) streams for ≈ 14 s: time for the
  // crash, the recovery and a new recording before the stream ends, also under load.
  await context.addInitScript(fakeSerial, fake({ rateHz: 20 }));
  await openLive(page, url);
  await connectAndRecord(page);
  await page.waitForFunction(() => window.__handsegLive.state().nFrames > 60 && window.__handsegLive.state().storedChunks > 0, null, { timeout: 30000 });
  const worker = page.workers().find((w) => /live\.worker/.test(w.url()));
  assert(worker, 'the live worker runs');
  // Its next message (a chunk) reserves memory until the core's allocator fails (faults.mjs).
  await worker.evaluate((a) => { self.__handsegExhaustMemory = a; }, { chunkMib: 1024, maxChunks: 8 });
  const armedAt = await liveState(page);
  await page.waitForFunction(() => [...document.querySelectorAll('.notice')].some((n) => /live worker stopped/.test(n.textContent ?? '')), null, { timeout: 30000 })
    .catch(async (e) => {
      // Say where the stream stood, so a failure tells a stalled stream from a hook never run.
      const now = await liveState(page);
      const armed = await worker.evaluate(() => '__handsegExhaustMemory' in self).catch((x) => `unknown (${x.message})`);
      const workers = page.workers().map((w) => w.url().split('/').pop()).join(', ');
      throw new Error(`${e.message}\n    frames ${armedAt.nFrames} → ${now.nFrames}, chunks ${armedAt.storedChunks} → ${now.storedChunks}, ` +
        `recording ${now.recording}, hook still armed: ${armed}, workers: ${workers}`);
    });
  const notice = await page.evaluate(() => [...document.querySelectorAll('.notice')].map((n) => n.textContent ?? '').find((t) => /live worker stopped/.test(t)));
  console.log(`    notice: ${notice}`);
  assert(/out of memory/.test(notice) && /Lost: the live segmentation of recording 05_11_ex03-rad-001-grasp-su03\.txt/.test(notice), `names the lost job: ${notice}`);
  await page.waitForFunction(() => window.__handsegLive.state().recovered.length === 1, null, { timeout: 30000 });
  const s = await liveState(page);
  assert(s.recording === null && s.connected, `recording stopped, still connected: ${JSON.stringify({ r: s.recording, c: s.connected })}`);
  const { text } = await stored(page, s.recovered[0]);
  const n = rows(text ?? '').length;
  assert(n > 60, `${n} frames saved from the stored chunks`);
  compareSamples(text, n);
  console.log(`    saved ${n} frames (of the source's ${ENDS.length}) from the chunks stored before the crash`);
  // The new worker records again (the stream goes on).
  await page.getByRole('button', { name: 'Record' }).click();
  await page.waitForFunction(() => window.__handsegLive.state().recording !== null);
  await page.waitForFunction(() => window.__handsegLive.state().nFrames > 10, null, { timeout: 30000 });
  await page.getByRole('button', { name: 'Stop recording' }).click();
  // (`last` is set after the save's library refresh: wait for both.)
  await page.waitForFunction((k) => window.__handsegLive.state().saved.length === k + 1 && window.__handsegLive.state().last?.name !== undefined && window.__handsegLive.state().last.nFrames > 10, s.saved.length, { timeout: 30000 });
  const again = await liveState(page);
  assert(again.last && again.last.nFrames > 10 && again.last.name !== s.recovered[0], `a new recording after the restart: ${JSON.stringify(again.last)}`);
});

test('live: a reload during a recording recovers what was stored', async ({ page, url, context }) => {
  await context.addInitScript(fakeSerial, fake({ rateHz: 60 }));
  await openLive(page, url);
  await connectAndRecord(page);
  await page.waitForFunction(() => window.__handsegLive.state().storedChunks > 3 && window.__handsegLive.state().nFrames > 60, null, { timeout: 30000 });
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForFunction(() => window.__handsegLive?.state().recovered.length === 1, null, { timeout: 30000 });
  const s = await liveState(page);
  const { text } = await stored(page, s.recovered[0]);
  const n = rows(text).length;
  assert(n > 30 && n < ENDS.length, `recovered ${n} frames`);
  compareSamples(text, n);
  const left = await page.evaluate(() => new Promise((ok) => {
    const r = indexedDB.open('handseg');
    r.onsuccess = () => { const q = r.result.transaction('liveRecordings').objectStore('liveRecordings').count(); q.onsuccess = () => { ok(q.result); r.result.close(); }; };
  }));
  assert(left === 0, `${left} recordings left in progress`);
});

test('live: the simulated glove streams a library trial (CyberGlove III 16-bit) into a recording', async ({ page, url }) => {
  await openApp(page, url);
  await page.setInputFiles('input[type=file]', [{ name: SOURCE_NAME, mimeType: 'text/plain', buffer: Buffer.from(SOURCE_TEXT) }]);
  await page.waitForFunction((id) => window.__handseg.state().selectedId === id, SOURCE_NAME);
  await page.getByRole('tab', { name: 'Live' }).click();
  await page.locator('#live-source').selectOption('simulate');
  await page.locator('#live-protocol').selectOption('cyber16');
  await page.locator('#live-speed').selectOption('8');
  await page.getByRole('button', { name: 'Connect' }).click();
  await page.waitForFunction(() => window.__handsegLive.state().connected);
  await page.getByRole('button', { name: 'Record' }).click();
  await page.getByRole('button', { name: 'Start stream' }).click();
  // The simulated trial ends the stream: the recording is saved with every frame.
  await page.waitForFunction(() => window.__handsegLive.state().saved.length === 1 && window.__handsegLive.state().last !== null, null, { timeout: 60000 });
  const s = await liveState(page);
  assert(s.last?.nFrames === SOURCE.length && s.bad === 0 && s.dropped === 0, `frames ${s.last?.nFrames} of ${SOURCE.length}, bad ${s.bad}, dropped ${s.dropped}`);
  const { text } = await stored(page, s.saved[0]);
  assert(text && rows(text).length === SOURCE.length, 'saved');
});

test('live: axe-core finds no serious or critical problem on the Live page', async ({ page, url, context }) => {
  await context.addInitScript(fakeSerial, fake());
  await openLive(page, url);
  await page.locator('.calibration summary').click();
  await assertAxeClean(page, 'Live page');
  // Reachable by keyboard: the tab bar moves with the arrow keys, Connect takes focus.
  await page.getByRole('tab', { name: 'Live' }).focus();
  await page.keyboard.press('Home');
  assert(await page.evaluate(() => document.activeElement?.id) === 'tab-workbench', 'Home to the workbench tab');
  await page.keyboard.press('End');
  assert(await page.evaluate(() => document.activeElement?.id) === 'tab-live', 'End back to Live (the last tab)');
  await page.keyboard.press('Tab');
  assert(await page.evaluate(() => document.activeElement?.closest('#page-live') !== null), 'Tab moves into the Live page');
});

test('live: without Web Serial the page says so and file upload still works', async ({ page, url, context }) => {
  await context.addInitScript(() => { Object.defineProperty(Navigator.prototype, 'serial', { configurable: true, get: () => undefined }); });
  await openLive(page, url);
  const note = await page.locator('.serial-note').textContent();
  assert(/Web Serial is not available/.test(note ?? '') && /Add trials/.test(note ?? ''), `note ${note}`);
  assert(await page.getByRole('button', { name: 'Connect' }).isDisabled(), 'Connect disabled for the serial source');
  await page.setInputFiles('input[type=file]', [{ name: SOURCE_NAME, mimeType: 'text/plain', buffer: Buffer.from(SOURCE_TEXT) }]);
  await page.waitForFunction((id) => window.__handseg.state().trials === 1 && window.__handseg.state().selectedId === id, SOURCE_NAME);
});

test('live: the simulated glove replays a trial at its recorded rate: 60 Hz reads 60 Hz, not its median step', async ({ page, url }) => {
  // The generated trial steps 15–16 ms with dropped samples between, as GraspDB14's do: its
  // median step says 62.5 Hz, its time line 60 Hz.
  const t = SOURCE_TEXT.trim().split('\n').map((l) => { const v = l.trim().split(/\s+/).map(Number); return v[3] * 3600 + v[4] * 60 + v[5]; });
  const mean = (t.length - 1) / (t[t.length - 1] - t[0]);
  const steps = t.slice(1).map((x, k) => x - t[k]).sort((a, b) => a - b);
  const median = 1 / steps[Math.floor(steps.length / 2)];
  assert(Math.abs(mean - 60) < 0.5 && median > 62, `the source: mean ${mean.toFixed(2)} Hz, median step ${median.toFixed(2)} Hz`);
  await openApp(page, url);
  await page.setInputFiles('input[type=file]', [{ name: SOURCE_NAME, mimeType: 'text/plain', buffer: Buffer.from(SOURCE_TEXT) }]);
  await page.waitForFunction((id) => window.__handseg.state().selectedId === id, SOURCE_NAME);
  await page.getByRole('tab', { name: 'Live' }).click();
  await page.locator('#live-source').selectOption('simulate');
  await page.getByRole('button', { name: 'Connect' }).click();
  await page.waitForFunction(() => window.__handsegLive.state().connected);
  await page.getByRole('button', { name: 'Start stream' }).click();
  await page.waitForFunction(() => window.__handsegLive.state().nFrames > 0);
  const readings = [], shown = [];
  for (const ms of [2200, 2700, 3200, 3700]) {
    await page.waitForTimeout(ms - (readings.length ? [2200, 2700, 3200, 3700][readings.length - 1] : 0));
    const [s, text] = await Promise.all([liveState(page), page.locator('.live-counters').textContent()]);
    if (s.connected) { readings.push(s.rateHz); shown.push(text ?? ''); }
  }
  assert(readings.length >= 2, `${readings.length} readings while the trial streamed`);
  const sorted = [...readings].sort((a, b) => a - b);
  const measured = sorted.length > 2 ? (sorted[1] + sorted[sorted.length - 2]) / 2 : (sorted[0] + sorted[1]) / 2;
  console.log(`    live rate: ${readings.map((r) => r.toFixed(1)).join(', ')} Hz (trial ${mean.toFixed(2)} Hz, median step ${median.toFixed(1)} Hz)`);
  assert(Math.abs(measured - mean) < 1.5, `measured ${measured.toFixed(2)} Hz for a ${mean.toFixed(2)} Hz trial`);
  assert(shown.some((t) => /rate\s*(59|60|61)\.\d Hz/.test(t)), `the counters show ${shown.join(' | ')}`);
  // Once the trial has been sent the stream ends, and the rate reads 0 (not the last window's).
  await page.waitForFunction(() => !window.__handsegLive.state().connected, null, { timeout: 30000 });
  assert((await liveState(page)).rateHz === 0 && /rate\s*0\.0 Hz/.test(await page.locator('.live-counters').textContent() ?? ''), 'the rate after the end');
});
