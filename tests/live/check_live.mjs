// An independent client of cotrack's Foxglove WebSocket server (docs/viewer.md, "Live"):
// @foxglove/ws-protocol's FoxgloveClient over the `ws` package, with @foxglove/rosmsg and
// @foxglove/rosmsg2-serialization decoding each channel's messages with the schema the server
// advertises — nothing of cotrack's own code.
//
//   node check_live.mjs --cli COTRACK --source SRC --work DIR --domain D
//     `cotrack view --live` first, this client subscribed to every channel it advertises, then a
//     lockstep sim-time `cotrack launch` of the paper scenario (2 s, robot 2's node killed at
//     t = 1 s so that the monitor's `stale` alarm fires) on the same loopback domain. Checks:
//     every channel is cdr/ros2msg or json/jsonschema and every DDS one had messages; every
//     message decodes with its advertised schema; every row of the launch's trajectory.csv is
//     an odometry message stamped origin + t with that pose; /cotrack/errors equals the launch's
//     errors.csv at the same t_k; /cotrack/events holds robot 2's stale alarm.
//   node check_live.mjs --launch-view --cli COTRACK --source SRC --work DIR --domain D
//     `cotrack launch --view 0` (a sim-time launch paced at real time, 3 s) serving the fleet
//     itself: the client connects once the launch prints its address, subscribes to every
//     channel; every message decodes, every robot's odometry and the errors arrive.
//   node check_live.mjs --bench --cli COTRACK --source SRC --work DIR --domain D [--scenario F] [--duration S]
//     a real-time launch of scenarios/chain20.yaml: the latency from each broadcast's stamp (set
//     by its node when it sends it) to this client's receipt, and from the server's take of the
//     sample (messageData's receive time) to the receipt; the server's CPU (utime + stime of
//     `cotrack view --live` from /proc/PID/stat) over the launch.
import { spawn } from "node:child_process";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import WebSocket from "ws";
import wsProtocol from "@foxglove/ws-protocol"; // CommonJS: its named exports through the default
const { FoxgloveClient } = wsProtocol;
import { parse as parseMessageDefinition } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

const args = process.argv.slice(2);
const opt = (name, dflt) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : dflt;
};
const bench = args.includes("--bench");
const launchView = args.includes("--launch-view");
const cli = opt("--cli");
const src = opt("--source");
const work = opt("--work");
const domain = opt("--domain");
const scenario = opt("--scenario", join(src, bench ? "scenarios/chain20.yaml" : "scenarios/paper.yaml"));
const duration = opt("--duration", bench ? "20" : "2");

let failures = 0;
const fail = (m) => {
  if (failures++ < 20) console.error(`FAIL: ${m}`);
};
const check = (ok, m) => ok || fail(m);
const nowNs = () => (performance.timeOrigin + performance.now()) * 1e6; // system clock, ns (sub-µs)

/** Resolves with the first line of `child`'s stdout matching `re`, within `ms`. */
function lineMatching(child, re, ms, what) {
  return new Promise((resolve, reject) => {
    let text = "";
    const timer = setTimeout(() => reject(new Error(`${what}: nothing matching ${re} after ${ms} ms:\n${text}`)), ms);
    child.stdout.on("data", (d) => {
      text += d;
      const m = text.match(re);
      if (m) clearTimeout(timer), resolve(m);
    });
    child.on("exit", (code) => reject(new Error(`${what} exited (${code}) early:\n${text}`)));
  });
}
function exited(child, ms, what) {
  return new Promise((resolve, reject) => {
    if (child.exitCode !== null) return resolve(child.exitCode);
    const timer = setTimeout(() => reject(new Error(`${what} still running after ${ms} ms`)), ms);
    child.on("exit", (code, signal) => (clearTimeout(timer), resolve(code ?? signal)));
  });
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// ---- the server: cotrack view --live, or the launch itself ----------------------------------
const launchViewOut = join(work, "launch-view");
let launch = null, launchLog = "";
if (launchView) {
  launch = spawn(cli, ["launch", scenario, "--sim-time", "--duration", "3", "--domain", domain, "--view", "0",
                       "--out", launchViewOut], { stdio: ["ignore", "pipe", "pipe"] });
  launch.stdout.on("data", (d) => (launchLog += d));
  launch.stderr.on("data", (d) => (launchLog += d));
}
const view = launchView ? launch : spawn(cli, ["view", "--live", "--domain", domain, "--port", "0", "--http-port", "0", "--scenario", scenario],
  { stdio: ["ignore", "pipe", "inherit"] });
let viewOut = "";
view.stdout.on("data", (d) => (viewOut += d));
const [, wsUrl] = await lineMatching(view, /Foxglove WebSocket(?::| \(foxglove\.websocket\.v1\) at) (ws:\/\/[^ )\n]+)/,
  30000, launchView ? "cotrack launch --view" : "cotrack view --live");

