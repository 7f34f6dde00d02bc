// Drives the operator console in headless Chromium (Debian's /usr/bin/chromium through puppeteer-core). Started
// by tests/integration/test_console_browser.cpp, which runs the console, the renderer and the bus side and checks
// what reached the bus. This script prints "STEP <name>" lines, waits for "continue" lines on stdin where the
// harness must act (stopping the twin), and ends with one "RESULT <json>" line. Exit 77: no Chromium here.
//   node console_e2e.mjs --url http://127.0.0.1:PORT/ --out DIR [--presses N] [--xr]
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import readline from 'node:readline';

const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) => {
  if (a.startsWith('--')) acc.push([a.slice(2), all[i + 1] && !all[i + 1].startsWith('--') ? all[i + 1] : true]);
  return acc;
}, []));
const chromium = process.env.CHROMIUM || '/usr/bin/chromium';
if (!fs.existsSync(chromium)) { console.log(`SKIP no Chromium at ${chromium}`); process.exit(77); }
const { default: puppeteer } = await import('puppeteer-core');
const out = args.out || '.';
fs.mkdirSync(out, { recursive: true });
const presses = Number(args.presses || 1);
const lines = readline.createInterface({ input: process.stdin });
const waiting = [];
lines.on('line', (l) => { const w = waiting.shift(); if (w) w(l); });
const fromHarness = () => new Promise((resolve) => waiting.push(resolve));
const step = (s) => console.log(`STEP ${s}`);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const quantile = (xs, q) => { const s = [...xs].sort((a, b) => a - b); return s.length ? s[Math.min(s.length - 1, Math.floor(q * s.length))] : null; };

