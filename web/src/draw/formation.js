// The formation from above on a 2D canvas: for each run at the time cursor, the leader's
// path, the followers' trails, the graph's edges between the robots' current positions, the
// formation polygon (the leader's position plus each offset p_i0, where the robots converge),
// and the bodies with their headings. Everything of a run is stroked or filled as one path
// per layer, so 10^4 bodies cost one fill. World frame: x right, y up, metres.
//
// It keeps what it drew last (drawn()): per run the sample shown and each robot's world pose
// and pixel position, for tests and for anyone checking the picture against the CSVs.

const MANY = 200; // above this many robots: no trails, no edges' arrowheads, no labels

export class FormationView {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.view = null; // {cx, cy, scale}: world centre and pixels per metre
    this.trailSeconds = 5;
    this.show = { trails: true, edges: true, polygon: true, leaderPath: true };
    this.last = { t: NaN, runs: [] };
    this.leaderPaths = new Map();
    this.#interaction();
  }

  /** Frames the world box of every run (with a margin). */
  fit(runs) {
    let b = [Infinity, Infinity, -Infinity, -Infinity];
    for (const r of runs) {
      if (!r.hasFormation) continue;
      const q = r.bounds();
      b = [Math.min(b[0], q[0]), Math.min(b[1], q[1]), Math.max(b[2], q[2]), Math.max(b[3], q[3])];
    }
    if (!Number.isFinite(b[0])) b = [-1, -1, 1, 1];
    const { width, height } = this.#size();
    const w = Math.max(b[2] - b[0], 1e-3), h = Math.max(b[3] - b[1], 1e-3);
    this.view = { cx: (b[0] + b[2]) / 2, cy: (b[1] + b[3]) / 2, scale: 0.92 * Math.min(width / w, height / h) };
  }

  #size() {
    const dpr = window.devicePixelRatio || 1;
    const rect = this.canvas.getBoundingClientRect();
    const width = Math.max(1, Math.round(rect.width)), height = Math.max(1, Math.round(rect.height));
    if (this.canvas.width !== Math.round(width * dpr) || this.canvas.height !== Math.round(height * dpr)) {
      this.canvas.width = Math.round(width * dpr);
      this.canvas.height = Math.round(height * dpr);
    }
    return { width, height, dpr };
  }

  /** World → CSS pixel. */
  toScreen(x, y) {
    const { width, height } = this.#size();
    const v = this.view;
    return [width / 2 + (x - v.cx) * v.scale, height / 2 - (y - v.cy) * v.scale];
  }

  #interaction() {
    let drag = null;
    this.canvas.addEventListener('pointerdown', (e) => {
      drag = { x: e.clientX, y: e.clientY };
      this.canvas.setPointerCapture(e.pointerId);
    });
    this.canvas.addEventListener('pointermove', (e) => {
      if (!drag || !this.view) return;
      this.view.cx -= (e.clientX - drag.x) / this.view.scale;
      this.view.cy += (e.clientY - drag.y) / this.view.scale;
      drag = { x: e.clientX, y: e.clientY };
      this.onchange?.();
    });
    this.canvas.addEventListener('pointerup', () => (drag = null));
    this.canvas.addEventListener('wheel', (e) => {
      if (!this.view) return;
      e.preventDefault();
      this.view.scale *= Math.exp(-e.deltaY * 0.0015);
      this.onchange?.();
    }, { passive: false });
  }

  #leaderPath(run) {
    let p = this.leaderPaths.get(run);
    if (p && p.count === run.count) return p.path;
    const path = new Path2D();
    const n = run.n, l = run.leaderSlot, P = run.poses;
    for (let k = 0; k < run.count; k++) {
      const i = (k * n + l) * 3;
      if (k === 0) path.moveTo(P[i], P[i + 1]);
      else path.lineTo(P[i], P[i + 1]);
    }
    this.leaderPaths.set(run, { count: run.count, path });
    return path;
  }

  /** Draws `runs` (those with a formation) at time t. */
  draw(runs, t) {
    const { width, height, dpr } = this.#size();
    const ctx = this.ctx;
    if (!this.view) this.fit(runs);
    const v = this.view;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    // World coordinates from here: 1 unit = 1 m, y up.
    const a = v.scale * dpr;
    ctx.setTransform(a, 0, 0, -a, dpr * (width / 2 - v.cx * v.scale), dpr * (height / 2 + v.cy * v.scale));
    const px = 1 / v.scale; // one CSS pixel in metres
    this.#grid(ctx, width, height, px);
    const drawn = [];
    for (const run of runs) {
      if (!run.hasFormation) continue;
      const k = run.sampleAt(t);
      drawn.push({ run, k });
      if (k >= 0) this.#run(ctx, run, k, px);
    }
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    this.last = { t, runs: drawn };
  }

  /**
   * A crowd (more than MANY robots): each body a 3 px dot with a 4 px stroke along its heading,
   * written into a pixel buffer and composited once. A canvas path of 10^4 triangles costs
   * seconds in a software-rendered canvas (headless Chromium without a GPU); this costs
   * a few writes per robot.
   */
  #crowd(ctx, run, k) {
    const W = this.canvas.width, H = this.canvas.height;
    if (!this.layer || this.layer.width !== W || this.layer.height !== H) {
      this.layer = document.createElement('canvas');
      this.layer.width = W;
      this.layer.height = H;
      this.layerCtx = this.layer.getContext('2d');
      this.image = new ImageData(W, H);
      this.words = new Uint32Array(this.image.data.buffer);
      this.dirty = null;
    }
    const buf = this.words;
    // Only the rows the last crowd covered are cleared, only the box this one covers is
    // copied out: a crowd usually fills a fraction of the canvas.
    const last = this.dirty ?? [0, 0, W, H];
    buf.fill(0, last[1] * W, last[3] * W);
    const colour = rgbaWord(run.colour);
    const dpr = window.devicePixelRatio || 1;
    const v = this.view;
    const a = v.scale * dpr, ox = W / 2 - v.cx * a, oy = H / 2 + v.cy * a;
    const n = run.n, P = run.poses, base = k * n * 3, l = run.leaderSlot;
    const r = Math.max(1, Math.round(dpr));
    let x0 = W, y0 = H, x1 = 0, y1 = 0;
    for (let s = 0; s < n; s++) {
      if (s === l) continue;
      const i = base + 3 * s;
      const X = Math.round(a * P[i] + ox), Y = Math.round(oy - a * P[i + 1]);
      if (X < 6 * r || Y < 6 * r || X >= W - 6 * r || Y >= H - 6 * r) continue; // dot and stroke inside
      for (let dy = -r; dy <= r; dy++) for (let dx = -r; dx <= r; dx++) buf[(Y + dy) * W + X + dx] = colour;
      const c = Math.cos(P[i + 2]), sn = Math.sin(P[i + 2]);
      for (let j = 2; j <= 5; j++) buf[Math.round(Y - sn * j * r) * W + Math.round(X + c * j * r)] = colour;
      if (X < x0) x0 = X;
      if (X > x1) x1 = X;
      if (Y < y0) y0 = Y;
      if (Y > y1) y1 = Y;
    }
    const m = 6 * r;
    this.dirty = x1 >= x0 ? [Math.max(0, x0 - m), Math.max(0, y0 - m), Math.min(W, x1 + m + 1), Math.min(H, y1 + m + 1)] : [0, 0, 0, 0];
    const [dx0, dy0, dx1, dy1] = this.dirty;
    if (dx1 <= dx0 || dy1 <= dy0) return;
    this.layerCtx.putImageData(this.image, 0, 0, dx0, dy0, dx1 - dx0, dy1 - dy0);
    ctx.save();
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(this.layer, dx0, dy0, dx1 - dx0, dy1 - dy0, dx0, dy0, dx1 - dx0, dy1 - dy0);
    ctx.restore();
  }

  /** Per run the sample the last draw() showed (cheap: for a frame loop). */
  drawnSamples() {
    return this.last.runs.map(({ k }) => k);
  }

  /** What the last draw() showed: per run the sample, and each robot's pose and pixel. */
  drawn() {
    return {
      t: this.last.t,
      runs: this.last.runs.map(({ run, k }) => {
        const robots = [];
        const [ox, oy] = this.toScreen(0, 0), sc = this.view.scale, P = run.poses;
        for (let s = 0; k >= 0 && s < run.n; s++) {
          const i = (k * run.n + s) * 3;
          const px = ox + P[i] * sc, py = oy - P[i + 1] * sc;
          robots.push({ id: run.robotIds[s], x: P[i], y: P[i + 1], theta: P[i + 2], px, py });
        }
        return { id: run.id, label: run.label, sample: k, t: k >= 0 ? run.times[k] : null, robots };
      }),
    };
  }

  #grid(ctx, width, height, px) {
    // A 1-2-5 grid of about 80 px, in world units.
    const raw = 80 * px;
    const pow = 10 ** Math.floor(Math.log10(raw));
    const step = [1, 2, 5, 10].map((m) => m * pow).find((s) => s >= raw);
    const v = this.view;
    const x0 = v.cx - (width / 2) * px, x1 = v.cx + (width / 2) * px;
    const y0 = v.cy - (height / 2) * px, y1 = v.cy + (height / 2) * px;
    ctx.beginPath();
    for (let x = Math.ceil(x0 / step) * step; x <= x1; x += step) ctx.moveTo(x, y0), ctx.lineTo(x, y1);
    for (let y = Math.ceil(y0 / step) * step; y <= y1; y += step) ctx.moveTo(x0, y), ctx.lineTo(x1, y);
    ctx.strokeStyle = '#eceff3';
    ctx.lineWidth = px;
    ctx.stroke();
    this.gridStep = step;
  }

  #run(ctx, run, k, px) {
    const n = run.n, P = run.poses, base = k * n * 3, l = run.leaderSlot;
    const few = n <= MANY;
    ctx.lineJoin = 'round';
    if (this.show.leaderPath && l >= 0) {
      ctx.strokeStyle = run.colour;
      ctx.globalAlpha = 0.25;
      ctx.lineWidth = 1.5 * px;
      ctx.stroke(this.#leaderPath(run));
      ctx.globalAlpha = 1;
    }
    if (this.show.trails && few && k > 0) {
      const dt = run.count > 1 ? run.times[1] - run.times[0] : 1;
      const k0 = Math.max(0, k - Math.ceil(this.trailSeconds / Math.max(dt, 1e-9)));
      ctx.beginPath();
      for (let s = 0; s < n; s++) {
        if (s === l) continue;
        for (let j = k0; j <= k; j++) {
          const i = (j * n + s) * 3;
          if (j === k0) ctx.moveTo(P[i], P[i + 1]);
          else ctx.lineTo(P[i], P[i + 1]);
        }
      }
      ctx.strokeStyle = run.colour;
      ctx.globalAlpha = 0.45;
      ctx.lineWidth = 1.2 * px;
      ctx.stroke();
      ctx.globalAlpha = 1;
    }
    if (this.show.polygon && few && l >= 0 && run.offsets.some((o) => o !== 0)) {
      // Where the formation wants the followers: x_0 + p_i0, in robot-id order.
      ctx.beginPath();
      let first = true;
      for (let s = 0; s < n; s++) {
        if (s === l) continue;
        const x = P[base + 3 * l] + run.offsets[2 * s], y = P[base + 3 * l + 1] + run.offsets[2 * s + 1];
        if (first) ctx.moveTo(x, y), (first = false);
        else ctx.lineTo(x, y);
      }
      ctx.closePath();
      ctx.setLineDash([5 * px, 4 * px]);
      ctx.strokeStyle = run.colour;
      ctx.lineWidth = 1.2 * px;
      ctx.stroke();
      ctx.setLineDash([]);
    }
    if (this.show.edges && run.edges.length) {
      ctx.beginPath();
      const E = run.edges;
      for (let e = 0; e < E.length; e += 2) {
        const i = base + 3 * E[e], j = base + 3 * E[e + 1];
        const x0 = P[i], y0 = P[i + 1], x1 = P[j], y1 = P[j + 1];
        ctx.moveTo(x0, y0);
        ctx.lineTo(x1, y1);
        if (few) {
          // An arrowhead at the receiver, 7 px, short of its body.
          const d = Math.hypot(x1 - x0, y1 - y0);
          if (d > 20 * px) {
            const ux = (x1 - x0) / d, uy = (y1 - y0) / d;
            const tx = x1 - ux * 9 * px, ty = y1 - uy * 9 * px;
            ctx.moveTo(tx - ux * 7 * px + uy * 3.5 * px, ty - uy * 7 * px - ux * 3.5 * px);
            ctx.lineTo(tx, ty);
            ctx.lineTo(tx - ux * 7 * px - uy * 3.5 * px, ty - uy * 7 * px + ux * 3.5 * px);
          }
        }
      }
      ctx.strokeStyle = '#7a8594';
      ctx.globalAlpha = 0.8;
      ctx.lineWidth = px;
      ctx.stroke();
      ctx.globalAlpha = 1;
    }
    // Bodies: a triangle along the heading, 12 px long; a crowd is rasterised here instead.
    if (few) {
      const len = 12 * px, half = 4.5 * px;
      ctx.beginPath();
      for (let s = 0; s < n; s++) {
        if (s === l) continue;
        const i = base + 3 * s;
        triangle(ctx, P[i], P[i + 1], P[i + 2], len, half);
      }
      ctx.fillStyle = run.colour;
      ctx.fill();
    } else {
      this.#crowd(ctx, run, k);
    }
    const len = 12 * px, half = 4.5 * px;
    if (l >= 0) {
      const i = base + 3 * l;
      ctx.beginPath();
      triangle(ctx, P[i], P[i + 1], P[i + 2], 1.5 * len, 1.5 * half);
      ctx.fillStyle = '#111';
      ctx.fill();
      ctx.strokeStyle = run.colour;
      ctx.lineWidth = 2 * px;
      ctx.stroke();
    }
    if (n <= 20) {
      ctx.save();
      ctx.setTransform(1, 0, 0, 1, 0, 0);
      const dpr = window.devicePixelRatio || 1;
      ctx.font = `${11 * dpr}px system-ui, sans-serif`;
      ctx.fillStyle = '#333';
      for (let s = 0; s < n; s++) {
        const [sx, sy] = this.toScreen(P[base + 3 * s], P[base + 3 * s + 1]);
        ctx.fillText(s === l ? 'leader' : String(run.robotIds[s]), (sx + 8) * dpr, (sy - 8) * dpr);
      }
      ctx.restore();
    }
  }
}

/** "#rrggbb" as a little-endian RGBA word (ImageData's byte order: r, g, b, a). */
function rgbaWord(hex) {
  const v = parseInt(hex.slice(1), 16);
  return (0xff << 24) | ((v & 255) << 16) | (v & 0xff00) | ((v >> 16) & 255);
}

function triangle(ctx, x, y, theta, len, half) {
  const c = Math.cos(theta), s = Math.sin(theta);
  // Tip ahead of the pose by 2/3 of the length, the base behind by 1/3.
  const fx = x + c * len * 0.667, fy = y + s * len * 0.667;
  const bx = x - c * len * 0.333, by = y - s * len * 0.333;
  ctx.moveTo(fx, fy);
  ctx.lineTo(bx - s * half, by + c * half);
  ctx.lineTo(bx + s * half, by - c * half);
  ctx.closePath();
}
