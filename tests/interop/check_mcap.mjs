// Reads an MCAP file written by mitori with the MCAP reference reader for JavaScript
// (@mcap/core, @mcap/nodejs, @mcap/support) and decodes every message with Foxglove's OMG IDL
// parser and CDR reader, the way Foxglove itself opens a mitori recording.
//
//   node check_mcap.mjs FILE EXPECTED_JSON
//
// EXPECTED_JSON is {"topic": count, ...}: the file must hold exactly these topics, and each
// topic exactly that many messages that decode. Checked on the way:
//   - the indexed reader (summary CRC checked on open) reads every message with validateCrcs;
//   - the stream reader (validateCrcs) parses the whole file record by record and ends done();
//   - both readers see the same messages per channel, and the Statistics record agrees;
//   - the file carries its CRCs (a CRC of 0 means "not computed", and the readers then check
//     nothing), and the data-section CRC, which neither reader checks, is recomputed here;
//   - every channel's schema is "omgidl" and parses with @foxglove/omgidl-parser, and every
//     message decodes with @foxglove/omgidl-serialization (a failure is an error).
// Exit 0 when all holds, 1 otherwise (with the reasons), 2 on bad arguments.
import { open } from "node:fs/promises";
import { createReadStream } from "node:fs";

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

const [file, expectedArg] = process.argv.slice(2);
if (!file || !expectedArg) {
  console.error("usage: node check_mcap.mjs FILE EXPECTED_JSON   (EXPECTED_JSON: {\"topic\": count, ...})");
  process.exit(2);
}
let expected;
try {
  expected = JSON.parse(expectedArg);
  if (typeof expected !== "object" || expected === null || Array.isArray(expected)) throw new Error("not an object");
  for (const [t, n] of Object.entries(expected))
    if (!Number.isInteger(n) || n < 0) throw new Error(`count for '${t}' is not a non-negative integer`);
} catch (e) {
  console.error(`check_mcap: EXPECTED_JSON is not {"topic": count, ...}: ${e.message}`);
  process.exit(2);
}

const errors = [];
const fail = (msg) => errors.push(msg);

// CRC-32 (ISO-HDLC, as MCAP and zlib use), written out so the check needs nothing beyond the
// pinned packages and works on Node 18 (Debian 12), which has no zlib.crc32.
const CRC_TABLE = (() => {
  const t = new Uint32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[n] = c >>> 0;
  }
  return t;
})();
function crc32Update(crc, bytes) {
  let c = crc ^ 0xffffffff;
  for (let i = 0; i < bytes.length; i++) c = CRC_TABLE[(c ^ bytes[i]) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

// JSON for humans: BigInt as a number-looking string, long typed arrays shortened.
function toJson(value) {
  return JSON.stringify(value, (_k, v) => {
    if (typeof v === "bigint") return v.toString();
    if (ArrayBuffer.isView(v)) {
      const a = Array.from(v, (x) => (typeof x === "bigint" ? x.toString() : x));
      return a.length > 16 ? [...a.slice(0, 16), `... (${a.length} in all)`] : a;
    }
    return v;
  });
}

const decompressHandlers = await loadDecompressHandlers();

// One decoder per channel, from the channel's own schema.
function makeDecoders(schemasById, channelsById) {
  const decoders = new Map(); // channel id -> MessageReader
  for (const [id, ch] of channelsById) {
    const where = `channel ${id} (${ch.topic})`;
    if (ch.messageEncoding !== "cdr") {
      fail(`${where}: message encoding '${ch.messageEncoding}', expected 'cdr'`);
      continue;
    }
    const schema = schemasById.get(ch.schemaId);
    if (!schema) {
      fail(`${where}: schema ${ch.schemaId} is not in the file`);
      continue;
    }
    if (schema.encoding !== "omgidl") {
      fail(`${where}: schema encoding '${schema.encoding}', expected 'omgidl'`);
      continue;
    }
    const text = new TextDecoder().decode(schema.data);
    try {
      const parsed = parseIDL(text);
      decoders.set(id, new MessageReader(schema.name, parsed));
    } catch (e) {
      fail(`${where}: schema '${schema.name}' does not parse with @foxglove/omgidl-parser: ${e.message}\n--- schema text:\n${text}\n---`);
    }
  }
  return decoders;
}

// 1. The indexed reader: what Foxglove and `mcap cat` use on a file with a summary.
const fh = await open(file, "r");
let reader;
try {
  reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(fh), decompressHandlers });
} catch (e) {
  await fh.close();
  console.error(`FAIL ${file}: the indexed reader cannot open it: ${e.message}`);
  process.exit(1);
}

