#!/usr/bin/env node
// A ground station built on node-mavlink (an independent MAVLink implementation), doing over UDP what
// QGroundControl does on connecting to a PX4: heartbeat, AUTOPILOT_VERSION, the whole parameter list,
// parameter sets, a mission upload and download, optionally flying the mission in AUTO.MISSION, clearing it.
// Everything it saw is written as JSON for the C++ test to judge; this script judges nothing.
//
//   node gcs.js connect <host:port> <plan.json> <answer.json>   send first (a vehicle's GCS link, as PX4 SITL)
//   node gcs.js listen  <port>      <plan.json> <answer.json>   wait for the vehicle (as QGC on 14550; 0: any
//                                                               free port, printed as "listening <port>")
'use strict';

const fs = require('fs');
const dgram = require('dgram');
const { MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2 } = require('node-mavlink');
const mappings = require('mavlink-mappings');

const REGISTRY = Object.assign({}, mappings.minimal.REGISTRY, mappings.common.REGISTRY, mappings.standard.REGISTRY);
const ID = { HEARTBEAT: 0, PARAM_REQUEST_READ: 20, PARAM_REQUEST_LIST: 21, PARAM_VALUE: 22, PARAM_SET: 23,
             MISSION_CURRENT: 42, MISSION_REQUEST_LIST: 43, MISSION_COUNT: 44, MISSION_CLEAR_ALL: 45,
             MISSION_ITEM_REACHED: 46, MISSION_ACK: 47, MISSION_REQUEST_INT: 51, LOCAL_POSITION_NED: 32,
             MISSION_ITEM_INT: 73, COMMAND_LONG: 76, COMMAND_ACK: 77, AUTOPILOT_VERSION: 148, STATUSTEXT: 253 };
const VEHICLE = { sys: 1, comp: 1 };
const EARTH_RADIUS = 6378137.0;

// A message from snake_case fields (the XML names); unspecified fields keep node-mavlink's defaults.
function make(id, fields) {
  const clazz = REGISTRY[id];
  const msg = new clazz();
  for (const f of clazz.FIELDS) if (f.source in fields) msg[f.name] = fields[f.source];
  return msg;
}
function plain(id, msg) {
  const out = {};
  for (const f of REGISTRY[id].FIELDS) {
    const v = msg[f.name];
    out[f.source] = typeof v === 'bigint' ? v.toString() : v;
  }
  return out;
}

class Link {
  constructor(socket) {
    this.socket = socket;
    this.protocol = new MavLinkProtocolV2(255, 190);
    this.seq = 0;
    this.peer = null;
    this.waiters = [];
    this.seen = {};       // msgid -> count
    this.statustexts = [];
    this.reached = [];
    this.currents = [];
    this.lastPosition = null;
    this.splitter = new MavLinkPacketSplitter();
    this.parser = new MavLinkPacketParser();
    this.splitter.pipe(this.parser);
    this.parser.on('data', (packet) => this.onPacket(packet));
    socket.on('message', (buf, rinfo) => {
      if (!this.peer) this.peer = { address: rinfo.address, port: rinfo.port };
      this.splitter.write(buf);
    });
  }
  send(id, fields) {
    const bytes = this.protocol.serialize(make(id, fields), this.seq);
    this.seq = (this.seq + 1) % 256;
    if (this.peer) this.socket.send(bytes, this.peer.port, this.peer.address);
  }
  onPacket(packet) {
    const h = packet.header;
    if (h.sysid !== VEHICLE.sys) return;
    const clazz = REGISTRY[h.msgid];
    if (!clazz) return;
    const msg = plain(h.msgid, packet.protocol.data(packet.payload, clazz));
    this.seen[h.msgid] = (this.seen[h.msgid] || 0) + 1;
    if (h.msgid === ID.STATUSTEXT) this.statustexts.push(msg.text);
    if (h.msgid === ID.MISSION_ITEM_REACHED) this.reached.push({ seq: msg.seq, at: this.lastPosition });
    if (h.msgid === ID.MISSION_CURRENT) this.currents.push(msg);
    if (h.msgid === ID.LOCAL_POSITION_NED) this.lastPosition = [msg.x, msg.y, msg.z];
    for (const w of [...this.waiters]) {
      if (w.id === h.msgid && w.match(msg)) {
        this.waiters.splice(this.waiters.indexOf(w), 1);
        w.resolve(msg);
      }
    }
  }
  // The next message of `id` that satisfies match, or null after timeout_ms.
  wait(id, match = () => true, timeoutMs = 2000) {
    return new Promise((resolve) => {
      const w = { id, match, resolve };
      this.waiters.push(w);
      setTimeout(() => {
        const i = this.waiters.indexOf(w);
        if (i >= 0) { this.waiters.splice(i, 1); resolve(null); }
      }, timeoutMs);
    });
  }
  // Send, wait for the answer, resend up to `attempts` times (as QGC does).
  async request(id, fields, answerId, match, attempts = 3, timeoutMs = 1000) {
    for (let i = 0; i < attempts; ++i) {
      const p = this.wait(answerId, match, timeoutMs);
      this.send(id, fields);
      const got = await p;
      if (got) return got;
    }
    return null;
  }
}

