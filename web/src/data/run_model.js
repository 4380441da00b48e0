// One run as the page draws it, whatever its source: the offline loader (run_loader.js)
// fills it from a run folder's CSVs, and a live source can append samples to it as they
// arrive (appendSample), so the drawing (../draw) never knows where the numbers came from.
//
// Robots are held in slots 0..n-1 in the order of `robotIds` (the leader, id 0, first when
// present). Sample k's pose of slot s is poses[(k*n + s)*3 + {0,1,2}] = x, y, θ (world
// frame, metres, radians unwrapped: docs/outputs.md). Errors are per follower slot:
// errorNorm[k*n + s] = ‖(ex, ey, eθ)‖ (NaN for the leader), and E(t_k) = maxError[k].

function grow(array, needed) {
  if (needed <= array.length) return array;
  const next = new Float64Array(Math.max(needed, array.length * 2, 64));
  next.set(array);
  return next;
}

export class RunModel {
  /** @param {{id: string, label: string, kind: string, colour: string, meta?: object}} info */
  constructor(info) {
    this.id = info.id;
    this.label = info.label;
    this.kind = info.kind;
    this.colour = info.colour;
    this.meta = info.meta ?? {};
    this.robotIds = new Int32Array(0);
    this.slotOf = new Map();
    this.offsets = new Float64Array(0); // p_i0 per slot (Remark 1); zero for the leader
    this.edges = new Int32Array(0); // pairs [from slot, to slot] of the graph
    this.leaderSlot = -1;
    this.count = 0; // samples held
    this._times = new Float64Array(0);
    this._poses = new Float64Array(0);
    this._errorNorm = new Float64Array(0);
    this._maxError = new Float64Array(0);
    this.listeners = new Set();
    this.curves = null; // compare: [{label, t: Float64Array, e: Float64Array}]
    this.table = null; // sweep: the parsed CSV
  }

  get n() {
    return this.robotIds.length;
  }
  get times() {
    return this._times.subarray(0, this.count);
  }
  get poses() {
    return this._poses.subarray(0, this.count * this.n * 3);
  }
  get errorNorm() {
    return this._errorNorm.subarray(0, this.count * this.n);
  }
  get maxError() {
    return this._maxError.subarray(0, this.count);
  }
  get hasFormation() {
    return this.n > 0 && this.count > 0;
  }

  /** Fixes the robots (ids, leader 0 first when present); offsets and edges by robot id. */
  setRobots(ids, offsetsById = new Map(), edgesById = []) {
    this.robotIds = Int32Array.from(ids);
    this.slotOf = new Map();
    this.robotIds.forEach((id, s) => this.slotOf.set(id, s));
    this.leaderSlot = this.slotOf.has(0) ? this.slotOf.get(0) : -1;
    this.offsets = new Float64Array(this.n * 2);
    for (const [id, p] of offsetsById) {
      const s = this.slotOf.get(id);
      if (s !== undefined) {
        this.offsets[2 * s] = p[0];
        this.offsets[2 * s + 1] = p[1];
      }
    }
    const pairs = [];
    for (const [from, to] of edgesById) {
      const a = this.slotOf.get(from);
      const b = this.slotOf.get(to);
      if (a !== undefined && b !== undefined) pairs.push(a, b);
    }
    this.edges = Int32Array.from(pairs);
  }

  /**
   * Appends sample (t, poses of every slot: x, y, θ, …). `errorNorms` (one per slot, NaN for
   * the leader) are computed from the poses and offsets when not given and the leader is held.
   */
  appendSample(t, poses, errorNorms = null) {
    const n = this.n;
    const k = this.count;
    this._times = grow(this._times, k + 1);
    this._poses = grow(this._poses, (k + 1) * n * 3);
    this._errorNorm = grow(this._errorNorm, (k + 1) * n);
    this._maxError = grow(this._maxError, k + 1);
    this._times[k] = t;
    this._poses.set(poses.subarray ? poses.subarray(0, n * 3) : poses, k * n * 3);
    if (errorNorms) this._errorNorm.set(errorNorms, k * n);
    else this.#errorsFromPoses(k);
    let max = NaN;
    for (let s = 0; s < n; s++) {
      const e = this._errorNorm[k * n + s];
      if (e === e && !(e <= max)) max = e; // NaN (the leader) left out
    }
    this._maxError[k] = max;
    this.count = k + 1;
    for (const f of this.listeners) f(this, k);
  }

  /** (ex, ey, eθ) = (x_i − x_0 − p^x, y_i − y_0 − p^y, θ_i − θ_0) of docs/outputs.md. */
  #errorsFromPoses(k) {
    const n = this.n;
    const base = k * n * 3;
    const P = this._poses;
    const l = this.leaderSlot;
    for (let s = 0; s < n; s++) {
      if (l < 0 || s === l) {
        this._errorNorm[k * n + s] = NaN;
        continue;
      }
      const ex = P[base + 3 * s] - P[base + 3 * l] - this.offsets[2 * s];
      const ey = P[base + 3 * s + 1] - P[base + 3 * l + 1] - this.offsets[2 * s + 1];
      const et = P[base + 3 * s + 2] - P[base + 3 * l + 2];
      this._errorNorm[k * n + s] = Math.hypot(ex, ey, et);
    }
  }

  /** Replaces the error norms (from errors.csv) and E(t) after the samples are in. */
  setErrors(norms) {
    this._errorNorm = grow(new Float64Array(0), norms.length);
    this._errorNorm.set(norms);
    for (let k = 0; k < this.count; k++) {
      let max = NaN;
      for (let s = 0; s < this.n; s++) {
        const e = norms[k * this.n + s];
        if (e === e && !(e <= max)) max = e;
      }
      this._maxError[k] = max;
    }
  }

  /** The last sample at or before t (a hair of rounding allowed), -1 before the first. */
  sampleAt(t) {
    const times = this._times;
    let lo = 0;
    let hi = this.count - 1;
    if (hi < 0) return -1;
    const tt = t + 1e-9 * Math.max(1, Math.abs(t));
    if (tt < times[0]) return -1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (times[mid] <= tt) lo = mid;
      else hi = mid - 1;
    }
    return lo;
  }

  /** The world bounding box of every pose held: [xmin, ymin, xmax, ymax]. */
  bounds() {
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    const P = this._poses;
    const len = this.count * this.n * 3;
    for (let i = 0; i < len; i += 3) {
      const x = P[i], y = P[i + 1];
      if (x < x0) x0 = x;
      if (x > x1) x1 = x;
      if (y < y0) y0 = y;
      if (y > y1) y1 = y;
    }
    return [x0, y0, x1, y1];
  }

  onAppend(f) {
    this.listeners.add(f);
    return () => this.listeners.delete(f);
  }
}