if (reader.footer.summaryCrc === 0) fail("the footer's summary CRC is 0 (not written), so it was not validated");
if (reader.dataSectionCrc === undefined) fail("the DataEnd record's data-section CRC is 0 (not written)");
if (!reader.statistics) fail("the file has no Statistics record");

const decoders = makeDecoders(reader.schemasById, reader.channelsById);
const perChannel = new Map(); // id -> {indexed, streamed, decoded, failed, first, firstError}
for (const id of reader.channelsById.keys())
  perChannel.set(id, { indexed: 0, streamed: 0, decoded: 0, failed: 0, first: undefined, firstError: undefined });

try {
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const c = perChannel.get(m.channelId);
    if (!c) {
      fail(`a message on channel ${m.channelId}, which has no Channel record`);
      continue;
    }
    c.indexed++;
    const dec = decoders.get(m.channelId);
    if (!dec) continue; // the channel's schema problem is already reported
    try {
      const value = dec.readMessage(m.data);
      if (c.decoded === 0) c.first = value;
      c.decoded++;
    } catch (e) {
      c.failed++;
      c.firstError ??= `message sequence ${m.sequence}: ${e.message}`;
    }
  }
} catch (e) {
  fail(`the indexed reader failed while reading messages (validateCrcs: true): ${e.message}`);
}
const chunkIndexCount = reader.chunkIndexes.length;
const dataEndOffset = reader.dataEndOffset;
const expectedDataCrc = reader.dataSectionCrc;
const statistics = reader.statistics;
await fh.close();

// 2. The stream reader over the whole file: every record parses, every chunk's CRC holds, and
// the file ends in a valid footer. The data-section CRC (file start to the DataEnd record) is
// recomputed on the same pass.
const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers, includeChunks: true });
let dataCrc = 0;
let offset = 0n;
let streamDataEndCrc;
const compressions = new Map(); // compression -> chunks
let chunksWithoutCrc = 0;
try {
  for await (const piece of createReadStream(file, { highWaterMark: 64 * 1024 })) {
    const bytes = new Uint8Array(piece.buffer, piece.byteOffset, piece.byteLength);
    const end = offset + BigInt(bytes.length);
    if (offset < dataEndOffset) {
      const take = end <= dataEndOffset ? bytes.length : Number(dataEndOffset - offset);
      dataCrc = crc32Update(dataCrc, bytes.subarray(0, take));
    }
    offset = end;
    stream.append(bytes);
    for (let r; (r = stream.nextRecord()); ) {
      if (r.type === "Message") {
        const c = perChannel.get(r.channelId);
        if (c) c.streamed++;
        else fail(`the stream reader saw a message on channel ${r.channelId}, which the summary does not list`);
      } else if (r.type === "Chunk") {
        const name = r.compression === "" ? "none" : r.compression;
        compressions.set(name, (compressions.get(name) ?? 0) + 1);
        if (r.uncompressedCrc === 0) chunksWithoutCrc++;
      } else if (r.type === "DataEnd") {
        streamDataEndCrc = r.dataSectionCrc;
      }
    }
  }
  if (!stream.done()) fail(`the stream reader did not reach a valid footer (${stream.bytesRemaining()} bytes unparsed)`);
} catch (e) {
  fail(`the stream reader failed (validateCrcs: true): ${e.message}`);
}
if (chunksWithoutCrc > 0) fail(`${chunksWithoutCrc} chunk(s) have an uncompressed CRC of 0 (not written), so they were not validated`);
if (expectedDataCrc !== undefined && dataCrc !== expectedDataCrc)
  fail(`data-section CRC is ${dataCrc}, the DataEnd record says ${expectedDataCrc}`);
