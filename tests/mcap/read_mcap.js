// Reads one y6sim MCAP file with @mcap/core's indexed reader and checks it (docs/replay.md,
// "Tests"): the summary CRC (checked by the reader on opening), the chunk CRCs (validateCrcs),
// the data section CRC, the statistics, message counts per topic against the run's CSV, a
// time-window query, every foxglove.* message against @foxglove/schemas' JSON schema, the
// metadata and the attachment, /events against the run JSON (each segment's start, each fault's
// onset, the status last), and, with a third file, that this one (exported after the fact with
// `y6sim export mcap`) has its topics, counts and /state messages. zstd chunks are read through
// fzstd's decompressor.
//
// Usage: node read_mcap.js FILE.mcap RUN.csv RUN.json [FLOWN.mcap]
"use strict";
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { crc32 } = require("@foxglove/crc");
const foxglove = require("@foxglove/schemas/jsonschema");
const fzstd = require("fzstd");

const decompressHandlers = { zstd: (data, size) => {
  const out = fzstd.decompress(data);
  if (BigInt(out.length) !== size) throw new Error(`zstd chunk: ${out.length} bytes, the chunk says ${size}`);
  return out;
} };
const [file, csv, runJson, flown] = process.argv.slice(2);
let failures = 0;
function check(ok, what) {
  if (!ok) {
    failures++;
    console.error("FAIL: " + what);
  }
}

/// The few JSON-schema keywords Foxglove's schemas use: type, properties (no others allowed),
/// required, items, oneOf of consts, minimum, maximum.
function validate(schema, value, path, errors) {
  if (schema.oneOf) {
    if (!schema.oneOf.some((s) => s.const === value)) errors.push(`${path}: ${JSON.stringify(value)} is none of oneOf`);
    return;
  }
  const types = [].concat(schema.type || []);
  const typeOf = (v) =>
    v === null ? "null" : Array.isArray(v) ? "array" : Number.isInteger(v) ? "integer" : typeof v;
  const t = typeOf(value);
  if (types.length && !types.some((x) => x === t || (x === "number" && t === "integer"))) {
    errors.push(`${path}: type ${t}, schema wants ${types.join("|")}`);
    return;
  }
  if (schema.minimum !== undefined && value < schema.minimum) errors.push(`${path}: below minimum`);
  if (schema.maximum !== undefined && value > schema.maximum) errors.push(`${path}: above maximum`);
  if (t === "object" && schema.properties) {
    for (const r of schema.required || []) if (!(r in value)) errors.push(`${path}: no field ${r}`);
    for (const [k, v] of Object.entries(value)) {
      if (!(k in schema.properties)) errors.push(`${path}: unknown field ${k}`);
      else validate(schema.properties[k], v, `${path}.${k}`, errors);
    }
  }
  if (t === "array" && schema.items) value.forEach((v, i) => validate(schema.items, v, `${path}[${i}]`, errors));
}

async function open(path) {
  const bytes = fs.readFileSync(path);
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => new Uint8Array(bytes.buffer, bytes.byteOffset + Number(offset), Number(length)),
  };
  return { bytes, reader: await McapIndexedReader.Initialize({ readable, decompressHandlers }) };
}

/// Every message of a file: [topic, log time, text].
async function messagesOf(reader) {
  const topics = new Map([...reader.channelsById.values()].map((c) => [c.id, c.topic]));
  const out = [];
  for await (const m of reader.readMessages({ validateCrcs: true })) out.push([topics.get(m.channelId), m.logTime, new TextDecoder().decode(m.data)]);
  return out;
}