// ---- the client ---------------------------------------------------------------------------
const client = new FoxgloveClient({ ws: new WebSocket(wsUrl, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const channels = new Map(); // channel id → channel
const byTopic = new Map(); // topic → [{value, receiveNs, arrivedNs}]
const subs = new Map(); // subscription id → channel
const decoders = new Map(); // channel id → (bytes) => value
let serverInfo = null;
const advertised = new Promise((resolve) => {
  client.on("serverInfo", (info) => (serverInfo = info));
  client.on("advertise", (list) => {
    for (const c of list) {
      channels.set(c.id, c);
      if (c.encoding === "cdr") {
        check(c.schemaEncoding === "ros2msg", `${c.topic}: schemaEncoding ${c.schemaEncoding}`);
        check(/^[a-z_0-9]+\/msg\/[A-Za-z0-9]+$/.test(c.schemaName), `${c.topic}: schemaName ${c.schemaName}`);
        const reader = new MessageReader(parseMessageDefinition(c.schema, { ros2: true }));
        decoders.set(c.id, (bytes) => reader.readMessage(bytes));
      } else {
        check(c.encoding === "json" && c.schemaEncoding === "jsonschema", `${c.topic}: ${c.encoding}/${c.schemaEncoding}`);
        JSON.parse(c.schema); // a JSON schema is JSON
        decoders.set(c.id, (bytes) => JSON.parse(new TextDecoder().decode(bytes)));
      }
      byTopic.set(c.topic, []);
      subs.set(client.subscribe(c.id), c);
    }
    resolve();
  });
});
let undecodable = 0;
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const arrivedNs = nowNs();
  const c = subs.get(subscriptionId);
  if (!c) return fail(`a message for unknown subscription ${subscriptionId}`);
  const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  try {
    byTopic.get(c.topic).push({ value: decoders.get(c.id)(bytes), receiveNs: Number(timestamp), arrivedNs });
  } catch (e) {
    if (undecodable++ < 5) fail(`${c.topic}: does not decode with its schema: ${e.message}`);
  }
});
await Promise.race([advertised, sleep(10000).then(() => { throw new Error("no advertise within 10 s"); })]);
check(serverInfo && serverInfo.name === (launchView ? "cotrack launch" : "cotrack view"), `serverInfo: ${JSON.stringify(serverInfo)}`);
await sleep(300); // the subscriptions reach the server (loopback: well under a millisecond)

if (launchView) {
  const code = await exited(launch, 120000, "cotrack launch --view");
  if (code !== 0) console.error(launchLog);
  check(code === 0, `cotrack launch --view exited with ${code}`);
  const dropped = launchLog.match(/--view: \d+ samples forwarded, (\d+) frames sent, (\d+) dropped/);
  check(dropped && Number(dropped[1]) > 0 && dropped[2] === "0", `frames sent and dropped: ${launchLog}`);
  const fleet = byTopic.get("/cotrack/fleet")?.[0]?.value;
  check(fleet && fleet.scenario && fleet.scenario.robots.length === 4, "/cotrack/fleet: the paper scenario");
  for (const [topic, robot] of Object.entries(fleet?.odometry ?? {}))
    check(byTopic.get(topic).length > 25, `robot ${robot}: ${byTopic.get(topic).length} odometry messages on ${topic}`);
  check(byTopic.get("/cotrack/errors").length > 25, `${byTopic.get("/cotrack/errors").length} /cotrack/errors messages`);
  if (failures) process.exit(1);
  console.log(`ok: cotrack launch --view served ${channels.size} channels, ` +
    [...byTopic].map(([t, m]) => `${t} ${m.length}`).join(", "));
  process.exit(0);
}

// ---- the fleet ----------------------------------------------------------------------------
const out = join(work, bench ? "bench-launch" : "launch");
const launchArgs = bench
  ? ["launch", scenario, "--duration", duration, "--domain", domain, "--out", out]
  : ["launch", scenario, "--sim-time", "--real-time-factor", "0", "--duration", duration, "--domain", domain,
     "--kill-node", "2@1", "--out", out];
const cpuOf = (pid) => {
  const f = readFileSync(`/proc/${pid}/stat`, "utf8");
  const fields = f.slice(f.lastIndexOf(")") + 2).split(" "); // after the command name
  return Number(fields[11]) + Number(fields[12]); // utime + stime, clock ticks
};
const cpu0 = cpuOf(view.pid), wall0 = performance.now();
launch = spawn(cli, launchArgs, { stdio: ["ignore", "pipe", "pipe"] });
launch.stdout.on("data", (d) => (launchLog += d));
launch.stderr.on("data", (d) => (launchLog += d));
const code = await exited(launch, 300000, "cotrack launch");
const cpu1 = cpuOf(view.pid), wall1 = performance.now();
if (code !== 0) {
  console.error(launchLog);
  throw new Error(`cotrack launch exited with ${code}`);
}
await sleep(500); // the last samples on their way
client.close();
view.kill("SIGTERM");
const viewCode = await exited(view, 10000, "cotrack view --live");
check(viewCode === 0, `cotrack view --live exited with ${viewCode}:\n${viewOut}`);
const dropped = viewOut.match(/(\d+) dropped/);
check(dropped && dropped[1] === "0", `frames dropped: ${viewOut}`);

const nsOf = (s) => BigInt(s.sec) * 1000000000n + BigInt(s.nanosec);
const fleet = byTopic.get("/cotrack/fleet")?.[0]?.value;
if (!fleet) throw new Error("no /cotrack/fleet message");
const odomTopics = Object.entries(fleet.odometry); // [topic, robot]

if (bench) {
  // Latency of every broadcast: stamped by its node when sent (system clock), received here.
  const lat = [], server = [];
  for (const [topic, msgs] of byTopic)
    if (channels.get([...channels.keys()].find((id) => channels.get(id).topic === topic)).schemaName === "cotrack_msgs/msg/Broadcast")
      for (const m of msgs) {
        lat.push((m.arrivedNs - Number(nsOf(m.value.header.stamp))) / 1e6);
        server.push((m.arrivedNs - m.receiveNs) / 1e6);
      }
  const q = (a, p) => {
    const s = [...a].sort((x, y) => x - y);
    return s[Math.min(s.length - 1, Math.floor(p * s.length))];
  };
  const ticks = 100; // USER_HZ
  const cpu = ((cpu1 - cpu0) / ticks) / ((wall1 - wall0) / 1000);
  const r = {
    broadcasts: lat.length, p50_ms: q(lat, 0.5), p99_ms: q(lat, 0.99), max_ms: Math.max(...lat),
    take_to_client_p99_ms: q(server, 0.99), server_cpu_percent_of_a_core: 100 * cpu, wall_s: (wall1 - wall0) / 1000,
    frames_dropped: dropped ? Number(dropped[1]) : null,
  };
  console.log(JSON.stringify(r));
  process.exit(0);
}

// ---- what came, against the launch's outputs ----------------------------------------------
for (const c of channels.values())
  if (c.topic !== "/cotrack/events") check(byTopic.get(c.topic).length > 0, `${c.topic}: no message`);
const origins = byTopic.get("/cotrack/origin");
check(origins.length === 1 && origins[0].value.clock === 1, `/cotrack/origin: ${origins.length} messages`);
const origin = origins.length ? nsOf(origins[0].value.stamp) : 0n;
const csv = (name) => readFileSync(join(out, name), "utf8").trim().split("\n");
const rows = csv("trajectory.csv").slice(1).map((l) => {
  const [t, robot, x, y, theta] = l.split(",").map(Number);
  return { t, robot, x, y, theta };
});
const wrap = (a) => Math.atan2(Math.sin(a), Math.cos(a));
// world → <odom frame> of each robot, from every node's /tf_static.
const worldOf = new Map();
for (const m of byTopic.get("/tf_static") ?? [])
  for (const t of m.value.transforms)
    if (t.header.frame_id === "world")
      worldOf.set(t.child_frame_id, { x: t.transform.translation.x, y: t.transform.translation.y,
                                      yaw: 2 * Math.atan2(t.transform.rotation.z, t.transform.rotation.w) });
const odomAt = new Map();
for (const [topic, robot] of odomTopics)
  for (const m of byTopic.get(topic) ?? []) odomAt.set(`${robot}@${nsOf(m.value.header.stamp) - origin}`, m.value);
let matched = 0;
for (const row of rows) {
  const o = odomAt.get(`${row.robot}@${BigInt(Math.round(row.t * 1e9))}`);
  if (!o) {
    fail(`robot ${row.robot}: no odometry stamped t = ${row.t}`);
    continue;
  }
  // REP 105: the odometry is in the robot's own odom frame; /tf_static's world → odom (from
  // its node) places it. trajectory.csv holds the same composition done in C++: equal to
  // 1e-9 m (two libms' cos and sin may differ in the last place).
  const p = o.pose.pose;
  const f = worldOf.get(o.header.frame_id);
  if (o.header.frame_id !== "world" && !f) {
    fail(`robot ${row.robot}: no world → ${o.header.frame_id} on /tf_static`);
    continue;
  }
  const q = { x: p.position.x, y: p.position.y, yaw: 2 * Math.atan2(p.orientation.z, p.orientation.w) };
  const w = f ? { x: f.x + Math.cos(f.yaw) * q.x - Math.sin(f.yaw) * q.y, y: f.y + Math.sin(f.yaw) * q.x + Math.cos(f.yaw) * q.y,
                  yaw: f.yaw + q.yaw } : q;
  check(Math.abs(w.x - row.x) <= 1e-9 && Math.abs(w.y - row.y) <= 1e-9 && Math.abs(wrap(w.yaw - row.theta)) <= 1e-9,
    `robot ${row.robot} at t = ${row.t}: (${w.x}, ${w.y}, ${w.yaw}), trajectory.csv (${row.x}, ${row.y}, ${row.theta})`);
  ++matched;
}
check(matched === rows.length && rows.length > 0, `${matched} of ${rows.length} trajectory rows matched an odometry message`);

// errors.csv: t,robot,ex,ey,etheta,… — the monitor computes the same errors from the same odometry.
const header = csv("errors.csv")[0].split(",");
const col = (n) => header.indexOf(n);
const errAt = new Map();
for (const l of csv("errors.csv").slice(1)) {
  const v = l.split(",").map(Number);
  errAt.set(`${v[col("robot")]}@${v[col("t")]}`, { ex: v[col("ex")], ey: v[col("ey")], etheta: v[col("etheta")] });
}
let compared = 0;
for (const { value: s } of byTopic.get("/cotrack/errors")) {
  for (const e of s.errors) {
    const ref = errAt.get(`${e.robot}@${Number(s.t.toFixed(9))}`) ?? errAt.get(`${e.robot}@${s.t}`);
    if (!ref) continue; // an instant after the launch's last output time
    // The same messages, the same code (io/run_report.hpp's errors_at): equal to the last bit,
    // but errors.csv prints 17 significant digits, so compare at 1e-15 relative.
    const near = (a, b) => Math.abs(a - b) <= 1e-15 * Math.max(1, Math.abs(b));
    check(near(e.ex, ref.ex) && near(e.ey, ref.ey) && near(e.etheta, ref.etheta),
      `/cotrack/errors at t = ${s.t}, robot ${e.robot}: (${e.ex}, ${e.ey}, ${e.etheta}), errors.csv (${ref.ex}, ${ref.ey}, ${ref.etheta})`);
    ++compared;
  }
}
const nErrRows = errAt.size;
check(compared >= nErrRows - 4 * 4 && compared > 0, `${compared} formation errors compared of errors.csv's ${nErrRows}`);
const events = byTopic.get("/cotrack/events").map((m) => m.value);
check(events.some((e) => e.rule === "stale" && e.robot === 2 && e.t_s > 1 && e.t_s < 2),
  `no stale alarm of robot 2 after its node was killed at t = 1 s: ${JSON.stringify(events)}`);
const counts = [...byTopic].map(([t, m]) => `${t} ${m.length}`).join(", ");
if (failures) {
  console.error(`${failures} failure(s); messages: ${counts}`);
  process.exit(1);
}
console.log(`ok: ${channels.size} channels decoded with their advertised schemas (${counts}); ` +
  `${matched} trajectory rows matched; ${compared} formation errors equal errors.csv; ${events.length} alarm(s)`);