if (streamDataEndCrc !== undefined && expectedDataCrc !== undefined && streamDataEndCrc !== expectedDataCrc)
  fail(`the stream and indexed readers disagree on the DataEnd CRC (${streamDataEndCrc} vs ${expectedDataCrc})`);
const chunkTotal = [...compressions.values()].reduce((a, b) => a + b, 0);
if (chunkTotal !== chunkIndexCount) fail(`the stream has ${chunkTotal} chunks, the summary indexes ${chunkIndexCount}`);

// 3. Per channel: both readers, the Statistics record and the decoder agree.
console.log(`${file}`);
console.log(`  library '${reader.header.library}', profile '${reader.header.profile}', ${chunkTotal} chunk(s): ` +
  [...compressions].map(([k, v]) => `${k} ${v}`).join(", ") +
  `, summary CRC ${reader.footer.summaryCrc}, data CRC ${expectedDataCrc ?? 0}`);
const decodedByTopic = new Map();
let totalIndexed = 0;
for (const [id, c] of perChannel) {
  const ch = reader.channelsById.get(id);
  const schema = reader.schemasById.get(ch.schemaId);
  const stat = statistics?.channelMessageCounts.get(id);
  totalIndexed += c.indexed;
  console.log(`  channel ${id} ${ch.topic} [${schema?.name ?? "no schema"}]: indexed ${c.indexed}, streamed ${c.streamed}, ` +
    `statistics ${stat ?? "none"}, decoded ${c.decoded}, decode failures ${c.failed}`);
  if (c.first !== undefined) console.log(`    first: ${toJson(c.first)}`);
  if (c.streamed !== c.indexed) fail(`${ch.topic}: the stream reader saw ${c.streamed} messages, the indexed reader ${c.indexed}`);
  if (statistics && stat !== BigInt(c.indexed))
    fail(`${ch.topic}: Statistics says ${stat ?? "nothing"}, the file holds ${c.indexed}`);
  if (c.failed > 0) fail(`${ch.topic}: ${c.failed} message(s) do not decode; first: ${c.firstError}`);
  decodedByTopic.set(ch.topic, (decodedByTopic.get(ch.topic) ?? 0) + c.decoded);
}
if (statistics) {
  if (statistics.messageCount !== BigInt(totalIndexed))
    fail(`Statistics.messageCount is ${statistics.messageCount}, the file holds ${totalIndexed}`);
  if (statistics.channelCount !== reader.channelsById.size)
    fail(`Statistics.channelCount is ${statistics.channelCount}, the summary has ${reader.channelsById.size} channels`);
  if (statistics.chunkCount !== chunkIndexCount)
    fail(`Statistics.chunkCount is ${statistics.chunkCount}, the summary indexes ${chunkIndexCount} chunks`);
}

// 4. The decoded count per topic is exactly what was published.
for (const [topic, want] of Object.entries(expected)) {
  const got = decodedByTopic.get(topic) ?? 0;
  if (got !== want) fail(`${topic}: ${got} message(s) decoded, ${want} published`);
}
for (const topic of decodedByTopic.keys())
  if (!(topic in expected)) fail(`${topic}: in the file but not expected`);

if (errors.length > 0) {
  for (const e of errors) console.error(`FAIL ${file}: ${e}`);
  process.exit(1);
}
console.log(`OK ${file}: ` + [...decodedByTopic].map(([t, n]) => `${t} ${n}`).join(", "));
