// The renderer's frames over its WebSocket: each binary message is a header (80 bytes in version 2, see
// services/vr-renderer/src/frame_header.hpp; the JPEG starts where the header says) and a JPEG. Frames are
// decoded off the main thread, drawn on a canvas, and the code in the pixels is read back to measure
// state-to-photon latency (state stamp to decoded frame, one clock). Version 2 headers carry the renderer's stage
// stamps, so each frame's latency is also split into its stages (breakdown).
//
// Decoder: WebCodecs' ImageDecoder where the page has it (a secure context: localhost, or HTTPS), else
// createImageBitmap of a Blob. ImageDecoder reads the bytes where they are; a Blob is first registered with the
// browser process and read back, which in headless Chromium made createImageBitmap (and its draw) 1.2-1.8x slower
// for a 1280x720 frame (docs/VR_CONSOLE.md). `?decoder=bitmap` in the page URL forces the fallback.
import { readFrameCode } from './frame_code.mjs';

export const HEADER_BYTES = 40;  // the smallest header (version 1)
const nsToMs = (v) => Number(v) / 1e6;
const DECODE_TIMEOUT_MS = 1500;

export function chooseDecoder(requested) {
  const webcodecs = typeof ImageDecoder === 'function';
  if (requested === 'bitmap' || !webcodecs) return 'bitmap';
  return 'webcodecs';
}

// Resolves to something drawImage and texImage2D take (a VideoFrame or an ImageBitmap), closed by its owner.
function decodeJpeg(decoder, bytes) {
  if (decoder === 'webcodecs') {
    const d = new ImageDecoder({ data: bytes, type: 'image/jpeg', colorSpaceConversion: 'none' });
    return d.decode().then((r) => r.image).finally(() => d.close());
  }
  return createImageBitmap(new Blob([bytes], { type: 'image/jpeg' }),
                           { premultiplyAlpha: 'none', colorSpaceConversion: 'none' });  // no extra passes
}

const widthOf = (image) => image.displayWidth ?? image.width;
const heightOf = (image) => image.displayHeight ?? image.height;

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
    head: (v.getUint16(36, true) & 2) === 2,
    ...(v.getUint16(4, true) >= 2 && buf.byteLength >= 80 ? {
      pickedNs: v.getBigInt64(40, true),
      renderedNs: v.getBigInt64(48, true),
      encodedNs: v.getBigInt64(56, true),
      headOrientation: [v.getFloat32(64, true), v.getFloat32(68, true), v.getFloat32(72, true), v.getFloat32(76, true)],
    } : {}),
  };
}

export class RendererStream {
  constructor(url, canvas, onFrame, { decoder } = {}) {
    this.url = url;
    this.decoder = chooseDecoder(decoder);
    this.canvas = canvas;
    // A VideoFrame is I420: drawing it converts to RGB, which a canvas kept in memory for reading
    // (willReadFrequently) does on the main thread, 5 ms slower per 1280x720 frame in headless Chromium than the
    // default canvas even with the code's 192x32 read back (docs/VR_CONSOLE.md).
    this.ctx = canvas.getContext('2d', { willReadFrequently: this.decoder === 'bitmap' });
    this.onFrame = onFrame;
    this.latest = null;  // the newest decoded frame, a VideoFrame or an ImageBitmap (WebXR draws it)
    this.latestHeader = null;
    this.frames = 0;
    this.decoded = 0;
    this.decodeTimeouts = 0;
    this.latenciesMs = [];
    // Per frame, ms since the epoch: state stamp, picked, rendered, encoded, sent (renderer); received, decoded,
    // read (page). The last 5000.
    this.breakdown = [];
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
      this.pendingAtMs = performance.timeOrigin + performance.now();
      if (!this.busy) this.decodeNext();
    };
    this.ws.onclose = () => setTimeout(() => this.connect(), 1000);
  }

  send(obj) {
    if (this.ws.readyState === WebSocket.OPEN) this.ws.send(JSON.stringify(obj));
  }

  async decodeNext() {
    const buf = this.pending;
    const receivedMs = this.pendingAtMs;
    this.pending = null;
    if (!buf) return;
    this.busy = true;
    this.busySinceMs = performance.now();
    this.stage = 'header';
    try {
      const h = parseHeader(buf);
      if (!h) return;
      // A decode that never settles (seen in headless Chromium on a starved machine during a WebXR session) must
      // not freeze the view: past DECODE_TIMEOUT_MS the frame is given up and the newest one decoded instead.
      const decoding = decodeJpeg(this.decoder, new Uint8Array(buf, h.headerBytes));
      this.stage = 'decode';
      let timer = null;
      const bitmap = await Promise.race([decoding, new Promise((resolve) => { timer = setTimeout(() => resolve(null), DECODE_TIMEOUT_MS); })]);
      clearTimeout(timer);
      if (!bitmap) {
        this.decodeTimeouts++;
        decoding.then((late) => late.close(), () => {});
        return;
      }
      const decodedMs = performance.timeOrigin + performance.now();
      this.stage = 'draw';
      if (this.canvas.width !== widthOf(bitmap) || this.canvas.height !== heightOf(bitmap)) {
        this.canvas.width = widthOf(bitmap);
        this.canvas.height = heightOf(bitmap);
      }
      this.ctx.drawImage(bitmap, 0, 0);
      const code = readFrameCode(this.ctx.getImageData(0, 0, 192, 32));
      const nowUs = (performance.timeOrigin + performance.now()) * 1000;
      let latencyMs = null;
      if (code && code.stampUs > 0) {
        latencyMs = (nowUs - code.stampUs) / 1000;
        this.latenciesMs.push(latencyMs);
        if (this.latenciesMs.length > 5000) this.latenciesMs.shift();
        if (h.pickedNs !== undefined) {
          this.breakdown.push([code.stampUs / 1000, nsToMs(h.pickedNs), nsToMs(h.renderedNs), nsToMs(h.encodedNs),
                               nsToMs(h.sentNs), receivedMs, decodedMs, nowUs / 1000]);
          if (this.breakdown.length > 5000) this.breakdown.shift();
        }
      }
      this.stage = 'publish';
      if (this.latest) this.latest.close();
      this.latest = bitmap;
      this.latestHeader = h;
      this.decoded++;
      this.onFrame?.(h, code, latencyMs);
    } catch (err) {
      console.warn('frame decode failed', err);
    } finally {
      this.busy = false;
      this.stage = 'idle';
      if (this.pending) this.decodeNext();
    }
  }
}
