// The Live page (docs/gloves.md): a data glove over Web Serial, or the simulated glove
// streaming a library trial as bytes of a chosen protocol. The page owns the port and the
// storage; the live worker (`worker/live.worker.ts`) owns framing, calibration, forward
// kinematics and the online segmentation, so the page never waits on them. Recording:
// every received chunk is stored in IndexedDB as it arrives (batched every FLUSH_MS), so a
// disconnect or a reload keeps what was received; an interrupted recording is replayed and
// saved on the next start. A finished recording lands in the library as a GraspDB14 trial
// (named as the database names its files) with its raw values beside it.
// Layout: the live hand and the SSSM so far first and large, the status and counters over
// them; the source, recording and calibration forms in a column beside them.
import { ingestSummary } from './live-save';
import type { Page, PageHost } from './page';
import { restartNotice } from '../worker/client';
import { coreParamsJson } from '../model/seg-params';
import type { TrialEntry } from '../model/library';
import type { LiveChunk, LiveRecording } from '../store/db';
import { LiveClient } from '../worker/live-client';
import type { LiveSegment } from '../model/segmentation';
import type { LiveSnapshot } from '../worker/live-protocol';
import { freeName, nextRecordingName, type RecordingMeta } from '../glove/naming';
import { BAUD_RATES, PROTOCOLS, protocolChoice, USB_FILTERS, type ProtocolChoice } from '../glove/protocols';
import { GloveConnection, webSerial, type SerialLike, type SerialPortLike, type StreamEnd } from '../glove/serial';
import { SimulatedPort } from '../glove/simulated-port';
import { CalibrationPanel } from '../view/calibration-panel';
import { h } from '../view/dom';
import { HandView, webgl2Available } from '../view/hand3d';
import { HandTools } from '../view/hand-tools';
import { LiveSssmView } from '../view/live-sssm';
import { shortName } from '../view/library-view';
import { RateMeter } from '../model/rate-meter';

/** Stored chunks are written at most this often (ms): a reload loses at most this much. */
export const FLUSH_MS = 250;
/** The SSSM picture is refreshed this often while streaming (ms). */
const MASK_MS = 500;

/** What the end-to-end tests read (window.__handsegLive). */
export interface LiveState {
  connected: boolean;
  streaming: boolean;
  recording: string | null;
  nFrames: number;
  good: number; bad: number; dropped: number; discardedBytes: number;
  rateHz: number;
  segments: LiveSegment[];
  /** Recordings saved to the library since the page started, by name. */
  saved: string[];
  /** Interrupted recordings recovered at start, by name. */
  recovered: string[];
  /** Chunks written to IndexedDB for the current recording. */
  storedChunks: number;
  /** The last recording saved: its name, frames and online segments after its end. */
  last: { name: string; nFrames: number; segments: LiveSegment[] } | null;
}

declare global {
  interface Window {
    /** For end-to-end tests: the Live page's state. */
    __handsegLive?: { state(): LiveState };
  }
}

interface Protocol {
  info: { channels: string[]; measured_columns: number[]; start: number[]; stop: number[]; setup: number[][]; baud_rate: number };
}

export class LivePage implements Page {
  readonly id = 'live';
  readonly label = 'Live';
  readonly root: HTMLElement;
  private liveClient: LiveClient | null = null;
  private protocolLoaded = false;
  private readonly serial: SerialLike | null = webSerial();
  private connection: GloveConnection | null = null;
  /** Counts Connect clicks, so a Disconnect that finishes closing after a new Connect leaves the new connection be. */
  private connectAttempt = 0;
  private simulated: SimulatedPort | null = null;
  private streaming = false;
  private choice: ProtocolChoice = PROTOCOLS[0] as ProtocolChoice;
  private info: Protocol['info'] | null = null;
  private calibrationJson = '';
  private snapshot: LiveSnapshot | null = null;
  private recording: LiveRecording | null = null;
  private seq = 0;
  private queue: LiveChunk[] = [];
  private flushTimer: ReturnType<typeof setTimeout> | null = null;
  private flushing: Promise<void> = Promise.resolve();
  private storedChunks = 0;
  private readonly saved: string[] = [];
  private readonly recovered: string[] = [];
  private last: LiveState['last'] = null;
  private ready: Promise<void>;
  private hand: HandView | null = null;
  private nJoints = 25;
  private framed = false;
  private visible = false;
  private looping = false;
  private maskTimer: ReturnType<typeof setInterval> | null = null;
  /** Frames received per second, over the last two seconds of snapshots. */
  private readonly rate = new RateMeter();
  private readonly calibration: CalibrationPanel;

