#!/usr/bin/env node
// Interop harness: node-mavlink (an independent MAVLink implementation) on the other side of vdt::mavlink.
// The C++ test writes a JSON request file and reads a JSON answer file; no network.
//
//   node interop.js describe <request.json> <answer.json>  message tables and enums as node-mavlink has them
//   node interop.js decode   <request.json> <answer.json>  parse our frames, decode, verify, re-encode
//   node interop.js encode   <request.json> <answer.json>  encode (and sign) messages for us to parse
'use strict';

const fs = require('fs');
const { MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV1, MavLinkProtocolV2,
        MavLinkPacketSignature } = require('node-mavlink');
const mappings = require('mavlink-mappings');

const MODULES = [mappings.minimal, mappings.common, mappings.standard];
const REGISTRY = Object.assign({}, ...MODULES.map((m) => m.REGISTRY));
const ENUMS = ['MavFrame', 'MavModeFlag', 'MavCmd', 'MavResult', 'MavType', 'MavAutopilot', 'MavState',
               'MavLandedState', 'MavVtolState', 'MavComponent', 'PositionTargetTypemask', 'MavSeverity'];

const is64 = (type) => type.startsWith('int64_t') || type.startsWith('uint64_t');

// node-mavlink value -> JSON: 64-bit integers as decimal strings (JSON numbers would lose precision).
function toJson(field, value) {
  if (is64(field.type)) return Array.isArray(value) ? value.map(String) : String(value);
  return value;
}

function fromJson(field, value) {
  if (is64(field.type)) return Array.isArray(value) ? value.map(BigInt) : BigInt(value);
  return value;
}

function fieldsOf(instance, clazz) {
  const out = {};
  for (const f of clazz.FIELDS) out[f.source] = toJson(f, instance[f.name]);
  return out;
}

function build(clazz, fields) {
  const msg = new clazz();
  for (const f of clazz.FIELDS) {
    if (!(f.source in fields)) throw new Error(`${clazz.MSG_NAME}: request lacks field ${f.source}`);
    msg[f.name] = fromJson(f, fields[f.source]);
  }
  return msg;
}

function serialize(clazz, msg, { version, seq, sysid, compid, sign }, key) {
  if (version === 1) return new MavLinkProtocolV1(sysid, compid).serialize(msg, seq);
  const flags = sign ? MavLinkProtocolV2.IFLAG_SIGNED : 0;
  const unsigned = new MavLinkProtocolV2(sysid, compid, flags).serialize(msg, seq);
  if (!sign) return unsigned;
  // MavLinkProtocolV2.sign() takes milliseconds; set the 10 us timestamp directly to keep full resolution.
  const buffer = Buffer.concat([unsigned, Buffer.alloc(MavLinkPacketSignature.SIGNATURE_LENGTH)]);
  const signature = new MavLinkPacketSignature(buffer);
  signature.linkId = sign.link_id;
  signature.timestamp = sign.timestamp;
  signature.signature = signature.calculate(key);
  return buffer;
}

function describe(request) {
  const messages = request.ids.map((id) => {
    const clazz = REGISTRY[id];
    if (!clazz) return { id, found: false };
    return {
      id, found: true, name: clazz.MSG_NAME, crc_extra: clazz.MAGIC_NUMBER, max_length: clazz.PAYLOAD_LENGTH,
      magic_table: mappings.MSG_ID_MAGIC_NUMBER[id],
      fields: clazz.FIELDS.map((f) => ({ name: f.source, offset: f.offset, type: f.type.replace('[]', ''),
                                         array_length: f.length, extension: f.extension })),
    };
  });
  const enums = {};
  for (const name of ENUMS) {
    const mod = MODULES.find((m) => m[name]);
    if (!mod) continue;
    enums[name] = Object.fromEntries(Object.entries(mod[name]).filter(([k]) => isNaN(Number(k))));
  }
  return { messages, enums };
}

function decode(request) {
  const key = Buffer.from(request.key, 'hex');
  const input = Buffer.concat(request.frames.map((h) => Buffer.from(h, 'hex')));
  return new Promise((resolve, reject) => {
    const splitter = new MavLinkPacketSplitter();
    const parser = new MavLinkPacketParser();
    const packets = [];
    parser.on('data', (packet) => {
      const h = packet.header;
      const clazz = REGISTRY[h.msgid];
      const entry = { msgid: h.msgid, seq: h.seq, sysid: h.sysid, compid: h.compid,
                      version: packet.protocol instanceof MavLinkProtocolV1 ? 1 : 2,
                      payload_length: h.payloadLength, signed: packet.signature !== null };
      if (packet.signature) {
        entry.signature_ok = packet.signature.matches(key);
        entry.link_id = packet.signature.linkId;
        entry.timestamp = packet.signature.timestamp;
      }
      if (clazz) {
        const msg = packet.protocol.data(packet.payload, clazz);
        entry.fields = fieldsOf(msg, clazz);
        const sign = entry.signed ? { link_id: entry.link_id, timestamp: entry.timestamp } : null;
        entry.reencoded = serialize(clazz, msg, { version: entry.version, seq: h.seq, sysid: h.sysid,
                                                  compid: h.compid, sign }, key).toString('hex');
      }
      packets.push(entry);
    });
    parser.on('end', () => resolve({ packets, valid: splitter.validPackages, invalid: splitter.invalidPackages,
                                     unknown: splitter.unknownPackagesCount }));
    parser.on('error', reject);
    splitter.on('error', reject);
    splitter.pipe(parser);
    splitter.end(input);
  });
}

function encode(request) {
  const key = Buffer.from(request.key, 'hex');
  const frames = request.messages.map((m) => {
    const clazz = REGISTRY[m.msgid];
    if (!clazz) throw new Error(`node-mavlink has no message ${m.msgid}`);
    return serialize(clazz, build(clazz, m.fields), m, key).toString('hex');
  });
  return { frames };
}

async function main() {
  const [command, requestPath, answerPath] = process.argv.slice(2);
  const commands = { describe, decode, encode };
  if (!commands[command] || !requestPath || !answerPath) {
    throw new Error('usage: interop.js describe|decode|encode <request.json> <answer.json>');
  }
  const request = JSON.parse(fs.readFileSync(requestPath, 'utf8'));
  const answer = await commands[command](request);
  fs.writeFileSync(answerPath, JSON.stringify(answer));
}

main().catch((err) => {
  console.error(`interop.js: ${err.stack || err}`);
  process.exit(1);
});
