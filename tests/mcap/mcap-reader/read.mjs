// Independent check of an MCAP file written by lfc (lfc-topic record, lfcd's onboard log): reads
// it with Foxglove's own libraries, @mcap/core (McapStreamReader: every record in file order;
// McapIndexedReader: summary, chunk indexes and message indexes, as Foxglove opens a file) with
// @mcap/support's decompression (zstd, lz4), and prints one line per fact:
//   header <profile> <library>
//   schema <id> <name> <encoding> <bytes> <has-struct> <ros2idl-delimited>
//   channel <id> <topic> <schemaId> <messageEncoding>
//   channel_meta <id> <dds_topic or -> <offered_qos_profiles: yaml|missing> <qos profiles listed>
//   metadata <name> <key>=<value> ...       (every Metadata record; values with spaces as _)
//   count <channelId> <messages>
//   cdr <channelId> <messages with a CDR little-endian encapsulation header>
//   stats <messageCount> <schemaCount> <channelCount> <chunkCount>
//   indexed <chunkIndexes> <summaryOffsetGroups> <messages read through the indexes>
//   chunks <count> <compression>            (from the chunk indexes)
//   indexed_count <channelId> <messages read through the indexes>
//   seek <startNs> <endNs> <messages> <chunks overlapping>   (with --seek START END: an indexed
//        read of that log-time range; every message checked to lie in it, in time order)
//   error <text>          (anything inconsistent)
//   done
// Exit status 0 when no error line was printed.
// usage: node read.mjs FILE.mcap [--seek START_NS END_NS]
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import { open, readFile } from "node:fs/promises";

const file = process.argv[2];
if (!file) {
  console.error("usage: node read.mjs FILE.mcap [--seek START_NS END_NS]");
  process.exit(2);
}
const seekAt = process.argv.indexOf("--seek");
const seek = seekAt > 0 ? [BigInt(process.argv[seekAt + 1]), BigInt(process.argv[seekAt + 2])] : undefined;
const decompressHandlers = await loadDecompressHandlers();
const errors = [];
const DELIM = "=".repeat(80) + "\nIDL: ";

// --- every record, in file order --------------------------------------------------------------
const reader = new McapStreamReader({ validateCrcs: true, decompressHandlers });
reader.append(new Uint8Array(await readFile(file)));
const schemas = new Map();
const channels = new Map();
const counts = new Map();
const cdr = new Map();
const chunkCompressions = new Map();
let footer = false;
let stats;
for (;;) {
  let rec;
  try {
    rec = reader.nextRecord();
  } catch (e) {
    errors.push(`parse: ${e.message}`);
    break;
  }
  if (!rec) break;
  switch (rec.type) {
    case "Header":
      console.log(`header ${rec.profile} ${rec.library.replaceAll(" ", "_")}`);
      break;
    case "Schema": {
      const text = new TextDecoder().decode(rec.data);
      const short = rec.name.split("/").pop();
      const hasStruct = text.includes(`struct ${short} {`);
      // rosbag2's ros2idl layout: the root's own delimiter first, then one before each dependency.
      const delimited = text.startsWith(`${DELIM}${rec.name}\n`);
      if (!schemas.has(rec.id)) console.log(`schema ${rec.id} ${rec.name} ${rec.encoding} ${rec.data.byteLength} ${hasStruct} ${delimited}`);
      if (!hasStruct) errors.push(`schema ${rec.name} has no 'struct ${short}'`);
      schemas.set(rec.id, rec);
      break;
    }
    case "Channel": {
      if (!schemas.has(rec.schemaId)) errors.push(`channel ${rec.topic} refers to unknown schema ${rec.schemaId}`);
      if (!channels.has(rec.id)) {
        console.log(`channel ${rec.id} ${rec.topic} ${rec.schemaId} ${rec.messageEncoding}`);
        const qos = rec.metadata.get("offered_qos_profiles");
        const profiles = qos === undefined ? 0 : (qos.match(/^- history: /gm) ?? []).length;
        console.log(`channel_meta ${rec.id} ${rec.metadata.get("dds_topic") ?? "-"} ${qos === undefined ? "missing" : "yaml"} ${profiles}`);
      }
      channels.set(rec.id, rec);
      break;
    }
    case "Message": {
      if (!channels.has(rec.channelId)) errors.push(`message on unknown channel ${rec.channelId}`);
      counts.set(rec.channelId, (counts.get(rec.channelId) ?? 0) + 1);
      const d = rec.data;
      if (d.byteLength >= 4 && d[0] === 0 && d[1] === 1) cdr.set(rec.channelId, (cdr.get(rec.channelId) ?? 0) + 1);
      break;
    }
    case "Metadata": {
      const kv = [...rec.metadata].map(([k, v]) => `${k}=${v.replaceAll(" ", "_")}`);
      console.log(`metadata ${rec.name} ${kv.join(" ")}`);
      break;
    }
    case "Statistics": {
      stats = rec;
      console.log(`stats ${rec.messageCount} ${rec.schemaCount} ${rec.channelCount} ${rec.chunkCount}`);
      let total = 0;
      for (const [, n] of counts) total += n;
      if (BigInt(total) !== rec.messageCount) errors.push(`statistics say ${rec.messageCount} messages, data section has ${total}`);
      for (const [id, n] of rec.channelMessageCounts) {
        if (BigInt(counts.get(id) ?? 0) !== n) errors.push(`statistics: channel ${id} has ${n}, data section ${counts.get(id) ?? 0}`);
      }
      break;
    }
    case "Footer":
      footer = true;
      break;
    default:
      break;
  }
}
if (!footer) errors.push("no footer");
if (!reader.done()) errors.push("reader not done after the footer");
for (const [id, n] of counts) {
  console.log(`count ${id} ${n}`);
  console.log(`cdr ${id} ${cdr.get(id) ?? 0}`);
}

