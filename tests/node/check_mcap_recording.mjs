// An independent reader of the project's MCAP recordings: @mcap/core from the npm registry (its
// indexed reader and its stream reader), zstd by fzstd. Run by tests/cli/mcap_node_test.cpp:
//
//   node check_mcap_recording.mjs RECORDING_DIR            a whole recording: every channel and
//       schema, message counts equal to the cycles recorded, values equal to telemetry.csv's
//   node check_mcap_recording.mjs RECORDING_DIR --cut      a file cut by a kill: the stream reader
//       reads every complete chunk and stops at the cut; those cycles equal telemetry.csv's
//
// Prints one JSON line of what it found; exits 1 with the reason on the first disagreement.

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress } from "fzstd";
import fs from "node:fs";

const dir = process.argv[2];
const cut = process.argv.includes("--cut");
const fail = (why) => {
  console.error("check_mcap_recording: " + why);
  process.exit(1);
};
const bytes = fs.readFileSync(dir + "/recording.mcap");
const decompressHandlers = { zstd: (data, size) => decompress(data, new Uint8Array(Number(size))) };

// telemetry.csv: the exact columns the recorder writes beside the MCAP file.
const csvLines = fs.readFileSync(dir + "/telemetry.csv", "utf8").split("\n");
const columns = csvLines[0].split(",");
const col = Object.fromEntries(columns.map((c, i) => [c, i]));
const rows = new Map();  // cycle → cells
for (const line of csvLines.slice(1)) {
  const cells = line.split(",");
  if (cells.length !== columns.length) continue;  // the line a kill cut short
  rows.set(Number(cells[col.cycle]), cells);
}
const lastCsvCycle = Math.max(0, ...rows.keys());
const beyondCsv = new Set();
const joints = columns.filter((c) => c.startsWith("ctl_alpha_rad_")).length;
const cables = columns.filter((c) => c.startsWith("ctl_setpoint_m_")).length;

const expected = {
  "/arm/joints": "cdhm.JointState",
  "/arm/cables": "cdhm.CableState",
  "/arm/tip": "foxglove.PoseInFrame",
  "/arm/state": "cdhm.ArmState",
  "/arm/estimate": "cdhm.Estimate",
  "/arm/scene": "foxglove.SceneUpdate",
  "/arm/events": "foxglove.Log",
  "/arm/controller_params": "cdhm.ControllerParams",
  "/arm/controller_state": "cdhm.ControllerState",
  "/robot_description": "std_msgs/msg/String",
};

const near = (a, b, tol, what) => {
  if (a === null && Number.isNaN(b)) return;
  if (!(Math.abs(a - b) <= tol)) fail(`${what}: MCAP ${a}, CSV ${b} (more than ${tol} apart)`);
};
// A printed column of the CSV (%.10g: 10 significant digits, its own error up to 5e-10 of the
// value) against the MCAP's: 1e-9, or 1e-9 of the value where that is larger.
const printed = (v) => Math.max(1e-9, Math.abs(v) * 1e-9);
const num = (cells, name) => (cells[col[name]] === "" ? NaN : Number(cells[col[name]]));

// The observer's estimate (design/observer.md): its arrays sized for the arm, its tip near the tip
// from the measured angles. The fused angles stay within 3 sensor σ of the sensors
// (Observer::Tuning::max_deviation_sigma); through every axis's lever arm to the tip that is at
// most Σ_i 2·3σ·(N − i + 1)·pitch (24.5 mm on the shipped arm; 4.9 mm was seen in a 3 s record),
// the arm file's figures from the recording's header.
const header = JSON.parse(fs.readFileSync(dir + "/header.json", "utf8"));
const armFile = JSON.parse(fs.readFileSync(header.arm_file, "utf8"));
const pitch = 2 * armFile.geometry.disk_height_m + armFile.geometry.tube_length_m;
const sigmaRad = (armFile.sensors.noise_counts / armFile.sensors.nominal.gain_counts_per_deg) * Math.PI / 180;
let tipBoundMm = 0;
for (let i = 1; i <= armFile.geometry.joints; ++i) tipBoundMm += 2 * 3 * sigmaRad * (armFile.geometry.joints - i + 1) * pitch * 1000;
let estimates = 0, worstTipGapMm = 0;
function checkEstimate(m) {
  const cells = rows.get(m.cycle);
  if (!cells) return;  // past a cut
  const where = `/arm/estimate cycle ${m.cycle}`;
  if (m.tension_est_N.length !== cables) fail(`${where}: ${m.tension_est_N.length} tensions`);
  if (m.ext_torque_Nm.length !== 2 * joints) fail(`${where}: ${m.ext_torque_Nm.length} torques`);
  if (!Number.isInteger(m.contact_link) || m.contact_link < 0 || m.contact_link > joints) fail(`${where}: contact_link ${m.contact_link}`);
  if (m.tension_est_N.some((t) => !(t >= 0))) fail(`${where}: a negative or missing tension`);
  const gap = Math.hypot(m.tip_est_m[0] * 1000 - num(cells, "tip_x_mm"), m.tip_est_m[1] * 1000 - num(cells, "tip_y_mm"),
                         m.tip_est_m[2] * 1000 - num(cells, "tip_z_mm"));
  worstTipGapMm = Math.max(worstTipGapMm, gap);
  if (!(gap < tipBoundMm)) fail(`${where}: the estimated tip ${gap.toFixed(2)} mm from the measured one (at most ${tipBoundMm.toFixed(1)} mm)`);
  ++estimates;
}