  // Controls.
  private readonly sourceSelect: HTMLSelectElement;
  private readonly protocolSelect: HTMLSelectElement;
  private readonly baudSelect: HTMLSelectElement;
  private readonly anyPort: HTMLInputElement;
  private readonly trialSelect: HTMLSelectElement;
  private readonly speedSelect: HTMLSelectElement;
  private readonly connectButton: HTMLButtonElement;
  private readonly streamButton: HTMLButtonElement;
  private readonly recordButton: HTMLButtonElement;
  private readonly gloveInput: HTMLInputElement;
  private readonly meta: { setup: HTMLSelectElement; subject: HTMLInputElement; object: HTMLInputElement; grasp: HTMLInputElement; action: HTMLSelectElement; hand: HTMLSelectElement };
  private readonly serialNote: HTMLElement;
  private readonly statusLine: HTMLElement;
  private readonly counters: HTMLElement;
  private readonly delayNote: HTMLElement;
  private readonly viewport: HTMLElement;
  /** The live hand's canvas box, under its tool row. */
  private readonly handStage: HTMLElement;
  private readonly handTools: HandTools;
  private readonly sssm: LiveSssmView;
  private readonly segmentList: HTMLOListElement;
  private readonly segmentsSummary: HTMLElement;

  constructor(private readonly host: PageHost) {
    const field = (label: string, control: HTMLElement, id: string) => {
      control.id = id;
      return h('div', { class: 'field' }, h('label', { for: id }, label), control);
    };
    this.serialNote = h('p', { class: 'serial-note', role: 'note' });
    this.sourceSelect = h('select', {});
    for (const [v, t] of [['serial', 'Glove (Web Serial)'], ['simulate', 'Simulated glove (library trial)']]) this.sourceSelect.append(h('option', { value: v }, t));
    this.protocolSelect = h('select', {});
    for (const p of PROTOCOLS) this.protocolSelect.append(h('option', { value: p.id }, p.label));
    this.baudSelect = h('select', {});
    for (const b of BAUD_RATES) this.baudSelect.append(h('option', { value: String(b), selected: b === 115200 }, String(b)));
    this.anyPort = h('input', { type: 'checkbox' });
    this.trialSelect = h('select', {});
    this.speedSelect = h('select', {});
    for (const s of [1, 2, 4, 8]) this.speedSelect.append(h('option', { value: String(s) }, `${s}× the trial's rate`));
    this.connectButton = h('button', { type: 'button', class: 'primary' }, 'Connect');
    this.streamButton = h('button', { type: 'button', disabled: true }, 'Start stream');
    this.recordButton = h('button', { type: 'button', disabled: true }, 'Record');
    this.gloveInput = h('input', { type: 'text', value: 'glove 1' });
    this.meta = {
      setup: h('select', {}), subject: h('input', { type: 'number', min: 1, max: 99, value: 1 }),
      object: h('input', { type: 'number', min: 0, max: 99, value: 1 }), grasp: h('input', { type: 'number', min: 1, max: 33, value: 1 }),
      action: h('select', {}), hand: h('select', {}),
    };
    for (const [v, t] of [['controlled', 'controlled (ex03)'], ['uncontrolled', 'uncontrolled (ex01)'], ['single-action', 'single action (ex02)'], ['calibration', 'calibration']]) this.meta.setup.append(h('option', { value: v }, t));
    for (const [v, t] of [['o', 'open'], ['i', 'interaction'], ['s', 'close'], ['f', 'close tightly']]) this.meta.action.append(h('option', { value: v }, t));
    for (const [v, t] of [['r', 'right'], ['l', 'left']]) this.meta.hand.append(h('option', { value: v }, t));
    this.statusLine = h('p', { class: 'live-status', role: 'status', 'aria-live': 'polite' }, 'not connected');
    this.counters = h('dl', { class: 'live-counters' });
    this.delayNote = h('p', { class: 'live-delay' });
    const reset = h('button', { type: 'button', title: 'Frame the hand again' }, 'Reset view');
    reset.addEventListener('click', () => { this.hand?.resetCamera(); this.framed = false; this.drawHand(); });
    this.handTools = new HandTools({ style: 'mesh', hand: 'right' }, (c) => { this.hand?.setStyle(c.style); this.hand?.setHand(c.hand); }, reset);
    this.handStage = h('div', { class: 'viewport-stage' });
    this.viewport = h('section', { class: 'viewport live-hand', 'aria-label': 'Live 3D hand' }, this.handTools.root, this.handStage);
    this.segmentList = h('ol', { class: 'live-segments', 'aria-label': 'Segments so far' });
    this.segmentsSummary = h('summary', {}, 'Segments so far (0) and their delay');
    this.sssm = new LiveSssmView(h('details', { class: 'live-more' }, this.segmentsSummary, this.segmentList, this.delayNote));
    this.calibration = new CalibrationPanel({
      capturePose: () => this.capturePose(),
      fit: (json, flat, fist) => this.live.calibration({ op: 'fit', json, flatRaw: flat, fistRaw: fist }),
      table: async (json, tableName, csv) => (await this.live.calibration({ op: 'table', json, tableName, csv })).json,
      save: (json) => this.saveCalibration(json),
      reset: () => this.loadCalibration(true),
      changed: (json) => { this.calibrationJson = json; this.restartPreview(); },
    });

    const simOnly = h('div', { class: 'sim-only' }, field('Trial', this.trialSelect, 'live-trial'), field('Speed', this.speedSelect, 'live-speed'));
    const serialOnly = h('div', { class: 'serial-only' }, field('Baud rate', this.baudSelect, 'live-baud'),
      h('div', { class: 'field check' }, this.anyPort, h('label', { for: 'live-any-port' }, 'any serial port (no USB filter)')));
    this.anyPort.id = 'live-any-port';
    const sourceBox = h('fieldset', { class: 'live-source' }, h('legend', {}, 'Source'),
      field('Source', this.sourceSelect, 'live-source'), field('Protocol', this.protocolSelect, 'live-protocol'), serialOnly, simOnly,
      h('div', { class: 'buttons' }, this.connectButton, this.streamButton));
    const metaBox = h('fieldset', { class: 'live-meta' }, h('legend', {}, 'Recording'),
      field('Glove', this.gloveInput, 'live-glove'), field('Person (subject)', this.meta.subject, 'live-subject'),
      field('Set-up', this.meta.setup, 'live-setup'), field('Object id', this.meta.object, 'live-object'),
      field('Grasp type (Feix id)', this.meta.grasp, 'live-grasp'), field('Action (ex02)', this.meta.action, 'live-action'),
      field('Hand (ex02)', this.meta.hand, 'live-hand'), h('div', { class: 'buttons' }, this.recordButton));
    const side = h('div', { class: 'live-side', role: 'region', 'aria-label': 'Source, recording and calibration' },
      this.serialNote, sourceBox, metaBox, this.calibration.root);
    const views = h('div', { class: 'live-views' }, this.viewport, this.sssm.root);
    this.root = h('div', { class: 'live-page' },
      h('div', { class: 'live-main' }, h('div', { class: 'live-head' }, this.statusLine, this.counters), views), side);

    const sync = () => {
      const sim = this.sourceSelect.value === 'simulate';
      simOnly.hidden = !sim;
      serialOnly.hidden = sim;
    };
    this.sourceSelect.addEventListener('change', () => { sync(); this.updateSerialNote(); });
    this.protocolSelect.addEventListener('change', () => void this.setProtocol(this.protocolSelect.value));
    this.gloveInput.addEventListener('change', () => void this.loadCalibration(false));
    this.meta.subject.addEventListener('change', () => void this.loadCalibration(false));
    this.connectButton.addEventListener('click', () => void (this.connection ? this.disconnect() : this.connect()));
    this.streamButton.addEventListener('click', () => void this.toggleStream());
    this.recordButton.addEventListener('click', () => void (this.recording ? this.stopRecording('stopped') : this.startRecording()));
    host.onLibraryChange(() => this.renderTrials());
    sync();
    this.updateSerialNote();
    this.renderCounters();
    this.renderDelay();
    window.__handsegLive = { state: () => this.state() };
    this.ready = this.init();
  }