// A fresh profile per run: a Chromium orphaned by a killed run keeps its profile locked.
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'vdt-console-e2e-'));
const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ['--no-sandbox', '--disable-dev-shm-usage', '--enable-unsafe-swiftshader', '--use-angle=swiftshader',
         '--disable-background-timer-throttling', '--disable-renderer-backgrounding', `--user-data-dir=${profile}`],
});
const result = { presses: [], views: {}, ok: false };
try {
  const page = await browser.newPage();
  page.on('console', (m) => { if (m.type() === 'error') console.log(`PAGE ${m.text()}`); });
  page.on('pageerror', (e) => console.log(`PAGE ERROR ${e.message}`));
  await page.setViewport({ width: 1600, height: 900 });
  if (args.xr) {
    // IWER: an emulated headset installed before the page's scripts, two eyes.
    const iwer = fs.readFileSync(new URL('./node_modules/iwer/build/iwer.min.js', import.meta.url), 'utf8');
    await page.evaluateOnNewDocument(iwer + `
      ;(() => { const d = new IWER.XRDevice(IWER.metaQuest3); d.stereoEnabled = true;
                d.installRuntime({ forceInstall: true }); window.__iwer = d; })();`);
  }
  // A gamepad the test can hold: navigator.getGamepads() returns it once window.__pad is set.
  await page.evaluateOnNewDocument(() => {
    window.__pad = null;
    navigator.getGamepads = () => (window.__pad ? [{
      id: 'test pad (standard)', connected: true, mapping: 'standard', axes: window.__pad.axes,
      buttons: Array.from({ length: 17 }, (_, i) => ({ pressed: i === 4 && window.__pad.lb, value: i === 4 && window.__pad.lb ? 1 : 0 })),
    }] : []);
  });
  await page.goto(args.url, { waitUntil: 'load' });
  step('loaded');
  await page.waitForFunction(() => document.getElementById('twin-status').textContent === 'LIVE', { timeout: 15000 });
  await page.waitForFunction(() => window.__vdt.stream && window.__vdt.stream.decoded > 5, { timeout: 20000 });
  result.twin = await page.evaluate(() => ({ status: document.getElementById('twin-status').textContent,
                                             altitude: document.getElementById('twin-alt').textContent,
                                             sequence: document.getElementById('twin-seq').textContent }));
  await page.screenshot({ path: path.join(out, 'console.png') });
  step('live');

  for (let i = 0; i < presses; i++) {
    await page.keyboard.down('KeyW');
    await sleep(60);
    const press = await page.evaluate(() => performance.timeOrigin + performance.now());
    await page.keyboard.down('Space');
    await sleep(1200);
    const release = await page.evaluate(() => performance.timeOrigin + performance.now());
    await page.keyboard.up('Space');
    await page.keyboard.up('KeyW');
    const deadmanShown = await page.evaluate(() => document.getElementById('deadman').textContent);
    result.presses.push({ press_ms: press, release_ms: release, deadman_after_release: deadmanShown });
    await sleep(700);
  }
  // The gamepad: LB held (the dead-man), left stick half right and full forward (Y is positive down).
  {
    const press = await page.evaluate(() => { window.__pad = { lb: true, axes: [0.5, -1, 0, 0] }; return performance.timeOrigin + performance.now(); });
    await sleep(1200);
    const release = await page.evaluate(() => { window.__pad = { lb: false, axes: [0, 0, 0, 0] }; return performance.timeOrigin + performance.now(); });
    result.gamepad = { press_ms: press, release_ms: release };
    await sleep(700);
  }
  step('flown');

  await page.click('#engage-btn');
  await page.waitForFunction(() => !document.getElementById('confirm-dialog').hidden, { timeout: 5000 });
  await page.screenshot({ path: path.join(out, 'console-confirm.png') });
  const ackBefore = await page.evaluate(() => window.__vdt.acks.length);
  await page.click('#confirm-yes');
  await page.waitForFunction((n) => window.__vdt.acks.length > n, { timeout: 5000 }, ackBefore);
  result.engage = await page.evaluate(() => window.__vdt.acks[window.__vdt.acks.length - 1]);
  step('engaged');

  for (const v of ['chase', 'cockpit', 'ground', 'top']) {
    await page.click(`[data-view="${v}"]`);
    await sleep(600);
    const canvas = await page.$('#view-canvas');
    await canvas.screenshot({ path: path.join(out, `view-${v}.png`) });
    result.views[v] = await page.evaluate(() => window.__vdt.stream.decoded);
  }
  await page.click('[data-view="chase"]');
  result.latency_ms = await page.evaluate(() => window.__vdt.stream.latenciesMs.slice());
  result.latency_p50_ms = quantile(result.latency_ms, 0.5);
  result.latency_p99_ms = quantile(result.latency_ms, 0.99);
  result.frames_decoded = await page.evaluate(() => window.__vdt.stream.decoded);
  result.frames_received = await page.evaluate(() => window.__vdt.stream.frames);
  result.decoder = await page.evaluate(() => window.__vdt.stream.decoder);
  step('views');

  if (args.xr) {
    await page.waitForFunction(() => !document.getElementById('xr-button').disabled, { timeout: 5000 });
    await page.click('#xr-button');  // a real click: requestSession needs user activation
    await page.waitForFunction(() => window.__vdt.xr && window.__vdt.xr.frames > 3 && window.__vdt.xr.stereoSource,
                               { timeout: 20000 });
    await sleep(500);
    await (await page.$('#view-canvas')).screenshot({ path: path.join(out, 'view-stereo.png') });
    result.xr = await page.evaluate(() => window.__vdt.xr);
    step('xr');

    // Head tracking: the page sends the emulated headset's pose, the renderer draws the eyes with it and echoes the
    // orientation in the frame header. Turn the headset 40 degrees to the left: the echo must follow, and the left
    // eye's picture must change far more than it does between two frames of a still head.
    const signature = () => page.evaluate(() => {
      const c = document.getElementById('view-canvas');
      const small = document.createElement('canvas');
      small.width = 64; small.height = 64;
      const g = small.getContext('2d', { willReadFrequently: true });
      g.drawImage(c, 0, 40, c.width / 2, c.height - 40, 0, 0, 64, 64);  // the left eye, below the frame code
      const d = g.getImageData(0, 0, 64, 64).data;
      const out = [];
      for (let i = 0; i < d.length; i += 4) out.push((d[i] + d[i + 1] + d[i + 2]) / 3);
      return { frame: window.__vdt.stream.latestHeader.frame, gray: out };
    });
    const meanDiff = (a, b) => a.gray.reduce((s, v, i) => s + Math.abs(v - b.gray[i]), 0) / a.gray.length;
    await page.waitForFunction(() => window.__vdt.xr.headEcho, { timeout: 10000 });
    // The first stereo frames of the session are still settling (the renderer switches to stereo when the
    // session starts): the still-head baseline is taken once they have.
    await sleep(1500);
    const still0 = await signature();
    await sleep(600);
    const still1 = await signature();
    const yaw = 40 * Math.PI / 180;
    await page.evaluate((q) => window.__iwer.quaternion.set(q[0], q[1], q[2], q[3]), [0, Math.sin(yaw / 2), 0, Math.cos(yaw / 2)]);
    await page.waitForFunction((y) => {
      const e = window.__vdt.xr.headEcho;
      return e && Math.abs(e.orientation[1] - y) < 0.02 && window.__vdt.stream.latestHeader.head;
    }, { timeout: 30000 }, Math.sin(yaw / 2)).catch(async (err) => {
      const seen = await page.evaluate(async () => JSON.stringify({ xr: window.__vdt.xr, frames: window.__vdt.stream.frames, decoded: window.__vdt.stream.decoded, busy: window.__vdt.stream.busy, timeouts: window.__vdt.stream.decodeTimeouts, stage: window.__vdt.stream.stage, busyForMs: performance.now() - window.__vdt.stream.busySinceMs, timerWorks: await new Promise((r) => setTimeout(() => r(true), 100)), device: window.__iwer.quaternion,
                                                              header: window.__vdt.stream.latestHeader?.headOrientation }));
      throw new Error(`the turned head was not echoed: ${seen}: ${err}`);
    });
    await sleep(300);  // the echoing frame decoded and drawn on the canvas
    const turned = await signature();
    await (await page.$('#view-canvas')).screenshot({ path: path.join(out, 'view-stereo-head-turned.png') });
    result.head = {
      posesSent: await page.evaluate(() => window.__vdt.xr.posesSent),
      echo: await page.evaluate(() => window.__vdt.xr.headEcho),
      stillDiff: meanDiff(still0, still1),
      turnedDiff: meanDiff(still1, turned),
      frames: [still0.frame, still1.frame, turned.frame],
      decodeTimeouts: await page.evaluate(() => window.__vdt.stream.decodeTimeouts),
    };
    step('head');
  }

  console.log('STOP_TWIN');
  await fromHarness();
  await page.waitForFunction(() => document.getElementById('twin-status').textContent.startsWith('STALE'), { timeout: 10000 });
  result.stale = await page.evaluate(() => ({ status: document.getElementById('twin-status').textContent,
                                              banner: !document.getElementById('stale-banner').hidden }));
  await page.screenshot({ path: path.join(out, 'console-stale.png') });
  step('stale');
  result.refusals = await page.evaluate(() => window.__vdt.refusals);
  result.ok = true;
} catch (err) {
  result.error = String(err && err.stack || err);
} finally {
  await browser.close();
  lines.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
delete result.latency_ms_all;
console.log(`RESULT ${JSON.stringify(result)}`);
process.exit(result.ok ? 0 : 1);
