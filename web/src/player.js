// The time cursor: a slider over [t_first, t_last] of the runs shown, play/pause at a speed
// (simulated seconds per second), and steps to the previous or next sample of any run. It
// owns no drawing: every change calls onTime(t), once per animation frame at most.

export class Player {
  constructor({ onTime }) {
    this.onTime = onTime;
    this.t = 0;
    this.t0 = 0;
    this.t1 = 0;
    this.speed = 1;
    this.playing = false;
    this.runs = [];
    this.frames = 0; // animation frames drawn while playing
    this.drawMs = 0; // time spent drawing them
    this.#last = null;
  }
  #last;
  #raf = 0;

  setRuns(runs) {
    this.runs = runs.filter((r) => r.count > 0);
    this.t0 = Math.min(...this.runs.map((r) => r.times[0]), Infinity);
    this.t1 = Math.max(...this.runs.map((r) => r.times[r.count - 1]), -Infinity);
    if (!Number.isFinite(this.t0)) this.t0 = this.t1 = 0;
    this.t = Math.min(Math.max(this.t, this.t0), this.t1);
  }

  setTime(t) {
    this.t = Math.min(Math.max(t, this.t0), this.t1);
    this.#emit();
  }

  #emit() {
    const start = performance.now();
    this.onTime(this.t);
    if (this.playing) {
      this.drawMs += performance.now() - start;
      this.frames++;
    }
  }

  /** The next (dir = +1) or previous (-1) sample time of any run, from the cursor. */
  step(dir) {
    let best = dir > 0 ? Infinity : -Infinity;
    const eps = 1e-9 * Math.max(1, Math.abs(this.t));
    for (const r of this.runs) {
      const k = r.sampleAt(this.t);
      const cand = dir > 0 ? (k + 1 < r.count ? r.times[k + 1] : Infinity)
                           : k >= 0 && r.times[k] < this.t - eps ? r.times[k] : k > 0 ? r.times[k - 1] : -Infinity;
      best = dir > 0 ? Math.min(best, cand) : Math.max(best, cand);
    }
    if (Number.isFinite(best)) this.setTime(best);
  }

  play() {
    if (this.playing) return;
    if (this.t >= this.t1) this.t = this.t0;
    this.playing = true;
    this.#last = null;
    const tick = (now) => {
      if (!this.playing) return;
      if (this.#last !== null) this.t = Math.min(this.t + ((now - this.#last) / 1000) * this.speed, this.t1);
      this.#last = now;
      this.#emit();
      if (this.t >= this.t1) return this.pause();
      this.#raf = requestAnimationFrame(tick);
    };
    this.#raf = requestAnimationFrame(tick);
    this.onState?.();
  }

  pause() {
    this.playing = false;
    cancelAnimationFrame(this.#raf);
    this.onState?.();
  }

  toggle() {
    this.playing ? this.pause() : this.play();
  }
}
