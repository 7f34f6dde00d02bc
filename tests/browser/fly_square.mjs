// Flies the square from the operator console in headless Chromium, as an operator would with the keyboard:
// engage (with its confirmation), take off, then with the dead-man (Space) held fly W, D, S, A for `--leg`
// seconds each, let go (hold), land. Against a running system (deploy/run.sh --console); screenshots to --out.
//   node fly_square.mjs --url http://127.0.0.1:8080/ [--out DIR] [--leg 6]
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
const out = args.out || fs.mkdtempSync(path.join(os.tmpdir(), 'vdt-fly-'));
fs.mkdirSync(out, { recursive: true });
const leg = Number(args.leg || 6) * 1000;
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'vdt-fly-profile-'));
const browser = await puppeteer.launch({ executablePath: chromium, headless: true,
  args: ['--no-sandbox', '--disable-dev-shm-usage', '--enable-unsafe-swiftshader', `--user-data-dir=${profile}`] });
const log = [];
const where = async (page, what) => {
  const s = await page.evaluate(() => {
    const st = window.__vdt.state;
    const f = (v) => v ? { n: v.position_ned_m.x, e: v.position_ned_m.y, alt: v.derived.altitude_m, mode: v.flight_mode } : null;
    return { twin: f(st?.twin), aircraft: f(st?.physical), engagement: st?.link?.engagement, last: document.getElementById('last-ack').textContent };
  });
  log.push({ what, ...s });
  console.log(what, JSON.stringify(s));
};
let ok = false;
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1600, height: 900 });
  await page.goto(args.url, { waitUntil: 'load' });
  await page.waitForFunction(() => document.getElementById('twin-status').textContent === 'LIVE', { timeout: 20000 });
  await where(page, 'start');
  await page.click('#engage-btn');
  await page.waitForFunction(() => !document.getElementById('confirm-dialog').hidden, { timeout: 5000 });
  await page.click('#confirm-yes');
  await sleep(4000);
  await where(page, 'engaged');
  await page.click('[data-action="takeoff"]');
  await page.waitForFunction(() => (window.__vdt.state?.twin?.derived.altitude_m || 0) > 8, { timeout: 60000 });
  await sleep(2000);
  await where(page, 'took off');
  await page.screenshot({ path: path.join(out, 'fly-takeoff.png') });
  await page.keyboard.down('Space');
  for (const key of ['KeyW', 'KeyD', 'KeyS', 'KeyA']) {
    await page.keyboard.down(key);
    await sleep(leg);
    await page.keyboard.up(key);
    await where(page, `leg ${key}`);
    if (key === 'KeyD') await page.screenshot({ path: path.join(out, 'fly-square.png') });
  }
  await page.keyboard.up('Space');
  await sleep(2000);
  await where(page, 'released (hold)');
  await page.click('[data-action="land"]');
  await page.waitForFunction(() => (window.__vdt.state?.twin?.derived.altitude_m ?? 99) < 0.5, { timeout: 90000 });
  await sleep(2000);
  await where(page, 'landed');
  await page.screenshot({ path: path.join(out, 'fly-landed.png') });
  ok = true;
} catch (err) {
  console.log('ERROR', String(err && err.stack || err));
} finally {
  await browser.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
console.log(`RESULT ${JSON.stringify({ ok, out, log })}`);
process.exit(ok ? 0 : 1);