  /** At start only the store is read: the live worker starts when the page is first shown or a recording must be recovered. */
  private async init(): Promise<void> {
    await this.recover();
  }

  /** The live worker, started on first use. */
  private get live(): LiveClient {
    if (!this.liveClient) {
      const c = new LiveClient();
      c.onSnapshot = (s) => this.onSnapshot(s);
      c.onError = (m) => this.host.notify(`live: ${m}`, 'warn');
      c.onCrash = (m, session) => void this.onLiveCrash(m, session);
      this.liveClient = c;
    }
    return this.liveClient;
  }

  /**
   * The live worker died and was replaced: says which session was lost; a recording stops and
   * is saved from its stored chunks (as after a reload); a connected preview starts again.
   */
  private async onLiveCrash(message: string, session: number): Promise<void> {
    const rec = this.recording;
    const lost = rec ? `the live segmentation of recording ${rec.name}` : session >= 0 ? 'the live preview' : null;
    this.host.notify(`${restartNotice('live worker', message, lost ? [lost] : [])}${rec ? ' The recording stops and is saved from the data stored so far.' : ''}`, 'warn');
    if (rec) {
      this.recording = null;
      if (this.flushTimer !== null) { clearTimeout(this.flushTimer); this.flushTimer = null; }
      await this.flush();
      this.syncButtons();
      await this.recover();
      this.statusLine.textContent = `live worker restarted; recording ${rec.name} saved from its stored data`;
    }
    this.restartPreview();
  }