// One decoded message against its CSV row.
let compared = 0;
let lastLoop = null;
function compare(topic, m) {
  if (topic === "/arm/estimate") return checkEstimate(m);
  if (!["/arm/joints", "/arm/cables", "/arm/tip", "/arm/state"].includes(topic)) return;
  const cells = rows.get(m.cycle);
  if (!cells && cut && m.cycle > lastCsvCycle) {
    // Killed: the MCAP file's last chunk may hold cycles the CSV had not flushed yet (every 100 ms).
    beyondCsv.add(m.cycle);
    return;
  }
  if (!cells) fail(`${topic}: cycle ${m.cycle} is not in telemetry.csv`);
  const where = `${topic} cycle ${m.cycle}`;
  if (topic === "/arm/joints") {
    if (m.measured_rad.length !== 2 * joints) fail(`${where}: ${m.measured_rad.length} angles`);
    for (let i = 1; i <= joints; ++i) {
      near(m.measured_rad[2 * i - 2], num(cells, `ctl_alpha_rad_${i}`), 1e-9, `${where} alpha ${i}`);
      near(m.measured_rad[2 * i - 1], num(cells, `ctl_beta_rad_${i}`), 1e-9, `${where} beta ${i}`);
      near(m.controller_desired_rad[2 * i - 2], num(cells, `ctl_alpha_des_rad_${i}`), 1e-9, `${where} alpha_des ${i}`);
      near(m.desired_rad[2 * i - 2], (num(cells, `alpha_des_deg_${i}`) * Math.PI) / 180, 1e-9, `${where} alpha_des_deg ${i}`);
    }
  } else if (topic === "/arm/cables") {
    if (m.setpoint_m.length !== cables) fail(`${where}: ${m.setpoint_m.length} cables`);
    for (let j = 1; j <= cables; ++j) {
      near(m.setpoint_m[j - 1], num(cells, `ctl_setpoint_m_${j}`), 1e-9, `${where} setpoint ${j}`);
      near(m.motor_m[j - 1], num(cells, `motor_mm_${j}`) / 1000, 1e-9, `${where} motor ${j}`);
      near(m.eps_m[j - 1], num(cells, `eps_mm_${j}`) / 1000, 1e-9, `${where} eps ${j}`);
      const tension = num(cells, `tension_N_${j}`);
      near(m.tension_N[j - 1], tension, printed(tension), `${where} tension ${j}`);
      if (m.role[j - 1] !== cells[col[`role_${j}`]]) fail(`${where}: role ${j}`);
    }
  } else if (topic === "/arm/tip") {
    near(m.pose.position.x, num(cells, "tip_x_mm") / 1000, 1e-9, `${where} tip x`);
    near(m.pose.position.y, num(cells, "tip_y_mm") / 1000, 1e-9, `${where} tip y`);
    near(m.pose.position.z, num(cells, "tip_z_mm") / 1000, 1e-9, `${where} tip z`);
    near(m.feed_m, num(cells, "feed_mm") / 1000, 1e-9, `${where} feed`);
    const q = m.pose.orientation;
    near(Math.hypot(q.x, q.y, q.z, q.w), 1, 1e-8, `${where} orientation norm`);
  } else if (topic === "/arm/state") {
    if (m.state !== cells[col.state]) fail(`${where}: state ${m.state}, CSV ${cells[col.state]}`);
    if (m.calls !== cells[col.calls]) fail(`${where}: calls`);
    // The loop's timing rides along (zero where no loop paced the cycles: cdhm convert, cdhm run):
    // its cycle count is the record's own.
    if (typeof m.loop?.cycles !== "number" || (m.loop.cycles !== 0 && m.loop.cycles !== m.cycle))
      fail(`${where}: loop.cycles ${m.loop?.cycles}`);
    lastLoop = m.loop;
  }
  near(m.t_s, num(cells, "t_s"), 5e-7 + 1e-12, `${where} t_s`);  // the CSV prints the time to 1 µs (%.6f)
  ++compared;
}

const decoder = new TextDecoder();
const counts = {};
const cyclesOf = {};
function take(channel, message) {
  const topic = channel.topic;
  counts[topic] = (counts[topic] ?? 0) + 1;
  if (channel.messageEncoding !== "json") fail(`${topic}: encoding ${channel.messageEncoding}`);
  const m = JSON.parse(decoder.decode(message.data));
  if (m.cycle !== undefined && ["/arm/joints", "/arm/cables", "/arm/tip", "/arm/state"].includes(topic))
    (cyclesOf[topic] ??= []).push(m.cycle);
  compare(topic, m);
  return m;
}

