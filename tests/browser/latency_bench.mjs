// The browser half of bench/render/bench_latency: in headless Chromium, collects state-to-photon latency (the
// state stamp read from the code in each decoded frame against the page's clock) for --seconds, then presses
// the dead-man (Space) --presses times and reports each keydown's time, and the console WebSocket's round trips
// (the baseline of the key-to-bus figure), and each frame's stage stamps (renderer's from the header, page's
// own). Prints one "RESULT <json>" line. Exit 77: no Chromium.
//   node latency_bench.mjs --url http://127.0.0.1:PORT/ [--seconds 20] [--presses 30]
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) => {
  if (a.startsWith('--')) acc.push([a.slice(2), all[i + 1] && !all[i + 1].startsWith('--') ? all[i + 1] : true]);
  return acc;
}, []));
const chromium = process.env.CHROMIUM || '/usr/bin/chromium';
if (!fs.existsSync(chromium)) { console.log(`SKIP no Chromium at ${chromium}`); process.exit(77); }
const { default: puppeteer } = await import('puppeteer-core');
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'vdt-latency-'));
const browser = await puppeteer.launch({
  executablePath: chromium, headless: true,
  args: ['--no-sandbox', '--disable-dev-shm-usage', '--enable-unsafe-swiftshader', '--disable-background-timer-throttling',
         '--disable-renderer-backgrounding', `--user-data-dir=${profile}`],
});
const result = { ok: false };
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1600, height: 900 });
  await page.goto(args.url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.__vdt.stream && window.__vdt.stream.decoded > 10, { timeout: 30000 });
  await page.evaluate(() => {
    window.__vdt.stream.latenciesMs.length = 0; window.__vdt.stream.breakdown.length = 0; window.__vdt.rtts.length = 0;
  });
  await sleep(Number(args.seconds || 20) * 1000);
  result.latency_ms = await page.evaluate(() => window.__vdt.stream.latenciesMs.slice());
  result.breakdown = await page.evaluate(() => window.__vdt.stream.breakdown.slice());
  result.frames_received = await page.evaluate(() => window.__vdt.stream.frames);
  result.frames_decoded = await page.evaluate(() => window.__vdt.stream.decoded);
  result.decoder = await page.evaluate(() => window.__vdt.stream.decoder);
  result.presses = [];
  for (let i = 0; i < Number(args.presses || 30); i++) {
    await page.keyboard.down('Space');
    await sleep(250);
    result.presses.push(await page.evaluate(() => window.__vdt.input.lastKeyDownMs));
    await page.keyboard.up('Space');
    await page.evaluate(() => window.__vdt.ping());
    await sleep(350);
  }
  result.rtt_ms = await page.evaluate(() => window.__vdt.rtts.slice());
  result.ok = true;
} catch (err) {
  result.error = String(err && err.stack || err);
} finally {
  await browser.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
console.log(`RESULT ${JSON.stringify(result)}`);
process.exit(result.ok ? 0 : 1);