const target = { target_system: VEHICLE.sys, target_component: VEHICLE.comp };

async function command(link, cmd, params) {
  const fields = Object.assign({ command: cmd, confirmation: 0 }, target);
  params.forEach((v, i) => { fields[`param${i + 1}`] = v; });
  const ack = await link.request(ID.COMMAND_LONG, fields, ID.COMMAND_ACK, (m) => m.command === cmd);
  return ack ? ack.result : null;
}

async function readAllParams(link) {
  const values = {};
  let count = null;
  const collect = (m) => { values[m.param_index] = m; count = m.param_count; return false; };
  link.waiters.push({ id: ID.PARAM_VALUE, match: collect, resolve: () => {} });
  link.send(ID.PARAM_REQUEST_LIST, target);
  const deadline = Date.now() + 5000;
  while (Date.now() < deadline && (count === null || Object.keys(values).length < count)) {
    await new Promise((r) => setTimeout(r, 50));
  }
  link.waiters = link.waiters.filter((w) => w.match !== collect);
  // QGC asks again by index for whatever the stream lost.
  for (let i = 0; count !== null && i < count; ++i) {
    if (values[i]) continue;
    const m = await link.request(ID.PARAM_REQUEST_READ, Object.assign({ param_id: '', param_index: i }, target),
                                 ID.PARAM_VALUE, (v) => v.param_index === i);
    if (m) values[i] = m;
  }
  return { count, values: Object.values(values) };
}

function missionItems(plan) {
  const lat0 = plan.home.lat_deg * Math.PI / 180;
  const lon0 = plan.home.lon_deg * Math.PI / 180;
  return plan.mission.map((it, seq) => {
    const lat = lat0 + it.north_m / EARTH_RADIUS;
    const lon = lon0 + it.east_m / (EARTH_RADIUS * Math.cos(lat0));
    return Object.assign({}, target, {
      seq, frame: 6 /* GLOBAL_RELATIVE_ALT_INT */, command: it.command, current: seq === 0 ? 1 : 0, autocontinue: 1,
      param1: it.hold_s || 0, param2: it.acceptance_m || 0, param3: 0, param4: NaN,
      x: Math.round(lat * 180 / Math.PI * 1e7), y: Math.round(lon * 180 / Math.PI * 1e7), z: it.alt_m,
      mission_type: 0 });
  });
}

async function upload(link, items) {
  const done = link.wait(ID.MISSION_ACK, () => true, 10000);
  const serve = (m) => {
    if (m.seq < items.length) link.send(ID.MISSION_ITEM_INT, items[m.seq]);
    return false;
  };
  link.waiters.push({ id: ID.MISSION_REQUEST_INT, match: serve, resolve: () => {} });
  link.send(ID.MISSION_COUNT, Object.assign({ count: items.length, mission_type: 0, opaque_id: 0 }, target));
  const ack = await done;
  link.waiters = link.waiters.filter((w) => w.match !== serve);
  return ack ? ack.type : null;
}

async function download(link) {
  const count = await link.request(ID.MISSION_REQUEST_LIST, Object.assign({ mission_type: 0 }, target),
                                   ID.MISSION_COUNT, () => true);
  if (!count) return null;
  const items = [];
  for (let i = 0; i < count.count; ++i) {
    const it = await link.request(ID.MISSION_REQUEST_INT, Object.assign({ seq: i, mission_type: 0 }, target),
                                  ID.MISSION_ITEM_INT, (m) => m.seq === i);
    if (!it) return { count: count.count, items, incomplete: true };
    items.push(it);
  }
  link.send(ID.MISSION_ACK, Object.assign({ type: 0, mission_type: 0 }, target));
  return { count: count.count, items };
}

