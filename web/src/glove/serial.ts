// Web Serial plumbing (docs/gloves.md): the typed subset of the API the live page uses, so a
// fake port can be injected (tests, the simulated glove), and a connection that opens a
// port, runs the read loop, writes command bytes and reports the end of the stream. The
// bytes themselves go to the live worker; nothing here parses them.

/** `SerialPortFilter` of the Web Serial spec. */
export interface SerialPortFilterLike {
  usbVendorId?: number;
  usbProductId?: number;
}

/** `SerialOptions` of the Web Serial spec (what `open` takes). */
export interface SerialOptionsLike {
  baudRate: number;
  dataBits?: number;
  stopBits?: number;
  parity?: 'none' | 'even' | 'odd';
  bufferSize?: number;
  flowControl?: 'none' | 'hardware';
}

/** The part of `SerialPort` used here. */
export interface SerialPortLike {
  open(options: SerialOptionsLike): Promise<void>;
  close(): Promise<void>;
  readonly readable: ReadableStream<Uint8Array> | null;
  readonly writable: WritableStream<Uint8Array> | null;
  getInfo?(): SerialPortFilterLike;
}

/** The part of `navigator.serial` used here. */
export interface SerialLike {
  requestPort(options?: { filters?: SerialPortFilterLike[] }): Promise<SerialPortLike>;
  getPorts?(): Promise<SerialPortLike[]>;
  addEventListener(type: 'disconnect' | 'connect', listener: (ev: Event) => void): void;
  removeEventListener?(type: 'disconnect' | 'connect', listener: (ev: Event) => void): void;
}

/** `navigator.serial` when this browser has Web Serial (Chromium desktop, secure context), else null. */
export function webSerial(nav: Navigator = navigator): SerialLike | null {
  const s = (nav as Navigator & { serial?: SerialLike }).serial;
  return s && typeof s.requestPort === 'function' ? s : null;
}

/** After a disconnect event, how long the read loop may still drain buffered bytes (ms). */
export const DRAIN_MS = 1000;

/** Why a stream ended. */
export type StreamEnd = { kind: 'closed' } | { kind: 'disconnected'; message: string };

/** What a {@link GloveConnection} reports. */
export interface ConnectionEvents {
  /** A chunk of bytes as the port returned it, with the page's receive time (ms). */
  chunk(bytes: Uint8Array, hostTimeMs: number): void;
  /** The read loop ended: closed by us, or the device went away / the stream failed. */
  end(how: StreamEnd): void;
}

/** An open port with its read loop. */
export class GloveConnection {
  private reader: ReadableStreamDefaultReader<Uint8Array> | null = null;
  private closing = false;
  private ended = false;
  private readonly loop: Promise<void>;
  private readonly onDisconnect = (ev: Event): void => {
    const target = (ev as Event & { port?: unknown }).port ?? ev.target;
    if (target !== this.port && target !== null && target !== undefined) return;
    // The read loop still delivers what the port had buffered, then fails; cancel only if it does not.
    this.lost = true;
    setTimeout(() => this.fail('the glove was disconnected'), DRAIN_MS);
  };
  private lost = false;

  private constructor(private readonly serial: SerialLike | null, readonly port: SerialPortLike, private readonly events: ConnectionEvents,
    private readonly now: () => number) {
    serial?.addEventListener('disconnect', this.onDisconnect);
    this.loop = this.read();
  }

  /** Opens `port` at `baudRate` (8N1) and starts reading. */
  static async open(serial: SerialLike | null, port: SerialPortLike, baudRate: number, events: ConnectionEvents,
    now: () => number = () => performance.now()): Promise<GloveConnection> {
    await port.open({ baudRate, dataBits: 8, stopBits: 1, parity: 'none', bufferSize: 4096, flowControl: 'none' });
    return new GloveConnection(serial, port, events, now);
  }

  private async read(): Promise<void> {
    const readable = this.port.readable;
    if (!readable) { this.finish({ kind: 'disconnected', message: 'the port has no readable stream' }); return; }
    this.reader = readable.getReader();
    try {
      for (;;) {
        const { value, done } = await this.reader.read();
        if (done) break;
        if (value && value.byteLength) this.events.chunk(value, this.now());
      }
      this.finish(this.closing ? { kind: 'closed' } : { kind: 'disconnected', message: 'the glove stopped sending (stream closed)' });
    } catch (e) {
      const message = this.lost ? 'the glove was disconnected' : e instanceof Error ? e.message : String(e);
      this.finish(this.closing ? { kind: 'closed' } : { kind: 'disconnected', message });
    } finally {
      try { this.reader.releaseLock(); } catch { /* already released */ }
    }
  }

  private fail(message: string): void {
    if (this.ended) return;
    this.finish({ kind: 'disconnected', message });
    void this.reader?.cancel().catch(() => {});
  }

  private finish(how: StreamEnd): void {
    if (this.ended) return;
    this.ended = true;
    this.serial?.removeEventListener?.('disconnect', this.onDisconnect);
    this.events.end(how);
  }

  /** Writes command bytes (start/stop streaming, settings). */
  async write(bytes: Uint8Array): Promise<void> {
    if (bytes.byteLength === 0) return;
    const w = this.port.writable?.getWriter();
    if (!w) throw new Error('the port cannot be written to');
    try { await w.write(bytes); } finally { w.releaseLock(); }
  }

  /** Stops reading and closes the port. */
  async close(): Promise<void> {
    this.closing = true;
    await this.reader?.cancel().catch(() => {});
    await this.loop;
    await this.port.close().catch(() => {});
  }
}
