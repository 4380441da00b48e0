// The live source: a client of the Foxglove WebSocket protocol (foxglove.websocket.v1, as
// `cotrack view --live` and `cotrack launch --view` serve it: runtime/live_bridge.hpp) that
// fills one RunModel as the fleet runs, so the drawing is the offline one (docs/viewer.md,
// "Live").
//
// It subscribes to /cotrack/fleet (latched: the scenario as the page draws it and which
// odometry topic is which robot), /cotrack/origin (cdr: t = 0), every nav_msgs/msg/Odometry
// channel (cdr), /cotrack/errors (json: the monitor's formation errors at each t_k) and
// /cotrack/events (json: its alarms). Each /cotrack/errors sample becomes a sample of the
// model at t_k: every robot's pose is its newest odometry stamped at or before t_k (a sample
// as heard, never an interpolation), its error the monitor's.

import { RunModel } from './run_model.js';

const SUBPROTOCOL = 'foxglove.websocket.v1';
const HISTORY = 512; // odometry samples kept per robot for the sample-and-hold
const MAX_EVENTS = 200; // alarms kept for the summary

/** A reader of CDR (XCDR1) after the 4-byte encapsulation header; alignment from its end. */
class Cdr {
  constructor(bytes) {
    this.view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    if (bytes.byteLength < 4) throw new Error('CDR: shorter than its encapsulation header');
    this.little = (bytes[1] & 1) === 1; // 00 01: CDR little-endian, 00 00: big-endian
    this.pos = 4;
  }
  align(n) {
    const rel = this.pos - 4;
    this.pos += (n - (rel % n)) % n;
  }
  int32() { this.align(4); const v = this.view.getInt32(this.pos, this.little); this.pos += 4; return v; }
  uint32() { this.align(4); const v = this.view.getUint32(this.pos, this.little); this.pos += 4; return v; }
  uint8() { const v = this.view.getUint8(this.pos); this.pos += 1; return v; }
  float64() { this.align(8); const v = this.view.getFloat64(this.pos, this.little); this.pos += 8; return v; }
  string() {
    const n = this.uint32(); // length with its NUL
    const s = new TextDecoder().decode(new Uint8Array(this.view.buffer, this.view.byteOffset + this.pos, Math.max(0, n - 1)));
    this.pos += n;
    return s;
  }
  time() {
    const sec = this.int32();
    const nanosec = this.uint32();
    return sec * 1e9 + nanosec; // ns as a double: exact to well under a microsecond for 2^53 ns (104 days)
  }
}

/** nav_msgs/msg/Odometry's stamp (ns) and planar pose (yaw from the quaternion). */
export function decodeOdometry(bytes) {
  const r = new Cdr(bytes);
  const stamp = r.time();
  const frame = r.string(); // header.frame_id
  r.string(); // child_frame_id
  const x = r.float64(), y = r.float64();
  r.float64(); // z
  const qx = r.float64(), qy = r.float64(), qz = r.float64(), qw = r.float64();
  const yaw = Math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz));
  return { stamp, frame, x, y, yaw };
}

/** tf2_msgs/msg/TFMessage's planar transforms: [{parent, child, x, y, yaw}]. */
export function decodeTransforms(bytes) {
  const r = new Cdr(bytes);
  const n = r.uint32();
  const out = [];
  for (let i = 0; i < n; i++) {
    r.time();
    const parent = r.string();
    const child = r.string();
    const x = r.float64(), y = r.float64();
    r.float64(); // z
    const qx = r.float64(), qy = r.float64(), qz = r.float64(), qw = r.float64();
    out.push({ parent, child, x, y, yaw: Math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz)) });
  }
  return out;
}

/** cotrack_msgs/msg/Origin: t = 0 (ns) and its clock (0 system, 1 sim). */
export function decodeOrigin(bytes) {
  const r = new Cdr(bytes);
  const stamp = r.time();
  return { stamp, clock: r.uint8() };
}