// --- through the summary and the indexes, as Foxglove opens a file -----------------------------
const handle = await open(file, "r");
const readable = {
  size: async () => BigInt((await handle.stat()).size),
  read: async (offset, size) => {
    const buf = new Uint8Array(Number(size));
    await handle.read(buf, 0, Number(size), Number(offset));
    return buf;
  },
};
try {
  const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const byChannel = new Map();
  let total = 0;
  let last = -1n;
  for await (const m of indexed.readMessages({ validateCrcs: true })) {
    byChannel.set(m.channelId, (byChannel.get(m.channelId) ?? 0) + 1);
    if (m.logTime < last) errors.push(`indexed read out of time order at ${m.logTime}`);
    last = m.logTime;
    ++total;
  }
  console.log(`indexed ${indexed.chunkIndexes.length} ${indexed.summaryOffsetsByOpcode.size} ${total}`);
  for (const c of indexed.chunkIndexes) chunkCompressions.set(c.compression, (chunkCompressions.get(c.compression) ?? 0) + 1);
  for (const [c, n] of chunkCompressions) console.log(`chunks ${n} ${c === "" ? "none" : c}`);
  for (const [id, n] of byChannel) console.log(`indexed_count ${id} ${n}`);
  if (stats && BigInt(total) !== stats.messageCount) errors.push(`indexed read found ${total} messages, statistics ${stats.messageCount}`);
  if (seek) {
    let n = 0;
    let prev = -1n;
    for await (const m of indexed.readMessages({ startTime: seek[0], endTime: seek[1], validateCrcs: true })) {
      if (m.logTime < seek[0] || m.logTime > seek[1]) errors.push(`seek returned a message at ${m.logTime}, outside the range`);
      if (m.logTime < prev) errors.push(`seek out of time order at ${m.logTime}`);
      prev = m.logTime;
      ++n;
    }
    const overlapping = indexed.chunkIndexes.filter((c) => c.messageEndTime >= seek[0] && c.messageStartTime <= seek[1]).length;
    console.log(`seek ${seek[0]} ${seek[1]} ${n} ${overlapping}`);
  }
} catch (e) {
  errors.push(`indexed: ${e.message}`);
}
await handle.close();
for (const e of errors) console.log(`error ${e}`);
console.log("done");
process.exit(errors.length ? 1 : 0);