async function run(link, plan) {
  const answer = {};
  const hb = await link.wait(ID.HEARTBEAT, () => true, 10000);
  answer.heartbeat = hb;
  if (!hb) return answer;
  const ackVersion = link.wait(ID.COMMAND_ACK, (m) => m.command === 512, 3000);
  const version = link.wait(ID.AUTOPILOT_VERSION, () => true, 3000);
  link.send(ID.COMMAND_LONG, Object.assign({ command: 512, confirmation: 0, param1: 148 }, target));
  answer.request_message_ack = (await ackVersion)?.result ?? null;
  answer.autopilot_version = await version;
  answer.params = await readAllParams(link);
  answer.sets = [];
  for (const s of plan.sets || []) {
    const before = link.statustexts.length;
    let wire = s.value;
    if (s.type === 6) { const b = Buffer.alloc(4); b.writeInt32LE(s.value); wire = b.readFloatLE(); }
    const got = await link.request(ID.PARAM_SET, Object.assign({ param_id: s.name, param_value: wire, param_type: s.type }, target),
                                   ID.PARAM_VALUE, (m) => m.param_id === s.name, 1, 1500);
    let value = got ? got.param_value : null;
    if (got && got.param_type === 6) { const b = Buffer.alloc(4); b.writeFloatLE(got.param_value); value = b.readInt32LE(); }
    answer.sets.push({ name: s.name, answered: got !== null, value, type: got ? got.param_type : null,
                       statustexts: link.statustexts.slice(before) });
  }
  if (plan.mission) {
    const items = missionItems(plan);
    answer.sent_items = items;
    answer.upload_ack = await upload(link, items);
    answer.download = await download(link);
  }
  if (plan.fly) {
    answer.mode_ack = await command(link, 176, [1, 4, 4, 0, 0, 0, 0]);  // DO_SET_MODE AUTO.MISSION
    answer.arm_ack = await command(link, 400, [1, 0, 0, 0, 0, 0, 0]);
    const last = plan.mission.length - 1;
    const deadline = Date.now() + plan.fly_timeout_s * 1000;
    while (Date.now() < deadline && !link.reached.some((r) => r.seq === last)) {
      await new Promise((r) => setTimeout(r, 100));
    }
    answer.reached = link.reached;
  }
  if (plan.clear) {
    answer.clear_ack = (await link.request(ID.MISSION_CLEAR_ALL, Object.assign({ mission_type: 0 }, target),
                                           ID.MISSION_ACK, () => true))?.type ?? null;
    answer.after_clear = await download(link);
  }
  answer.mission_current_samples = link.currents.length;
  answer.last_mission_current = link.currents[link.currents.length - 1] || null;
  return answer;
}

async function main() {
  const [mode, where, planPath, answerPath] = process.argv.slice(2);
  if (!['connect', 'listen'].includes(mode) || !where || !planPath || !answerPath) {
    throw new Error('usage: gcs.js connect <host:port> | listen <port>  <plan.json> <answer.json>');
  }
  const plan = JSON.parse(fs.readFileSync(planPath, 'utf8'));
  const socket = dgram.createSocket('udp4');
  const link = new Link(socket);
  await new Promise((resolve) => socket.bind(mode === 'listen' ? Number(where) : 0, '127.0.0.1', resolve));
  if (mode === 'connect') {
    const [address, port] = where.split(':');
    link.peer = { address, port: Number(port) };
  } else {
    console.log(`listening ${socket.address().port}`);
  }
  const heartbeat = () => link.send(ID.HEARTBEAT, { type: 6, autopilot: 8, base_mode: 0, custom_mode: 0,
                                                    system_status: 4, mavlink_version: 3 });
  heartbeat();
  const timer = setInterval(heartbeat, 1000);
  const answer = await run(link, plan);
  answer.seen = link.seen;
  answer.statustexts = link.statustexts;
  clearInterval(timer);
  fs.writeFileSync(answerPath, JSON.stringify(answer, (k, v) => (typeof v === 'number' && !isFinite(v) ? null : v)));
  socket.close();
}

main().catch((err) => {
  console.error(`gcs.js: ${err.stack || err}`);
  process.exit(1);
});
