// An independent reader of a cotrack MCAP recording (docs/recording.md): @mcap/core reads the
// file (the indexed reader through the summary, and the stream reader record by record),
// @foxglove/rosmsg parses each channel's ros2msg schema and @foxglove/rosmsg2-serialization
// decodes every message with it. Nothing of cotrack's code is used.
//
//   node check_mcap.mjs --mcap FILE --trajectory trajectory.csv --scenario SCENARIO.yaml
//                       [--launch] [--prefix robot] [--period T0]
//
// Checked for every file: the ros2 profile (profile, encodings, offered_qos_profiles), the data
// section's CRC (which @mcap/core does not check) and the chunk and summary CRCs (which it
// does), the statistics against the messages read, both readers giving the same messages, and
// every message decoding to the end of its bytes. Then the decoded values against
// trajectory.csv (t,robot,x,y,theta,v,omega):
//   - `cotrack run --mcap` (default): every topic at every output time, values exact —
//     odometry (pose, yaw, twist, frames, stamp), cmd_vel (v, ω: the scenario has no drive),
//     broadcasts (robot id, k = t/T0, the offset-shifted pose), the leader's, the origin;
//   - `cotrack launch --mcap` (--launch): every row of trajectory.csv is an odometry message of
//     the recording, stamped origin + t, with its pose (trajectory.csv is made of the odometry
//     the launch heard: at an output time it is the message stamped there), and each broadcast
//     of a sample at an output time carries that odometry's pose, shifted (lockstep sim time).
//   In both, a robot's odometry is REP 105's, in <prefix>I/odom from zero where its base booted
//   — at its scenario pose P, which /tf_static's world → <prefix>I/odom must say exactly — so its
//   world pose is P ⊕ q, computed here from the scenario's own numbers (to rounding: 1e-12).
// Exit status 0 if everything holds, 1 with the failures listed otherwise.

import { readFileSync } from "node:fs";
import * as zlib from "node:zlib";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parse as parseMessageDefinition } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

const args = process.argv.slice(2);
const opt = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const mcapPath = opt("--mcap");
const trajectoryPath = opt("--trajectory");
const scenarioPath = opt("--scenario");
const launch = args.includes("--launch");
const prefix = opt("--prefix", "robot");
const period = Number(opt("--period", "0.04"));

const failures = [];
const fail = (what) => {
  if (failures.length < 40) failures.push(what);
  else if (failures.length === 40) failures.push("… (more)");
};
const check = (cond, what) => {
  if (!cond) fail(what);
};

// ---- the file ----------------------------------------------------------------------------
const bytes = new Uint8Array(readFileSync(mcapPath));
const readable = {
  size: async () => BigInt(bytes.byteLength),
  read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
};
const reader = await McapIndexedReader.Initialize({ readable });
check(reader.header.profile === "ros2", `profile "${reader.header.profile}", expected ros2`);
check(/^cotrack /.test(reader.header.library), `library "${reader.header.library}" does not name cotrack`);

// Data End's CRC: every byte from the file's start to the Data End record (mcap.dev/spec).
const crc32 =
  zlib.crc32 ??
  (await import("@foxglove/crc")).crc32; // Node < 20.15: the CRC @mcap/core itself uses
const dataCrc = crc32(bytes.subarray(0, Number(reader.dataEndOffset))) >>> 0;
check(reader.dataSectionCrc !== undefined, "the Data End record has no CRC");
check(dataCrc === reader.dataSectionCrc, `data section CRC ${dataCrc}, the file says ${reader.dataSectionCrc}`);

// Schemas and channels of the ros2 profile.
const decoders = new Map(); // channel id → MessageReader
for (const [id, channel] of reader.channelsById) {
  check(channel.messageEncoding === "cdr", `${channel.topic}: message encoding ${channel.messageEncoding}`);
  const qos = channel.metadata.get("offered_qos_profiles");
  check(
    typeof qos === "string" && /^- history: 1\n  depth: \d+\n  reliability: [12]\n  durability: [12]\n/.test(qos),
    `${channel.topic}: offered_qos_profiles missing or not rosbag2's YAML: ${JSON.stringify(qos)}`,
  );
  const schema = reader.schemasById.get(channel.schemaId);
  check(schema !== undefined, `${channel.topic}: no schema ${channel.schemaId}`);
  if (!schema) continue;
  check(schema.encoding === "ros2msg", `${schema.name}: schema encoding ${schema.encoding}`);
  check(/^[a-z][a-z0-9_]*\/msg\/[A-Za-z0-9]+$/.test(schema.name), `schema name ${schema.name} is not pkg/msg/Type`);
  const definition = new TextDecoder().decode(schema.data);
  decoders.set(id, new MessageReader(parseMessageDefinition(definition, { ros2: true })));
}