  private updateSerialNote(): void {
    if (this.serial) {
      this.serialNote.textContent = 'Web Serial is available: Connect asks for the glove’s port.';
      this.serialNote.classList.remove('warn');
    } else {
      this.serialNote.textContent = 'Web Serial is not available in this browser (it needs Chrome, Edge or Opera on a desktop, over https or localhost). ' +
        'Use the simulated glove here, or add recorded trials with “Add trials…” (file upload works everywhere).';
      this.serialNote.classList.add('warn');
    }
    const needSerial = this.sourceSelect.value === 'serial' && !this.serial;
    this.connectButton.disabled = needSerial && !this.connection;
  }

  private state(): LiveState {
    const s = this.snapshot;
    return {
      connected: this.connection !== null, streaming: this.streaming, recording: this.recording?.name ?? null,
      nFrames: s?.nFrames ?? 0, good: s?.good ?? 0, bad: s?.bad ?? 0, dropped: s?.dropped ?? 0, discardedBytes: s?.discardedBytes ?? 0,
      rateHz: this.rate.hz, segments: s?.segments ?? [], saved: [...this.saved], recovered: [...this.recovered], storedChunks: this.storedChunks, last: this.last,
    };
  }

  shown(): void {
    this.visible = true;
    if (!this.protocolLoaded) {
      this.protocolLoaded = true;
      this.ready = this.ready.then(() => this.setProtocol(this.choice.id));
    }
    this.renderTrials();
    if (!this.hand && webgl2Available()) {
      void this.host.client.request('hello', {}).then((hello) => {
        if (this.hand) return;
        try {
          this.hand = new HandView(this.handStage, hello.skeleton, this.handTools.choice);
          this.nJoints = hello.skeleton.jointNames.length;
          this.drawHand();
        } catch (e) {
          this.handStage.append(h('p', { class: 'no-webgl', role: 'note' }, `3D view unavailable: ${e instanceof Error ? e.message : String(e)}`));
        }
      });
    } else if (!this.hand && !this.viewport.querySelector('.no-webgl')) {
      this.handStage.append(h('p', { class: 'no-webgl', role: 'note' }, '3D view unavailable: no WebGL2 in this browser.'));
    }
    if (this.looping) return;
    this.looping = true;
    const loop = () => {
      if (!this.visible) { this.looping = false; return; }
      this.hand?.renderIfNeeded();
      requestAnimationFrame(loop);
    };
    requestAnimationFrame(loop);
  }

