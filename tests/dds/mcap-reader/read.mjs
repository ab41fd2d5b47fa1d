// Independent check of an MCAP file written by `lfc-topic record`: reads every record with
// @mcap/core's McapStreamReader (the reader Foxglove uses) and prints one line per fact:
//   header <profile> <library>
//   schema <id> <name> <encoding> <bytes> <has-struct>
//   channel <id> <topic> <schemaId> <messageEncoding>
//   count <channelId> <messages>
//   cdr <channelId> <messages with a CDR little-endian encapsulation header>
//   stats <messageCount> <schemaCount> <channelCount>
//   error <text>          (anything inconsistent)
//   done
// Exit status 0 when no error line was printed.
import { McapStreamReader } from "@mcap/core";
import { readFileSync } from "node:fs";

const file = process.argv[2];
if (!file) {
  console.error("usage: node read.mjs FILE.mcap");
  process.exit(2);
}
const reader = new McapStreamReader({ validateCrcs: true });
reader.append(new Uint8Array(readFileSync(file)));
const schemas = new Map();
const channels = new Map();
const counts = new Map();
const cdr = new Map();
const errors = [];
let footer = false;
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
      console.log(`header ${rec.profile} ${rec.library}`);
      break;
    case "Schema": {
      const text = new TextDecoder().decode(rec.data);
      const short = rec.name.split("/").pop();
      const hasStruct = text.includes(`struct ${short} {`);
      if (!schemas.has(rec.id)) console.log(`schema ${rec.id} ${rec.name} ${rec.encoding} ${rec.data.byteLength} ${hasStruct}`);
      if (!hasStruct) errors.push(`schema ${rec.name} has no 'struct ${short}'`);
      schemas.set(rec.id, rec);
      break;
    }
    case "Channel":
      if (!schemas.has(rec.schemaId)) errors.push(`channel ${rec.topic} refers to unknown schema ${rec.schemaId}`);
      if (!channels.has(rec.id)) console.log(`channel ${rec.id} ${rec.topic} ${rec.schemaId} ${rec.messageEncoding}`);
      channels.set(rec.id, rec);
      break;
    case "Message": {
      if (!channels.has(rec.channelId)) errors.push(`message on unknown channel ${rec.channelId}`);
      counts.set(rec.channelId, (counts.get(rec.channelId) ?? 0) + 1);
      const d = rec.data;
      if (d.byteLength >= 4 && d[0] === 0 && d[1] === 1) cdr.set(rec.channelId, (cdr.get(rec.channelId) ?? 0) + 1);
      break;
    }
    case "Statistics": {
      console.log(`stats ${rec.messageCount} ${rec.schemaCount} ${rec.channelCount}`);
      let total = 0;
      for (const [id, n] of counts) total += n;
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
for (const e of errors) console.log(`error ${e}`);
console.log("done");
process.exit(errors.length ? 1 : 0);
