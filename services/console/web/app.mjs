// The operator console page: one WebSocket to the console service (state in, operator input out), one to the
// renderer (frames in, viewpoint out). Everything the tests look at is also kept in window.__vdt.
import { InputController } from './input.mjs';
import { RendererStream } from './stream.mjs';
import { startXr, xrSupported } from './xr.mjs';

const $ = (id) => document.getElementById(id);
const vdt = window.__vdt = { connected: false, hello: null, state: null, acks: [], refusals: [], events: [],
                             confirm: null, xr: null, sentInputs: 0, rtts: [] };
let ws = null;
let stream = null;

function send(obj) {
  if (ws && ws.readyState === WebSocket.OPEN) {
    ws.send(JSON.stringify(obj));
    return true;
  }
  return false;
}

const input = vdt.input = new InputController((m) => { if (send(m)) vdt.sentInputs++; }, (m) => {
  const d = $('deadman');
  d.textContent = m.deadman ? 'DEAD-MAN HELD' : 'DEAD-MAN RELEASED';
  d.className = m.deadman ? 'pill warn' : 'pill';
});

function fixed(v, n = 1) { return typeof v === 'number' && isFinite(v) ? v.toFixed(n) : '—'; }
function shortEnum(s) { return typeof s === 'string' ? s.replace(/^[A-Z]+_(KIND_|MODE_|PHASE_|STATE_)?/, '') : '—'; }
function pill(el, text, cls) { el.textContent = text; el.className = 'pill' + (cls ? ' ' + cls : ''); }

function showVehicle(prefix, v) {
  const cells = ['alt', 'ias', 'gs', 'hdg', 'att', 'ne', 'tilt', 'seq', 'age'];
  if (!v) { for (const c of cells) $(`${prefix}-${c}`).textContent = '—'; return; }
  const d = v.derived;
  $(`${prefix}-alt`).textContent = fixed(d.altitude_m);
  $(`${prefix}-ias`).textContent = fixed(v.airspeed_mps);
  $(`${prefix}-gs`).textContent = fixed(d.ground_speed_mps);
  $(`${prefix}-hdg`).textContent = fixed(d.heading_deg, 0);
  $(`${prefix}-att`).textContent = `${fixed(d.roll_deg)} / ${fixed(d.pitch_deg)}`;
  $(`${prefix}-ne`).textContent = `${fixed(v.position_ned_m.x)} / ${fixed(v.position_ned_m.y)}`;
  $(`${prefix}-tilt`).textContent = fixed(d.front_tilt_deg, 0);
  $(`${prefix}-seq`).textContent = String(v.sequence_number);
  $(`${prefix}-age`).textContent = fixed(d.age_s, 2);
  for (const c of cells) $(`${prefix}-${c}`).classList.toggle('stale', d.stale);
}

function showState(s) {
  vdt.state = s;
  const twin = s.twin;
  if (!twin) pill($('twin-status'), 'NO DATA', 'bad');
  else if (s.twin_stale) pill($('twin-status'), `STALE ${fixed(twin.derived.age_s)} s`, 'bad');
  else pill($('twin-status'), 'LIVE', '');
  $('stale-banner').hidden = !s.twin_stale;
  $('stale-banner').textContent = twin ? `TWIN STALE — last state ${fixed(twin.derived.age_s)} s ago` : 'NO TWIN STATE';
  const phys = s.physical;
  if (!phys) pill($('physical-status'), 'NO DATA', 'bad');
  else pill($('physical-status'), phys.derived.stale ? 'STALE' : 'LIVE', phys.derived.stale ? 'bad' : '');
  const l = s.link;
  if (!l) pill($('link-status'), 'NO DATA', 'bad');
  else if (s.link_stale) pill($('link-status'), l.link_up ? 'STALE' : 'DOWN', 'bad');
  else pill($('link-status'), 'UP', '');
  $('engagement').textContent = l ? shortEnum(l.engagement).replace('ENGAGEMENT_', '') : '—';
  $('link-detail').textContent = l
    ? `rate ${fixed(l.setpoint_rate_hz)} Hz · RTT ${fixed(l.round_trip_time_s * 1000, 0)} ms · loss ${fixed(l.telemetry_loss_ratio * 100, 0)} % · sync ${fixed(l.sync_position_error_m, 2)} m · twin age ${fixed(l.twin_state_age_s * 1000, 0)} ms · status ${fixed(s.link_age_s)} s old`
    : 'no LinkStatus from a d2p-gateway';
  const v = twin || phys;
  $('mode').textContent = v ? shortEnum(v.flight_mode) : '—';
  $('phase').textContent = v ? shortEnum(v.vtol_phase) : '—';
  $('battery').textContent = v ? `${fixed(v.battery.state_of_charge * 100, 0)} % ${fixed(v.battery.voltage_v)} V` : '—';
  showVehicle('twin', twin);
  showVehicle('phys', phys);
  const h = $('health');
  h.replaceChildren(...s.health.map((x) => {
    const li = document.createElement('li');
    li.textContent = `${x.service} ${x.alive ? shortEnum(x.state) : 'DEAD/STOPPED'}${x.detail ? ' — ' + x.detail : ''}`;
    if (!x.alive) li.className = 'error';
    return li;
  }));
}