async function main() {
  const { bytes, reader } = await open(file);
  const compressed = reader.chunkIndexes.filter((c) => c.compression === "zstd").length;
  const stats = reader.statistics;
  check(stats !== undefined, "the summary has statistics");
  check(reader.chunkIndexes.length >= 1, "the summary has chunk indexes");
  // Data End's CRC: every byte before it (Data End is 13 bytes, just before the summary).
  const dataEnd = Number(reader.footer.summaryStart) - 13;
  check(reader.dataSectionCrc === crc32(bytes.subarray(0, dataEnd)), "data section CRC");

  for (const schema of reader.schemasById.values()) {
    try {
      JSON.parse(new TextDecoder().decode(schema.data));
    } catch (e) {
      check(false, `schema ${schema.name} is not JSON: ${e}`);
    }
  }
  const rows = fs.readFileSync(csv, "utf8").trim().split("\n").length - 1;
  const topics = new Map([...reader.channelsById.values()].map((c) => [c.id, c.topic]));
  const count = {};
  const times = [];
  const events = [];
  const errors = [];
  let total = 0;
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const topic = topics.get(m.channelId);
    count[topic] = (count[topic] || 0) + 1;
    total++;
    if (topic === "/tf") times.push(m.logTime);
    const channel = reader.channelsById.get(m.channelId);
    const schema = reader.schemasById.get(channel.schemaId);
    check(channel.messageEncoding === "json" && schema.encoding === "jsonschema", `${topic}: json with jsonschema`);
    const value = JSON.parse(new TextDecoder().decode(m.data));
    if (schema.name.startsWith("foxglove.")) {
      const published = foxglove[schema.name.slice("foxglove.".length)];
      check(published !== undefined, `${schema.name} is one of @foxglove/schemas`);
      if (published && errors.length < 10) validate(published, value, topic, errors);
    }
    if (topic === "/tf") {
      check(value.parent_frame_id === "world" && value.child_frame_id === "base_link", "/tf: world -> base_link");
      const ns = BigInt(value.timestamp.sec) * 1000000000n + BigInt(value.timestamp.nsec);
      check(ns === m.logTime, "/tf: timestamp = log time");
    }
    if (topic === "/state") check("t" in value && "p_x" in value && "rotor_1" in value, "/state: columns");
    if (topic === "/events") events.push(value);
  }
  for (const e of errors) check(false, e);
  check(BigInt(total) === stats.messageCount, `statistics: ${stats.messageCount} messages, read ${total}`);
  for (const [id, n] of stats.channelMessageCounts) check(BigInt(count[topics.get(id)] || 0) === n, `count of ${topics.get(id)}`);
  for (const t of ["/tf", "/vehicle/pose", "/reference/pose", "/vehicle/model", "/state"]) {
    check(count[t] === rows, `${t}: ${count[t]} messages, the CSV has ${rows} rows`);
  }
  check(count["/reference/path"] === 1, "/reference/path: once");
  check(count["/vehicle/airframe"] === 1, "/vehicle/airframe: once");
  // /events against the run JSON: each segment's start reached, each fault's onset reached, the
  // status last (INFO when completed, ERROR otherwise), in time order.
  const run = JSON.parse(fs.readFileSync(runJson, "utf8"));
  const texts = events.map((e) => e.message);
  for (const s of run.trajectory_segments || []) {
    if (s.t_start_s <= run.end_time_s) check(texts.some((t) => t.startsWith(`segment ${s.name} starts`)), `/events: segment ${s.name} starts`);
  }
  for (const f of run.faults || []) {
    if (f.t_s <= run.end_time_s) check(texts.some((t) => t.startsWith(`${f.name} starts: `)), `/events: ${f.name} starts`);
    if (f.end_s !== null && f.end_s <= run.end_time_s) check(texts.some((t) => t.startsWith(`${f.name} ends`)), `/events: ${f.name} ends`);
  }
  const last = events[events.length - 1];
  check(last !== undefined && last.message.startsWith(`${run.status} at t = `) && last.level === (run.status === "completed" ? 2 : 4),
        `/events: the status last (${last && last.message})`);
  const stamps = events.map((e) => BigInt(e.timestamp.sec) * 1000000000n + BigInt(e.timestamp.nsec));
  check(stamps.every((t, i) => i === 0 || t >= stamps[i - 1]), "/events: in time order");

  // A time window over the middle third: as many /tf messages as the full read has there.
  const t0 = times[Math.floor(times.length / 3)], t1 = times[Math.floor((2 * times.length) / 3)];
  const expected = times.filter((t) => t >= t0 && t <= t1).length;
  let windowed = 0;
  for await (const m of reader.readMessages({ topics: ["/tf"], startTime: t0, endTime: t1 })) {
    check(m.logTime >= t0 && m.logTime <= t1, "window: log time inside");
    windowed++;
  }
  check(windowed > 0 && windowed === expected, `window [${t0}, ${t1}]: ${windowed} /tf messages, expected ${expected}`);

  // The whole file again, record by record, with the stream reader (chunk CRCs on).
  const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
  stream.append(bytes);
  const seen = {};
  for (let r; (r = stream.nextRecord()) !== undefined; ) seen[r.type] = (seen[r.type] || 0) + 1;
  check(stream.done(), "stream reader: reached the end magic");
  check(seen.Message === total, `stream reader: ${seen.Message} messages, the indexed reader ${total}`);
  check(seen.DataEnd === 1 && seen.Footer === 1 && seen.Statistics === 1, "stream reader: Data End, Statistics, Footer");
  check(seen.MessageIndex >= reader.chunkIndexes.length && seen.ChunkIndex === reader.chunkIndexes.length,
        "stream reader: message indexes and chunk indexes");

  const metadata = [];
  for await (const m of reader.readMetadata({ name: "y6sim" })) metadata.push(m);
  check(metadata.length === 1, "one y6sim metadata record");
  if (metadata.length === 1) {
    for (const k of ["scenario", "controller", "seed", "version", "config_hash"]) check(metadata[0].metadata.has(k), `metadata ${k}`);
  }
  const attachments = [];
  for await (const a of reader.readAttachments({ validateCrcs: true })) attachments.push(a);
  check(attachments.length === 2 && attachments.every((a) => a.data.length > 0) &&
        attachments.map((a) => a.name).join(" ") === "config.txt scenario.yaml", "attachments config.txt and scenario.yaml");
  const scenarioYaml = attachments.find((a) => a.name === "scenario.yaml");
  if (scenarioYaml) {
    const text = new TextDecoder().decode(scenarioYaml.data);
    check(scenarioYaml.mediaType === "application/yaml" && new RegExp(`^name: ${run.scenario}$`, "m").test(text),
          `scenario.yaml is the run's scenario (${run.scenario})`);
  }

  // docs/foxglove_layout.json (with Y6SIM_LAYOUT): every plotted /state field is one of this
  // file's /state schema, every topic of the 3D panel and the Log panel one of its topics.
  if (process.env.Y6SIM_LAYOUT) {
    const layout = JSON.parse(fs.readFileSync(process.env.Y6SIM_LAYOUT, "utf8"));
    const stateSchema = [...reader.schemasById.values()].find((x) => x.name === "y6sim.State");
    const fields = Object.keys(JSON.parse(new TextDecoder().decode(stateSchema.data)).properties);
    const fileTopics = new Set(topics.values());
    let plotted = 0;
    for (const [id, config] of Object.entries(layout.configById)) {
      for (const p of config.paths || []) {
        const m = /^\/state\.(\w+)$/.exec(p.value);
        check(m !== null && fields.includes(m[1]), `layout ${id}: ${p.value} is a /state field`);
        plotted++;
      }
      for (const t of Object.keys(config.topics || {})) check(fileTopics.has(t), `layout ${id}: topic ${t} is in the file`);
      if (config.topicToRender) check(fileTopics.has(config.topicToRender), `layout ${id}: ${config.topicToRender} is in the file`);
    }
    check(plotted > 0 && layout.configById["3D!y6sim"].followTf === "base_link", "layout: plots, and a 3D panel following base_link");
  }

  // An exported file (y6sim export mcap) against the flown one: the same topics and counts, and the
  // same /state text (both are the CSV's digits); the poses are rebuilt from the CSV's attitude.
  if (flown) {
    const a = await messagesOf(reader), b = await messagesOf((await open(flown)).reader);
    check(a.length === b.length, `exported: ${a.length} messages, the flown file ${b.length}`);
    const topicsOf = (r) => [...r.channelsById.values()].map((c) => c.topic).join(" ");
    check(topicsOf(reader) === topicsOf((await open(flown)).reader), "exported: the flown file's topics");
    let same = 0, states = 0;
    for (let i = 0; i < Math.min(a.length, b.length); i++) {
      check(a[i][0] === b[i][0] && a[i][1] === b[i][1], `exported: message ${i} on ${a[i][0]} at ${a[i][1]}, flown ${b[i][0]} at ${b[i][1]}`);
      if (a[i][0] === "/state") { states++; if (a[i][2] === b[i][2]) same++; }
      if (failures > 10) break;
    }
    check(states === rows && same === states, `exported: ${same} of ${states} /state messages as flown`);
  }

  console.log(`${file}: ${bytes.length} bytes, ${total} messages in ${reader.chunkIndexes.length} chunks ` +
              `(${compressed} zstd), ${rows} rows, ${events.length} events; window ${windowed}; ${failures} failures`);
  process.exit(failures ? 1 : 0);
}
main().catch((e) => {
  console.error("FAIL: " + (e && e.stack ? e.stack : e));
  process.exit(1);
});