// Every message, by the index and by a plain pass over the records.
const messages = [];
for await (const m of reader.readMessages({ validateCrcs: true })) messages.push(m);
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
const streamed = [];
for (let r; (r = stream.nextRecord()); ) if (r.type === "Message") streamed.push(r);
check(stream.done(), "the stream reader did not reach the end of the file");
check(streamed.length === messages.length, `stream reader: ${streamed.length} messages, indexed reader: ${messages.length}`);
const key = (m) => `${m.channelId}/${m.sequence}/${m.logTime}`;
const byKey = new Map(streamed.map((m) => [key(m), m]));
for (const m of messages) {
  const s = byKey.get(key(m));
  check(s !== undefined && Buffer.compare(Buffer.from(s.data), Buffer.from(m.data)) === 0, `message ${key(m)} differs between the readers`);
}

const stats = reader.statistics;
check(stats !== undefined, "no Statistics record");
if (stats) {
  check(stats.messageCount === BigInt(messages.length), `statistics: ${stats.messageCount} messages, read ${messages.length}`);
  const perChannel = new Map();
  for (const m of messages) perChannel.set(m.channelId, (perChannel.get(m.channelId) ?? 0n) + 1n);
  for (const [id, n] of stats.channelMessageCounts)
    check((perChannel.get(id) ?? 0n) === n, `statistics: channel ${id} has ${n}, read ${perChannel.get(id) ?? 0n}`);
}

// Decoded, by topic, in log-time order.
const byTopic = new Map();
for (const m of messages) {
  const channel = reader.channelsById.get(m.channelId);
  const decoder = decoders.get(m.channelId);
  if (!decoder) continue;
  let value;
  try {
    value = decoder.readMessage(m.data);
  } catch (e) {
    fail(`${channel.topic}: message ${m.sequence} does not decode: ${e.message}`);
    continue;
  }
  // Only the CDR padding (the low two bits of the encapsulation options) may be left over.
  const padding = m.data[3] & 3;
  check(decoder.lastReadByteLength() + padding === m.data.byteLength,
    `${channel.topic}: message ${m.sequence} decodes ${decoder.lastReadByteLength()} of ${m.data.byteLength} bytes (padding ${padding})`);
  if (!byTopic.has(channel.topic)) byTopic.set(channel.topic, []);
  byTopic.get(channel.topic).push({ logTime: m.logTime, publishTime: m.publishTime, value });
}

// ---- against trajectory.csv ----------------------------------------------------------------
const rows = readFileSync(trajectoryPath, "utf8").trim().split("\n").slice(1).map((line) => {
  const [t, robot, x, y, theta, v, omega] = line.split(",").map(Number);
  return { t, robot, x, y, theta, v, omega };
});
// Offsets from the scenario's robot lines, `{id: I, ..., offset: [px, py]}` (flow style, as
// scenarios/paper.yaml writes them).
const offsets = new Map();
for (const m of readFileSync(scenarioPath, "utf8").matchAll(/id:\s*(\d+)[^}\n]*offset:\s*\[([^\],]+),([^\]]+)\]/g))
  offsets.set(Number(m[1]), [Number(m[2]), Number(m[3])]);

// Initial poses, `{id: I, pose: [x, y, theta], ...}`, theta an expression of pi (-pi/6, 2*pi/3).
const poses = new Map();
for (const m of readFileSync(scenarioPath, "utf8").matchAll(/id:\s*(\d+),\s*pose:\s*\[([^\]]+)\]/g))
  poses.set(Number(m[1]), m[2].split(",").map((e) => Function("pi", `return (${e});`)(Math.PI)));
// The world pose of q in the odom frame whose origin stands at P: P ⊕ q.
const worldOf = (r, q) => {
  const [px, py, pt] = poses.get(r);
  return { x: px + Math.cos(pt) * q.x - Math.sin(pt) * q.y, y: py + Math.sin(pt) * q.x + Math.cos(pt) * q.y,
           yaw: pt + yawOf(q.o) };
};

const nsOf = (stamp) => BigInt(stamp.sec) * 1000000000n + BigInt(stamp.nanosec);
const ns = (t) => BigInt(Math.round(t * 1e9));
const wrap = (a) => Math.atan2(Math.sin(a), Math.cos(a));
const yawOf = (q) => 2 * Math.atan2(q.z, q.w);
const angleNear = (a, b, tol) => Math.abs(wrap(a - b)) <= tol;
const robotName = (r) => (r === 0 ? "leader" : `${prefix}${r}`);
const odomOf = (r) => `/${robotName(r)}/odom`;

