// The renderer's frames over its WebSocket: each binary message is a 40-byte header (libs/render, see
// services/vr-renderer/src/frame_header.hpp) and a JPEG. Frames are decoded, drawn on a canvas, and the code
// in the pixels is read back to measure state-to-photon latency (state stamp to decoded frame, one clock).
import { readFrameCode } from './frame_code.mjs';

export const HEADER_BYTES = 40;

export function parseHeader(buf) {
  const v = new DataView(buf);
  if (buf.byteLength < HEADER_BYTES || v.getUint32(0, true) !== 0x46544456) return null;  // "VDTF"
  return {
    version: v.getUint16(4, true),
    headerBytes: v.getUint16(6, true),
    frame: v.getUint32(8, true),
    stateSequence: v.getUint32(12, true),
    stateStampNs: v.getBigInt64(16, true),
    sentNs: v.getBigInt64(24, true),
    width: v.getUint16(32, true),
    height: v.getUint16(34, true),
    stereo: (v.getUint16(36, true) & 1) === 1,
  };
}

export class RendererStream {
  constructor(url, canvas, onFrame) {
    this.url = url;
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d', { willReadFrequently: true });
    this.onFrame = onFrame;
    this.latest = null;  // the newest decoded ImageBitmap (WebXR draws it)
    this.latestHeader = null;
    this.frames = 0;
    this.decoded = 0;
    this.latenciesMs = [];
    this.busy = false;
    this.pending = null;
    this.connect();
  }

  connect() {
    this.ws = new WebSocket(this.url);
    this.ws.binaryType = 'arraybuffer';
    this.ws.onmessage = (e) => {
      if (typeof e.data === 'string') return;
      this.frames++;
      // Keep only the newest frame while one is decoding: never queue.
      this.pending = e.data;
      if (!this.busy) this.decodeNext();
    };
    this.ws.onclose = () => setTimeout(() => this.connect(), 1000);
  }

  send(obj) {
    if (this.ws.readyState === WebSocket.OPEN) this.ws.send(JSON.stringify(obj));
  }

  async decodeNext() {
    const buf = this.pending;
    this.pending = null;
    if (!buf) return;
    this.busy = true;
    try {
      const h = parseHeader(buf);
      if (!h) return;
      const bitmap = await createImageBitmap(new Blob([new Uint8Array(buf, h.headerBytes)], { type: 'image/jpeg' }));
      if (this.canvas.width !== bitmap.width || this.canvas.height !== bitmap.height) {
        this.canvas.width = bitmap.width;
        this.canvas.height = bitmap.height;
      }
      this.ctx.drawImage(bitmap, 0, 0);
      const code = readFrameCode(this.ctx.getImageData(0, 0, 192, 32));
      const nowUs = (performance.timeOrigin + performance.now()) * 1000;
      let latencyMs = null;
      if (code && code.stampUs > 0) {
        latencyMs = (nowUs - code.stampUs) / 1000;
        this.latenciesMs.push(latencyMs);
        if (this.latenciesMs.length > 5000) this.latenciesMs.shift();
      }
      if (this.latest) this.latest.close();
      this.latest = bitmap;
      this.latestHeader = h;
      this.decoded++;
      this.onFrame?.(h, code, latencyMs);
    } catch (err) {
      console.warn('frame decode failed', err);
    } finally {
      this.busy = false;
      if (this.pending) this.decodeNext();
    }
  }
}