function wrap(a) {
  return a - 2 * Math.PI * Math.round(a / (2 * Math.PI));
}

export class LiveSource {
  /**
   * @param {string} url ws://HOST:PORT of the server
   * @param {{colour: string, onModel?: (m: RunModel) => void, onSample?: () => void, onStatus?: (s: string) => void}} opts
   */
  constructor(url, opts) {
    this.url = url;
    this.opts = opts;
    this.model = null;
    this.channels = new Map(); // id → channel
    this.subscriptions = new Map(); // subscription id → channel
    this.robotOfTopic = new Map();
    this.origin = null;
    this.history = new Map(); // robot id → [{t, x, y, th}] (θ unwrapped), oldest first
    // REP 105: world → <odom frame> of each robot, from its node's /tf_static: a base's odometry
    // is in its own odom frame, placed in the world by this transform.
    this.worldOf = new Map();
    this.events = [];
    this.lastErrors = null;
    this.counts = { messages: 0, odometry: new Map(), errors: 0, events: 0, undecodable: 0 };
    this.connected = false;
    this.serverName = null;
    this.pendingErrors = []; // errors that came before the fleet's description
  }

  connect() {
    const ws = new WebSocket(this.url, [SUBPROTOCOL]);
    ws.binaryType = 'arraybuffer';
    this.ws = ws;
    ws.onopen = () => {
      this.connected = true;
      this.#status(`connected to ${this.url}`);
    };
    ws.onclose = () => {
      this.connected = false;
      this.#status(`disconnected from ${this.url}`);
    };
    ws.onerror = () => this.#status(`cannot connect to ${this.url}`);
    ws.onmessage = (e) => (typeof e.data === 'string' ? this.#text(JSON.parse(e.data)) : this.#binary(e.data));
  }

  #status(s) {
    this.opts.onStatus?.(s);
  }