  hidden(): void {
    this.visible = false;
  }

  private renderTrials(): void {
    const keep = this.trialSelect.value;
    const entries: readonly TrialEntry[] = this.host.entries();
    this.trialSelect.replaceChildren(...entries.map((e) => h('option', { value: e.id, selected: e.id === keep, title: `${e.id}, ${e.summary.nFrames} frames` }, shortName(e.id))));
    if (entries.length === 0) this.trialSelect.append(h('option', { value: '' }, 'the library is empty'));
  }

  private metaValue(): RecordingMeta {
    const num = (el: HTMLInputElement, lo: number, hi: number, fallback: number) => {
      const v = Math.round(Number(el.value));
      return Number.isFinite(v) ? Math.min(hi, Math.max(lo, v)) : fallback;
    };
    return {
      setup: this.meta.setup.value as RecordingMeta['setup'], subject: num(this.meta.subject, 1, 99, 1), objectId: num(this.meta.object, 0, 99, 1),
      graspId: num(this.meta.grasp, 1, 33, 1), action: this.meta.action.value as RecordingMeta['action'], hand: this.meta.hand.value as RecordingMeta['hand'],
    };
  }

  // --- protocol and calibration ----------------------------------------------------------

  private async setProtocol(id: string): Promise<void> {
    this.choice = protocolChoice(id);
    this.protocolSelect.value = this.choice.id;
    this.info = JSON.parse((await this.live.calibration({ op: 'info', protocol: this.choice.protocol })).json) as Protocol['info'];
    this.baudSelect.value = String(this.info.baud_rate);
    await this.loadCalibration(false);
  }

  private calibrationKey(): string {
    return `${this.choice.id}|${this.gloveInput.value.trim()}|${this.metaValue().subject}`;
  }

  /** The saved calibration of this glove and person, else (or with `reset`) the protocol's default. */
  private async loadCalibration(reset: boolean): Promise<void> {
    const key = this.calibrationKey();
    const saved = reset ? undefined : (await this.host.store.calibrations()).find((c) => c.key === key);
    let json: string;
    try {
      json = saved ? (await this.live.calibration({ op: 'check', protocol: this.choice.protocol, json: saved.json })).json : '';
    } catch (e) {
      this.host.notify(`saved calibration not usable (${e instanceof Error ? e.message : String(e)}); defaults used`, 'warn');
      json = '';
    }
    if (!json) json = (await this.live.calibration({ op: 'default', protocol: this.choice.protocol, glove: this.gloveInput.value.trim(), person: String(this.metaValue().subject) })).json;
    this.calibrationJson = json;
    this.calibration.set(json, this.info?.measured_columns ?? []);
    this.restartPreview();
  }

  private async saveCalibration(json: string): Promise<void> {
    const glove = this.gloveInput.value.trim(), person = String(this.metaValue().subject);
    const cal = { ...(JSON.parse(json) as Record<string, unknown>), glove, person };
    const text = JSON.stringify(cal);
    await this.host.store.putCalibration({ key: this.calibrationKey(), protocolId: this.choice.id, glove, person, json: text, savedAt: Date.now() });
    this.calibrationJson = text;
    this.calibration.set(text, this.info?.measured_columns ?? []);
  }

  /** Captures one second of the stream and returns its mean raw counts. */
  private async capturePose(): Promise<Float64Array> {
    if (!this.streaming) throw new Error('start the stream first');
    const from = this.snapshot?.nFrames ?? 0;
    await new Promise((ok) => setTimeout(ok, 1000));
    const to = this.snapshot?.nFrames ?? 0;
    if (to <= from) throw new Error('no frames arrived in that second');
    return this.live.rawMeans(from, to);
  }

  // --- connection ------------------------------------------------------------------------