const origins = byTopic.get("/cotrack/origin") ?? [];
check(origins.length >= 1, "no /cotrack/origin message");
const origin = origins.length ? nsOf(origins[0].value.stamp) : 0n;

// Odometry indexed by (robot, stamp − origin).
const odomAt = new Map();
for (const r of new Set(rows.map((x) => x.robot)))
  for (const o of byTopic.get(odomOf(r)) ?? []) odomAt.set(`${r}@${nsOf(o.value.header.stamp) - origin}`, o);

// /tf_static: world → <prefix>I/odom stands at robot I's scenario pose, where its base booted
// (a run writes it once; in a launch each node process publishes its robots').
const staticOrigins = new Map();
for (const m of byTopic.get("/tf_static") ?? [])
  for (const tr of m.value.transforms) staticOrigins.set(tr.child_frame_id, tr);
for (const r of new Set(rows.map((x) => x.robot).filter((x) => x !== 0))) {
  const tr = staticOrigins.get(`${prefix}${r}/odom`);
  if (!tr) {
    fail(`/tf_static: no transform world → ${prefix}${r}/odom`);
    continue;
  }
  const [px, py, pt] = poses.get(r);
  const q = tr.transform.rotation;
  check(tr.header.frame_id === "world" && tr.transform.translation.x === px && tr.transform.translation.y === py &&
        angleNear(yawOf(q), pt, 1e-15),
    `/tf_static: ${tr.header.frame_id} → ${tr.child_frame_id} at (${tr.transform.translation.x}, ${tr.transform.translation.y}, ${yawOf(q)}), the scenario's pose (${px}, ${py}, ${pt})`);
}

let compared = 0;
for (const row of rows) {
  const o = odomAt.get(`${row.robot}@${ns(row.t)}`);
  if (!o) {
    fail(`${odomOf(row.robot)}: no message stamped t = ${row.t}`);
    continue;
  }
  const p = o.value.pose.pose;
  const inOdom = row.robot !== 0;  // REP 105: the base's own odom frame
  const w = inOdom ? worldOf(row.robot, { x: p.position.x, y: p.position.y, o: p.orientation })
                   : { x: p.position.x, y: p.position.y, yaw: yawOf(p.orientation) };
  const near = (a, b) => (inOdom ? Math.abs(a - b) <= 1e-12 : a === b);
  check(near(w.x, row.x) && near(w.y, row.y) && p.position.z === 0,
    `${odomOf(row.robot)} at t = ${row.t}: position (${w.x}, ${w.y}) in the world, trajectory.csv (${row.x}, ${row.y})`);
  check(p.orientation.x === 0 && p.orientation.y === 0 && angleNear(w.yaw, row.theta, 1e-12) &&
        Math.abs(Math.hypot(p.orientation.z, p.orientation.w) - 1) < 1e-15,
    `${odomOf(row.robot)} at t = ${row.t}: yaw ${w.yaw}, theta ${row.theta}`);
  const frame = inOdom ? `${prefix}${row.robot}/odom` : "world";
  check(o.value.header.frame_id === frame, `${odomOf(row.robot)}: frame ${o.value.header.frame_id}, expected ${frame}`);
  check(o.value.child_frame_id === (row.robot === 0 ? "leader" : `${prefix}${row.robot}/base_link`),
    `${odomOf(row.robot)}: child frame ${o.value.child_frame_id}`);
  ++compared;
  if (launch) continue;
  // A simulated run: every number is the run's own.
  const tw = o.value.twist.twist;
  check(tw.linear.x === row.v && tw.angular.z === row.omega, `${odomOf(row.robot)} at t = ${row.t}: twist (${tw.linear.x}, ${tw.angular.z}), trajectory.csv (${row.v}, ${row.omega})`);
  check(o.logTime === ns(row.t) && o.publishTime === ns(row.t), `${odomOf(row.robot)} at t = ${row.t}: log time ${o.logTime}`);
}
check(compared === rows.length, `${compared} of ${rows.length} trajectory rows matched an odometry message`);

// The shifted pose is the world pose less the offset, or (the fleet engine, which integrates
// shifted poses) the world pose is the shifted one plus the offset: exact either way.
const shiftedOf = (w, s, p) => s === w - p || s + p === w;

