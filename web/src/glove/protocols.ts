// The glove protocols the live page offers, as the core's `glove::Protocol` JSON (serde:
// `{"kind":"cyber8","sensors":18,"status_byte":true}`), with the USB filters offered in the
// port chooser and the default link settings (docs/gloves.md).
import type { SerialPortFilterLike } from './serial';

/** The core's `glove::Protocol` (the wire format a glove sends). */
export type GloveProtocol =
  | { kind: 'cyber8'; sensors: 18 | 22; status_byte: boolean }
  | { kind: 'cyber16'; multiplier: number }
  | { kind: 'open-gloves'; analog_max: number };

/** One choice of the protocol menu. */
export interface ProtocolChoice {
  /** Stable key (menu value, settings, calibration key). */
  id: string;
  label: string;
  protocol: GloveProtocol;
  /** Sample rate the glove is set to (Hz). */
  rateHz: number;
  /** Quantisation of the default calibration, for the user (what a count is worth). */
  resolution: string;
}

/** The protocols, GraspDB14's own glove first. */
export const PROTOCOLS: readonly ProtocolChoice[] = [
  { id: 'cyber8', label: 'CyberGlove 8-bit, 18 sensors (GraspDB14)', protocol: { kind: 'cyber8', sensors: 18, status_byte: true }, rateHz: 60, resolution: '8-bit counts (≈ 0.9° per count)' },
  { id: 'cyber8-22', label: 'CyberGlove 8-bit, 22 sensors', protocol: { kind: 'cyber8', sensors: 22, status_byte: true }, rateHz: 60, resolution: '8-bit counts (≈ 0.9° per count)' },
  { id: 'cyber16', label: 'CyberGlove III 16-bit stream', protocol: { kind: 'cyber16', multiplier: 2 }, rateHz: 60, resolution: '12-bit counts (16× finer)' },
  { id: 'opengloves', label: 'OpenGloves / LucidGloves (ASCII)', protocol: { kind: 'open-gloves', analog_max: 1023 }, rateHz: 60, resolution: '10-bit analog values' },
];

/** The choice with key `id` (the first when unknown). */
export function protocolChoice(id: string): ProtocolChoice {
  return PROTOCOLS.find((p) => p.id === id) ?? (PROTOCOLS[0] as ProtocolChoice);
}

/**
 * USB vendor/product ids offered in the port chooser: FTDI FT232 (CyberGlove III and most
 * RS-232 adapters), Prolific PL2303, Silicon Labs CP210x and WCH CH340 (ESP32 boards of
 * LucidGloves), Arduino. The chooser lists only ports matching one of them; "any port"
 * passes no filter.
 */
export const USB_FILTERS: readonly SerialPortFilterLike[] = [
  { usbVendorId: 0x0403, usbProductId: 0x6001 },
  { usbVendorId: 0x0403 },
  { usbVendorId: 0x067b },
  { usbVendorId: 0x10c4 },
  { usbVendorId: 0x1a86 },
  { usbVendorId: 0x2341 },
];

/** Baud rates offered; 115200 is the default of all three protocols. */
export const BAUD_RATES: readonly number[] = [9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600, 1152000];