  private async connect(): Promise<void> {
    this.connectAttempt += 1;
    await this.ready;
    const choice = this.choice;
    let port: SerialPortLike;
    try {
      if (this.sourceSelect.value === 'simulate') {
        const id = this.trialSelect.value;
        const source = id ? await this.host.store.source(id) : undefined;
        if (!source) { this.host.notify('choose a library trial to simulate', 'warn'); return; }
        const stream = await this.live.simulate(id, source.trialText, choice.protocol, this.calibrationJson);
        const info = this.info;
        this.simulated = new SimulatedPort({ ...stream, start: new Uint8Array(info?.start ?? []), stop: new Uint8Array(info?.stop ?? []) }, Number(this.speedSelect.value) || 1);
        port = this.simulated;
      } else {
        if (!this.serial) return;
        port = await this.serial.requestPort(this.anyPort.checked ? {} : { filters: [...USB_FILTERS] });
      }
      this.connection = await GloveConnection.open(this.sourceSelect.value === 'simulate' ? null : this.serial, port, Number(this.baudSelect.value) || 115200, {
        chunk: (bytes, t) => this.onChunk(bytes, t),
        end: (how) => void this.onEnd(how),
      });
    } catch (e) {
      const m = e instanceof Error ? e.message : String(e);
      this.statusLine.textContent = /No port selected|NotFoundError/i.test(m) ? 'no port chosen' : `could not connect: ${m}`;
      this.simulated = null;
      return;
    }
    this.streaming = choice.protocol.kind === 'open-gloves';
    this.restartPreview();
    for (const cmd of this.info?.setup ?? []) await this.connection.write(new Uint8Array(cmd)).catch(() => {});
    this.statusLine.textContent = `connected (${choice.label}${this.simulated ? ', simulated' : `, ${this.baudSelect.value} baud`})`;
    this.syncButtons();
    this.startMaskTimer();
  }

  private async disconnect(): Promise<void> {
    if (this.recording) await this.stopRecording('stopped');
    const c = this.connection;
    const streaming = this.streaming;
    const attempt = this.connectAttempt;
    this.connection = null;
    this.streaming = false;
    this.syncButtons();
    if (c) {
      if (streaming) await c.write(new Uint8Array(this.info?.stop ?? [])).catch(() => {});
      await c.close();
    }
    // A Connect clicked while the port closed owns the page's state now.
    if (this.connectAttempt !== attempt) return;
    this.simulated = null;
    this.statusLine.textContent = 'not connected';
    this.streamEnded();
    this.syncButtons();
  }

  /** No more frames come: the rate reads 0 (not the last window's, which ran into the end). */
  private streamEnded(): void {
    this.rate.reset();
    this.renderCounters();
  }

  private async toggleStream(): Promise<void> {
    const c = this.connection;
    if (!c) return;
    try {
      await c.write(new Uint8Array((this.streaming ? this.info?.stop : this.info?.start) ?? []));
      this.streaming = !this.streaming;
    } catch (e) {
      this.host.notify(`could not write to the glove: ${e instanceof Error ? e.message : String(e)}`, 'warn');
    }
    this.syncButtons();
  }

  private syncButtons(): void {
    const on = this.connection !== null;
    this.connectButton.textContent = on ? 'Disconnect' : 'Connect';
    this.streamButton.disabled = !on || this.choice.protocol.kind === 'open-gloves';
    this.streamButton.textContent = this.streaming ? 'Stop stream' : 'Start stream';
    this.recordButton.disabled = !on && !this.recording;
    this.recordButton.textContent = this.recording ? 'Stop recording' : 'Record';
    this.recordButton.classList.toggle('recording', this.recording !== null);
    this.protocolSelect.disabled = on;
    this.sourceSelect.disabled = on;
    this.calibration.setCanCapture(on && this.streaming);
    this.updateSerialNote();
  }

  /** A fresh preview session (not recording) for the current protocol and calibration. */
  private restartPreview(): void {
    if (this.recording || !this.connection) return;
    this.live.start(this.choice.protocol, this.calibrationJson, coreParamsJson(this.host.segParams()));
    this.resetView();
  }

  private resetView(): void {
    this.snapshot = null;
    this.sssm.clear();
    this.rate.reset();
    this.framed = false;
    this.renderSnapshot();
  }

  private onChunk(bytes: Uint8Array, hostTimeMs: number): void {
    this.live.chunk(bytes, hostTimeMs);
    if (!this.recording) return;
    this.queue.push({ recording: this.recording.id, seq: this.seq++, hostTimeMs, bytes: bytes.slice() });
    if (this.flushTimer === null) this.flushTimer = setTimeout(() => { this.flushTimer = null; void this.flush(); }, FLUSH_MS);
  }