if (launch) {
  // Under lockstep sim time a node's pose at t_k is its odometry stamped t_k (docs/runtime.md,
  // "--sim-time"): each broadcast of a sample that is an output time carries that odometry's
  // pose (the one trajectory.csv holds), shifted by the robot's offset.
  const rowAt = new Map(rows.map((x) => [`${x.robot}@${ns(x.t)}`, x]));
  let broadcasts = 0;
  for (const [topic, list] of byTopic) {
    if (!topic.endsWith("/cotrack/broadcast")) continue;
    for (const b of list) {
      const r = b.value.robot_id;
      const row = rowAt.get(`${r}@${ns(Number(b.value.k) * period)}`);
      if (!row) continue;
      const [px, py] = r === 0 ? [0, 0] : offsets.get(r) ?? [NaN, NaN];
      check(topic === `/${robotName(r)}/cotrack/broadcast`, `${topic}: robot_id ${r}`);
      // A robot's broadcast θ is its odometry's unwrapped yaw, as trajectory.csv's; the leader's is
      // its own θ, of which its odometry's quaternion keeps all but the last bits.
      const thetaOk = r === 0 ? Math.abs(b.value.theta - row.theta) <= 1e-12 : b.value.theta === row.theta;
      check(shiftedOf(row.x, b.value.x, px) && shiftedOf(row.y, b.value.y, py) && thetaOk,
        `${topic} k = ${b.value.k}: (${b.value.x}, ${b.value.y}, ${b.value.theta}), odometry at t_k shifted (${row.x - px}, ${row.y - py}, ${row.theta})`);
      ++broadcasts;
    }
  }
  const nodes = new Set(rows.map((x) => x.robot)).size;
  check(broadcasts >= rows.length - nodes, `${broadcasts} broadcasts at output times, for ${rows.length} trajectory rows`);
} else {
  const times = [...new Set(rows.map((x) => x.t))];
  const robots = [...new Set(rows.map((x) => x.robot))].filter((r) => r !== 0);
  const rowAt = new Map(rows.map((x) => [`${x.robot}@${ns(x.t)}`, x]));
  check(origins.length === 1 && origin === 0n && origins[0].value.clock === 1, "/cotrack/origin: one message, stamp 0, clock SIM (1)");
  for (const r of [0, ...robots]) {
    const odom = byTopic.get(odomOf(r)) ?? [];
    check(odom.length === times.length, `${odomOf(r)}: ${odom.length} messages for ${times.length} output times`);
    const bcTopic = `/${robotName(r)}/cotrack/broadcast`;
    const bcs = byTopic.get(bcTopic) ?? [];
    const samples = times.filter((t) => Math.abs(t - Math.round(t / period) * period) <= 1e-9 * period);
    check(bcs.length === samples.length, `${bcTopic}: ${bcs.length} messages for ${samples.length} sampling instants`);
    const [px, py] = r === 0 ? [0, 0] : offsets.get(r) ?? [NaN, NaN];
    for (const b of bcs) {
      const t = Number(nsOf(b.value.header.stamp)) / 1e9;
      const row = rowAt.get(`${r}@${nsOf(b.value.header.stamp)}`);
      if (!row) {
        fail(`${bcTopic}: no output time at its stamp ${t}`);
        continue;
      }
      check(b.value.robot_id === r && BigInt(b.value.k) === BigInt(Math.round(row.t / period)),
        `${bcTopic} at t = ${row.t}: robot ${b.value.robot_id}, k ${b.value.k}`);
      check(shiftedOf(row.x, b.value.x, px) && shiftedOf(row.y, b.value.y, py) && b.value.theta === row.theta,
        `${bcTopic} at t = ${row.t}: (${b.value.x}, ${b.value.y}, ${b.value.theta}), shifted trajectory (${row.x - px}, ${row.y - py}, ${row.theta})`);
    }
    if (r === 0) continue;
    const cmdTopic = `/${robotName(r)}/cmd_vel`;
    const cmds = byTopic.get(cmdTopic) ?? [];
    check(cmds.length === times.length, `${cmdTopic}: ${cmds.length} messages for ${times.length} output times`);
    for (const c of cmds) {
      const row = rowAt.get(`${r}@${c.logTime}`);
      const tw = c.value.twist ?? c.value;  // TwistStamped or Twist
      check(row !== undefined && tw.linear.x === row.v && tw.angular.z === row.omega && tw.linear.y === 0 && tw.angular.x === 0,
        `${cmdTopic} at log time ${c.logTime}: (${tw.linear.x}, ${tw.angular.z}), trajectory.csv (${row?.v}, ${row?.omega})`);
    }
  }
}

const topics = [...byTopic.keys()].sort();
if (failures.length) {
  console.error(`check_mcap: ${mcapPath}: ${failures.length} failure(s):\n  ` + failures.join("\n  "));
  process.exit(1);
}
console.log(`check_mcap: ${mcapPath}: ${messages.length} messages on ${topics.length} topics read back and decoded; ` +
  `${compared} trajectory rows matched; CRCs (data, chunks, summary) hold`);