// The stream reader: every record in file order.
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true, includeChunks: true });
stream.append(bytes);
const channels = new Map();
const schemas = new Map();
let chunks = 0, footer = false, record;
const streamed = [];
for (;;) {
  try {
    record = stream.nextRecord();
  } catch (e) {
    fail("stream reader: " + e.message);
  }
  if (!record) break;
  if (record.type === "Schema") schemas.set(record.id, record);
  if (record.type === "Channel") channels.set(record.id, record);
  if (record.type === "Chunk") ++chunks;
  if (record.type === "Footer") footer = true;
  if (record.type === "Message") streamed.push(record);
}
for (const message of streamed) take(channels.get(message.channelId), message);
const streamCounts = { ...counts };

for (const [topic, schema] of Object.entries(expected)) {
  const c = [...channels.values()].find((ch) => ch.topic === topic);
  if (!c) fail(`no channel ${topic}`);
  const s = schemas.get(c.schemaId);
  if (!s || s.name !== schema || s.encoding !== "jsonschema") fail(`${topic}: schema ${s?.name} ${s?.encoding}`);
  JSON.parse(decoder.decode(s.data));  // a JSON schema is JSON
}
const cycles = counts["/arm/joints"] ?? 0;
for (const t of ["/arm/cables", "/arm/tip", "/arm/state"])
  if (counts[t] !== cycles) fail(`${t}: ${counts[t]} messages, /arm/joints ${cycles}`);
// The cycles recorded, consecutive from the first.
const seen = cyclesOf["/arm/joints"] ?? [];
for (let k = 1; k < seen.length; ++k) if (seen[k] !== seen[k - 1] + 1) fail(`cycle ${seen[k]} after ${seen[k - 1]}`);

if ((counts["/arm/estimate"] ?? 0) > cycles) fail(`/arm/estimate: ${counts["/arm/estimate"]} messages, more than the cycles`);
const report = { cycles, chunks, compared, counts: streamCounts, footer, done: stream.done(), loop: lastLoop, estimates,
                 worst_tip_gap_mm: worstTipGapMm, tip_gap_bound_mm: tipBoundMm };
if (cut) {
  if (footer) fail("the cut file has its footer");
  if (cycles === 0) fail("no complete chunk before the cut");
  // Every complete record was read: what the reader has left is one record cut short (its
  // length runs past the end of the file).
  const left = stream.bytesRemaining();
  report.bytes_left = left;
  if (left >= 9) {
    const tail = bytes.subarray(bytes.length - left);
    const length = new DataView(tail.buffer, tail.byteOffset + 1, 8).getBigUint64(0, true);
    report.cut_record = { opcode: tail[0], length: Number(length) };
    if (Number(length) <= left - 9) fail(`a complete record of opcode ${tail[0]} left unread after the cut`);
  }
  report.csv_rows = rows.size;
  report.beyond_csv = beyondCsv.size;
  console.log(JSON.stringify(report));
  process.exit(0);
}

// The indexed reader: footer, summary, chunk indexes, message indexes.
if (!footer || !stream.done()) fail("the stream reader did not reach the footer");
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
};
const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
const stats = indexed.statistics;
if (!stats) fail("no statistics record");
if (Number(stats.messageCount) !== streamed.length) fail(`statistics: ${stats.messageCount} messages, the stream ${streamed.length}`);
if (indexed.chunkIndexes.length !== chunks) fail(`${indexed.chunkIndexes.length} chunk indexes, ${chunks} chunks`);
const indexedCounts = {};
let last = 0n;
for await (const message of indexed.readMessages()) {
  const topic = indexed.channelsById.get(message.channelId).topic;
  indexedCounts[topic] = (indexedCounts[topic] ?? 0) + 1;
  if (message.logTime < last) fail("the indexed reader's messages are not in log-time order");
  last = message.logTime;
}
for (const [topic, n] of Object.entries(streamCounts))
  if (indexedCounts[topic] !== n) fail(`${topic}: indexed ${indexedCounts[topic]}, stream ${n}`);
for (const [id, n] of stats.channelMessageCounts)
  if (Number(n) !== indexedCounts[indexed.channelsById.get(id).topic]) fail(`statistics of channel ${id}`);
// Seek: the messages of one topic in the middle second only, through the index.
const mid = stats.messageStartTime + (stats.messageEndTime - stats.messageStartTime) / 2n;
let window = 0;
for await (const message of indexed.readMessages({ topics: ["/arm/joints"], startTime: mid, endTime: mid + 100000000n }))
  if (message.logTime >= mid && message.logTime <= mid + 100000000n) ++window;
report.window_joints = window;
report.metadata = [];
for await (const m of indexed.readMetadata()) report.metadata.push(m.name);
report.attachments = [];
for await (const a of indexed.readAttachments()) report.attachments.push(a.name);
if (rows.size !== cycles) fail(`telemetry.csv has ${rows.size} cycles, the MCAP file ${cycles}`);
console.log(JSON.stringify(report));