  /** Writes the queued chunks (in order, one transaction at a time). */
  private flush(): Promise<void> {
    const batch = this.queue;
    this.queue = [];
    this.flushing = this.flushing.then(async () => {
      try {
        await this.host.store.putChunks(batch);
        this.storedChunks += batch.length;
      } catch (e) {
        this.host.notify(`could not store received data: ${e instanceof Error ? e.message : String(e)}`, 'warn');
      }
    });
    return this.flushing;
  }

  private async onEnd(how: StreamEnd): Promise<void> {
    if (how.kind === 'closed') return;
    const wasRecording = this.recording !== null;
    this.connection = null;
    this.streaming = false;
    this.simulated = null;
    this.statusLine.textContent = `disconnected: ${how.message}`;
    this.streamEnded();
    if (wasRecording) await this.stopRecording('disconnected');
    this.syncButtons();
  }

  // --- recording -------------------------------------------------------------------------

  private takenNames(): Set<string> {
    return new Set(this.host.entries().map((e) => e.id));
  }

  private async startRecording(): Promise<void> {
    if (!this.connection) return;
    const name = nextRecordingName(this.metaValue(), this.takenNames());
    const rec: LiveRecording = {
      id: `rec-${Date.now()}-${Math.floor(Math.random() * 1e6)}`, name, protocolId: this.choice.id, protocolJson: JSON.stringify(this.choice.protocol),
      calibrationJson: this.calibrationJson, paramsJson: coreParamsJson(this.host.segParams()), rateHz: this.choice.rateHz, startedAt: Date.now(),
    };
    await this.host.store.putRecording(rec);
    this.recording = rec;
    this.seq = 0;
    this.storedChunks = 0;
    this.live.start(this.choice.protocol, rec.calibrationJson, rec.paramsJson);
    this.resetView();
    this.statusLine.textContent = `recording ${name}`;
    this.syncButtons();
  }

  private async stopRecording(why: 'stopped' | 'disconnected'): Promise<void> {
    const rec = this.recording;
    if (!rec) return;
    this.recording = null;
    if (this.flushTimer !== null) { clearTimeout(this.flushTimer); this.flushTimer = null; }
    await this.flush();
    this.syncButtons();
    try {
      const done = await this.live.finish(rec.name, rec.rateHz);
      this.onSnapshot(done.snapshot, true);
      const name = await this.save(rec, done.trialText, done.rawCsv);
      const n = done.snapshot.nFrames;
      if (name) this.last = { name, nFrames: n, segments: done.snapshot.segments };
      this.statusLine.textContent = why === 'disconnected' ? `disconnected: ${n} frames saved as ${name ?? '(nothing received)'}` : `saved ${n} frames as ${name ?? '(nothing received)'}`;
    } catch (e) {
      this.host.notify(`the recording could not be saved (its data stays stored and is recovered on the next start): ${e instanceof Error ? e.message : String(e)}`, 'warn');
      return;
    }
    this.restartPreview();
  }

  /** Stores a finished recording in the library (or drops an empty one); returns its name. */
  private async save(rec: LiveRecording, trialText: string, rawCsv: string): Promise<string | null> {
    if (!trialText) {
      await this.host.store.completeRecording(rec.id, null, null, null);
      return null;
    }
    const name = freeName(rec.name, this.takenNames());
    const summary = await ingestSummary(this.host, name, trialText);
    await this.host.store.completeRecording(rec.id, { id: name, summary, annotation: null, addedAt: Date.now() },
      { id: name, trialText, annotation: null }, { id: name, csv: rawCsv, protocolJson: rec.protocolJson, calibrationJson: rec.calibrationJson });
    this.saved.push(name);
    await this.host.refresh();
    this.host.notify(`recording saved: ${name}`);
    return name;
  }

