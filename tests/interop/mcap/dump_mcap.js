#!/usr/bin/env node
// Independent check of files written by vdt::mcap: reads an MCAP file with the reference TypeScript
// implementation (@mcap/core) and decodes every message with the OMG IDL schema embedded in the file.
//
// Usage: node dump_mcap.js FILE.mcap
// Prints one JSON object per line:
//   {"kind":"message","topic":...,"log_time":"<ns>","publish_time":"<ns>","sequence":n,"schema":...,"fields":{...}}
//   ... then one {"kind":"summary", ...} line with what both @mcap/core readers saw.
// Exits non-zero (message on stderr) if either reader rejects the file or they disagree.
"use strict";

const fs = require("node:fs/promises");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { crc32 } = require("@foxglove/crc");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");
const zstd = require("@foxglove/wasm-zstd");
const lz4 = require("@foxglove/wasm-lz4");

// BigInt and typed arrays have no JSON form: times become decimal strings, arrays plain arrays.
function toJson(value) {
  return JSON.stringify(value, (_key, v) => {
    if (typeof v === "bigint") return v.toString();
    if (ArrayBuffer.isView(v)) return Array.from(v, (e) => (typeof e === "bigint" ? e.toString() : e));
    return v;
  });
}

class FileReadable {
  constructor(handle, size) {
    this.handle = handle;
    this.fileSize = size;
  }
  async size() {
    return BigInt(this.fileSize);
  }
  async read(offset, length) {
    const buffer = new Uint8Array(Number(length));
    const { bytesRead } = await this.handle.read(buffer, 0, buffer.length, Number(offset));
    if (bytesRead !== buffer.length) throw new Error(`short read at ${offset}`);
    return buffer;
  }
}

function decoderFor(schema, cache) {
  if (cache.has(schema.id)) return cache.get(schema.id);
  if (schema.encoding !== "omgidl") throw new Error(`schema ${schema.name}: encoding ${schema.encoding}, expected omgidl`);
  const idl = new TextDecoder().decode(schema.data);
  const reader = new MessageReader(schema.name, parseIDL(idl));
  cache.set(schema.id, reader);
  return reader;
}

async function main() {
  const file = process.argv[2];
  if (!file) throw new Error("usage: dump_mcap.js FILE.mcap");
  await zstd.isLoaded;
  await lz4.isLoaded;
  const decompressHandlers = {
    zstd: (buffer, size) => zstd.decompress(buffer, Number(size)),
    lz4: (buffer, size) => lz4(buffer, Number(size)),
  };

  const bytes = new Uint8Array(await fs.readFile(file));
  const handle = await fs.open(file, "r");
  try {
    // Indexed path: footer, summary (CRC-checked by the reader), chunk indexes, message indexes.
    const indexed = await McapIndexedReader.Initialize({
      readable: new FileReadable(handle, bytes.length),
      decompressHandlers,
    });
    const decoders = new Map();
    const lines = [];
    for await (const msg of indexed.readMessages({ validateCrcs: true })) {
      const channel = indexed.channelsById.get(msg.channelId);
      const schema = indexed.schemasById.get(channel.schemaId);
      if (channel.messageEncoding !== "cdr") throw new Error(`channel ${channel.topic}: encoding ${channel.messageEncoding}`);
      const fields = decoderFor(schema, decoders).readMessage(msg.data);
      lines.push({
        kind: "message",
        topic: channel.topic,
        log_time: msg.logTime,
        publish_time: msg.publishTime,
        sequence: msg.sequence,
        schema: schema.name,
        fields,
      });
    }

    // Streaming path: every record from the first byte, chunk CRCs validated; must end at a valid footer.
    const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
    stream.append(bytes);
    let streamMessages = 0;
    let dataEndCrc;
    let metadataCount = 0;
    let header;
    for (let record; (record = stream.nextRecord()); ) {
      if (record.type === "Message") streamMessages++;
      if (record.type === "DataEnd") dataEndCrc = record.dataSectionCrc;
      if (record.type === "Metadata") metadataCount++;
      if (record.type === "Header") header = record;
    }
    if (!stream.done()) throw new Error("stream reader did not reach a valid footer");
    if (streamMessages !== lines.length) {
      throw new Error(`indexed reader saw ${lines.length} messages, stream reader ${streamMessages}`);
    }
    // The data-section CRC covers every byte before the DataEnd record; @mcap/core reads it but does not check it.
    let dataCrcOk = null;
    if (dataEndCrc !== undefined && dataEndCrc !== 0) {
      dataCrcOk = crc32(bytes.subarray(0, Number(indexed.dataEndOffset))) === dataEndCrc;
      if (!dataCrcOk) throw new Error("data section CRC mismatch");
    }

    for (const line of lines) process.stdout.write(toJson(line) + "\n");
    const stats = indexed.statistics;
    process.stdout.write(
      toJson({
        kind: "summary",
        profile: header ? header.profile : null,
        library: header ? header.library : null,
        messages: lines.length,
        chunks: indexed.chunkIndexes.length,
        compressions: [...new Set(indexed.chunkIndexes.map((c) => c.compression))],
        channels: [...indexed.channelsById.values()].map((c) => ({ id: c.id, topic: c.topic, metadata: Object.fromEntries(c.metadata) })),
        statistics_message_count: stats ? stats.messageCount : null,
        metadata_records: metadataCount,
        data_crc_checked: dataCrcOk,
      }) + "\n",
    );
  } finally {
    await handle.close();
  }
}

main().catch((err) => {
  process.stderr.write(`dump_mcap: ${err && err.stack ? err.stack : err}\n`);
  process.exit(1);
});