  #text(msg) {
    if (msg.op === 'serverInfo') this.serverName = msg.name;
    else if (msg.op === 'advertise') {
      const subs = [];
      for (const c of msg.channels) {
        this.channels.set(c.id, c);
        const wanted = ['/cotrack/fleet', '/cotrack/origin', '/cotrack/errors', '/cotrack/events'].includes(c.topic) ||
          c.schemaName === 'nav_msgs/msg/Odometry' || c.topic === '/tf_static';
        if (!wanted) continue;
        const id = this.subscriptions.size + 1;
        this.subscriptions.set(id, c);
        subs.push({ id, channelId: c.id });
      }
      this.ws.send(JSON.stringify({ op: 'subscribe', subscriptions: subs }));
    }
  }

  #binary(buffer) {
    const view = new DataView(buffer);
    if (view.byteLength < 13 || view.getUint8(0) !== 0x01) return; // only messageData is subscribed
    const channel = this.subscriptions.get(view.getUint32(1, true));
    if (!channel) return;
    const payload = new Uint8Array(buffer, 13);
    this.counts.messages++;
    try {
      if (channel.encoding === 'json') this.#json(channel.topic, JSON.parse(new TextDecoder().decode(payload)));
      else if (channel.topic === '/cotrack/origin') this.origin = decodeOrigin(payload);
      else if (channel.topic === '/tf_static') {
        for (const t of decodeTransforms(payload)) if (t.parent === 'world') this.worldOf.set(t.child, t);
      } else if (channel.schemaName === 'nav_msgs/msg/Odometry') this.#odometry(channel.topic, decodeOdometry(payload));
    } catch (err) {
      this.counts.undecodable++;
      console.warn(`live: ${channel.topic}: ${err.message}`);
    }
  }

  #json(topic, m) {
    if (topic === '/cotrack/fleet') this.#fleet(m);
    else if (topic === '/cotrack/errors') {
      this.counts.errors++;
      this.lastErrors = m;
      if (!this.model) this.pendingErrors.push(m);
      else this.#sample(m);
    } else if (topic === '/cotrack/events') {
      this.counts.events++;
      this.events.push(m);
      if (this.events.length > MAX_EVENTS) this.events.shift();
    }
  }

  #fleet(m) {
    for (const [topic, robot] of Object.entries(m.odometry ?? {})) this.robotOfTopic.set(topic, robot);
    const sc = m.scenario;
    const ids = [0, ...(sc ? sc.robots.map((r) => r.id) : [...this.robotOfTopic.values()].filter((r) => r !== 0))];
    const model = new RunModel({ id: 'live', label: sc ? `${sc.name} (live)` : 'live', kind: 'live',
      colour: this.opts.colour, meta: { scenario: sc ?? null, summary: null, notes: [] } });
    const offsets = new Map();
    const edges = [];
    if (sc) {
      for (const r of sc.robots) offsets.set(r.id, r.offset);
      for (const [from, to] of sc.edges) edges.push([from, to]);
    }
    model.setRobots(ids, offsets, edges);
    this.model = model;
    this.opts.onModel?.(model);
    for (const e of this.pendingErrors.splice(0)) this.#sample(e);
  }

  #odometry(topic, o) {
    const robot = this.robotOfTopic.get(topic);
    if (robot === undefined || !this.origin) return;
    if (o.frame !== 'world') {
      const f = this.worldOf.get(o.frame);
      if (!f) return; // its odom frame is not placed yet (its node's /tf_static comes at t_0)
      o = { stamp: o.stamp, x: f.x + Math.cos(f.yaw) * o.x - Math.sin(f.yaw) * o.y,
            y: f.y + Math.sin(f.yaw) * o.x + Math.cos(f.yaw) * o.y, yaw: f.yaw + o.yaw };
    }
    const t = (o.stamp - this.origin.stamp) / 1e9;
    let h = this.history.get(robot);
    if (!h) this.history.set(robot, (h = []));
    const last = h[h.length - 1];
    if (last && t < last.t) return; // out of order: the drawing keeps time order
    const th = last ? last.th + wrap(o.yaw - last.th) : o.yaw;
    h.push({ t, x: o.x, y: o.y, th });
    if (h.length > HISTORY) h.shift();
    this.counts.odometry.set(robot, (this.counts.odometry.get(robot) ?? 0) + 1);
  }

  /** The newest odometry of `robot` stamped at or before t. */
  #heldAt(robot, t) {
    const h = this.history.get(robot);
    if (!h) return null;
    for (let i = h.length - 1; i >= 0; i--) if (h[i].t <= t + 1e-9) return h[i];
    return null;
  }

  #sample(m) {
    const model = this.model;
    if (model.count > 0 && m.t <= model.times[model.count - 1]) return;
    const n = model.n;
    const poses = new Float64Array(n * 3);
    for (let s = 0; s < n; s++) {
      const p = this.#heldAt(model.robotIds[s], m.t);
      if (!p) return; // a robot not heard by t_k yet: no sample
      poses.set([p.x, p.y, p.th], 3 * s);
    }
    const norms = new Float64Array(n).fill(NaN);
    for (const e of m.errors) {
      const s = model.slotOf.get(e.robot);
      if (s !== undefined) norms[s] = e.norm;
    }
    model.appendSample(m.t, poses, norms);
    this.opts.onSample?.();
  }

  /** What it heard, for the tests and the status line. */
  stats() {
    return { connected: this.connected, server: this.serverName, channels: this.channels.size,
      subscriptions: this.subscriptions.size, messages: this.counts.messages,
      odometry: Object.fromEntries(this.counts.odometry), errors: this.counts.errors, events: this.counts.events,
      undecodable: this.counts.undecodable, origin: this.origin, lastErrors: this.lastErrors,
      samples: this.model ? this.model.count : 0, recentEvents: this.events.slice(-20) };
  }
}