  /** Replays and saves recordings a reload or crash interrupted (their chunks were stored). */
  private async recover(): Promise<void> {
    for (const rec of await this.host.store.recordings()) {
      try {
        const chunks = await this.host.store.chunks(rec.id);
        this.live.start(JSON.parse(rec.protocolJson) as ProtocolChoice['protocol'], rec.calibrationJson, rec.paramsJson);
        this.live.replay(chunks.map((c) => ({ bytes: c.bytes, hostTimeMs: c.hostTimeMs })));
        const done = await this.live.finish(rec.name, rec.rateHz);
        const name = await this.save(rec, done.trialText, done.rawCsv);
        if (name) {
          this.recovered.push(name);
          this.host.notify(`recovered an interrupted recording: ${name} (${done.snapshot.nFrames} frames)`);
        }
      } catch (e) {
        this.host.notify(`an interrupted recording could not be recovered: ${e instanceof Error ? e.message : String(e)}`, 'warn');
      }
    }
  }

  // --- drawing ---------------------------------------------------------------------------

  private startMaskTimer(): void {
    if (this.maskTimer !== null) return;
    this.maskTimer = setInterval(() => {
      if (!this.connection && !this.recording) { if (this.maskTimer !== null) clearInterval(this.maskTimer); this.maskTimer = null; return; }
      if (this.visible) this.live.requestMask(this.sssm.wantedCells);
    }, MASK_MS);
  }

  private onSnapshot(s: LiveSnapshot, final = false): void {
    this.snapshot = s;
    if (!final) this.rate.add(performance.now(), s.nFrames);
    this.renderSnapshot(s.mask ? { size: s.maskSize, data: s.mask } : null);
  }

  private drawHand(): void {
    const joints = this.snapshot?.jointsMm ?? null;
    if (!this.hand) return;
    this.hand.setFrame(joints, this.nJoints, 0);
    if (!joints) return;
    // The first frames of a stream start the framing afresh; later ones widen it as the hand moves.
    if (!this.framed) { this.hand.clearFraming(); this.framed = true; }
    this.hand.frameFrame(joints, this.nJoints);
  }

  private renderSnapshot(mask: { size: number; data: Uint8Array } | null = null): void {
    this.drawHand();
    this.renderCounters();
    this.renderDelay();
    this.renderSegments();
    this.sssm.set(mask, this.snapshot?.nFrames ?? 0, this.snapshot?.segments ?? []);
  }

  private renderCounters(): void {
    const s = this.snapshot;
    const item = (k: string, v: string) => [h('dt', {}, k), h('dd', {}, v)];
    this.counters.replaceChildren(
      ...item('frames', String(s?.nFrames ?? 0)), ...item('rate', `${this.rate.hz.toFixed(1)} Hz`),
      ...item('bad records', String(s?.bad ?? 0)), ...item('dropped', String(s?.dropped ?? 0)),
      ...item('discarded bytes', String(s?.discardedBytes ?? 0)), ...item('stored chunks', this.recording ? String(this.storedChunks) : '–'));
  }

  private renderDelay(): void {
    const d = [...(this.snapshot?.delaysFrames ?? [])].sort((a, b) => a - b);
    const rate = this.choice.rateHz;
    const measured = d.length
      ? ` This stream: ${d.length} final segment${d.length === 1 ? '' : 's'}, delay median ${d[Math.floor(d.length / 2)]} frames, max ${d[d.length - 1]} frames (${((d[d.length - 1] ?? 0) / rate).toFixed(1)} s).`
      : '';
    this.delayNote.textContent = 'A segment appears once it is over: pending (dashed) about 6 + band width + 2 frames after its end ' +
      '(real trials: median 7, at most ≈ 500 frames), final (solid, never changes) once no candidate crosses a later cut ' +
      `(median 16–30, at most ≈ 1 100 frames = 18 s at 60 Hz).${measured}`;
  }

  private renderSegments(): void {
    const segs = this.snapshot?.segments ?? [];
    this.segmentsSummary.textContent = `Segments so far (${segs.length}) and their delay`;
    this.segmentList.replaceChildren(...segs.map((s) => h('li', { 'data-start': s.startFrame, 'data-end': s.endFrame, 'data-final': s.final ? 'true' : 'false' },
      `frames ${s.startFrame + 1}–${s.endFrame} ${s.final ? '(final)' : '(pending)'}`)));
  }
}