function showEvent(e) {
  vdt.events.push(e);
  if (vdt.events.length > 500) vdt.events.shift();
  // A stream of the same event (command.accepted at the command rate) is one line with a count.
  const first = $('events').firstChild;
  if (first && first.dataset.key === `${e.source}|${e.code}|${e.text}`) {
    first.dataset.count = String(Number(first.dataset.count) + 1);
    first.textContent = `${first.dataset.head} (x${first.dataset.count})`;
    return;
  }
  const li = document.createElement('li');
  li.dataset.key = `${e.source}|${e.code}|${e.text}`;
  li.dataset.count = '1';
  li.className = shortEnum(e.severity).toLowerCase();
  li.dataset.head = `${new Date(Number(e.stamp_ns) / 1e6).toISOString().slice(11, 19)} ${e.source} ${e.code}: ${e.text}`;
  li.textContent = li.dataset.head;
  $('events').prepend(li);
  while ($('events').children.length > 100) $('events').lastChild.remove();
}

function openRenderer(url) {
  if (!url || stream) return;
  const wsUrl = url.replace(/^http/, 'ws') + '/ws';
  const decoder = new URLSearchParams(location.search).get('decoder') ?? undefined;
  stream = vdt.stream = new RendererStream(wsUrl, $('view-canvas'), (h, code, latency) => {
    $('frame-info').textContent = `frame ${h.frame} · ${h.width}x${h.height}${h.stereo ? ' stereo' : ''} · state #${code ? code.sequence : '?'}` +
      (latency !== null ? ` · ${latency.toFixed(0)} ms state-to-photon` : '');
  }, { decoder });
}

function connect() {
  ws = new WebSocket(`ws://${location.host}/ws`);
  ws.onopen = () => { vdt.connected = true; pill($('conn'), 'CONNECTED', ''); };
  ws.onclose = () => {
    vdt.connected = false;
    pill($('conn'), 'DISCONNECTED', 'bad');
    pill($('twin-status'), 'NO CONSOLE', 'bad');
    setTimeout(connect, 1000);
  };
  ws.onmessage = (e) => {
    const m = JSON.parse(e.data);
    switch (m.type) {
      case 'hello':
        vdt.hello = m;
        $('vehicle').textContent = m.vehicle_id;
        input.setRate(m.command_rate_hz);
        openRenderer(m.renderer_url);
        break;
      case 'state': showState(m); break;
      case 'event': showEvent(m); break;
      case 'ack':
        vdt.acks.push(m);
        $('last-ack').textContent = `sent ${m.what} (#${m.sequence})${m.ok ? '' : ' — NOT SENT'}`;
        break;
      case 'refused':
        vdt.refusals.push(m);
        $('refusals').textContent = String(vdt.refusals.length);
        $('last-ack').textContent = `refused: ${m.reason}`;
        break;
      case 'confirm': {
        vdt.confirm = m;
        $('confirm-text').textContent = `${m.action.replace('_', ' ')}: confirm within ${m.expires_s} s`;
        $('confirm-dialog').hidden = false;
        break;
      }
      case 'pong':
        vdt.rtt = performance.timeOrigin + performance.now() - m.t;
        vdt.rtts.push(vdt.rtt);
        if (vdt.rtts.length > 1000) vdt.rtts.shift();
        break;
    }
  };
}

for (const b of document.querySelectorAll('[data-action]'))
  b.addEventListener('click', () => send({ type: 'action', action: b.dataset.action }));
for (const b of document.querySelectorAll('[data-engage]'))
  b.addEventListener('click', () => send({ type: 'engage_request', action: b.dataset.engage }));
$('confirm-yes').addEventListener('click', () => {
  if (vdt.confirm) send({ type: 'engage_confirm', token: vdt.confirm.token });
  vdt.confirm = null;
  $('confirm-dialog').hidden = true;
});
$('confirm-no').addEventListener('click', () => {
  if (vdt.confirm) send({ type: 'engage_cancel', token: vdt.confirm.token });
  vdt.confirm = null;
  $('confirm-dialog').hidden = true;
});
for (const b of document.querySelectorAll('[data-view]'))
  b.addEventListener('click', () => stream?.send({ view: b.dataset.view }));

xrSupported().then((ok) => {
  const b = $('xr-button');
  b.disabled = !ok;
  b.title = ok ? 'show the stereo stream in the headset' : 'no immersive-vr device';
  b.addEventListener('click', async () => {
    if (!stream) return;
    try {
      vdt.xrSession = await startXr(stream, (info) => { vdt.xr = info; });
    } catch (err) {
      vdt.xrError = String(err);
    }
  });
});
vdt.ping = () => send({ type: 'ping', t: performance.timeOrigin + performance.now() });
setInterval(vdt.ping, 2000);
connect();
