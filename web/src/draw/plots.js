// The error curves under the formation: per robot ‖e_i(t)‖ (thin) and E(t) = max_i ‖e_i‖
// (thick) of every run, on a log scale (uPlot), with a vertical line at the time cursor;
// a click on the plot moves the cursor there. compare folders add E(t) of each law.

import uPlot from 'uplot';

const PER_ROBOT_MAX = 30; // robots per run drawn as their own curve; beyond, E(t) only

function positive(array) {
  // A log axis takes no zero or negative value: those points are gaps.
  return Array.from(array, (v) => (v > 0 && Number.isFinite(v) ? v : null));
}

function faded(hex, alpha) {
  const n = parseInt(hex.slice(1), 16);
  return `rgba(${(n >> 16) & 255},${(n >> 8) & 255},${n & 255},${alpha})`;
}

/** A log axis's tick as 10^k (or the plain number near 1). */
function decade(v) {
  const k = Math.round(Math.log10(v));
  if (Math.abs(v - 10 ** k) > 1e-9 * v) return '';
  return k >= -2 && k <= 2 ? String(10 ** k).replace(/(\.\d*?)0+$/, '$1') : `1e${k}`;
}

export class ErrorPlot {
  constructor(element, { onPick } = {}) {
    this.element = element;
    this.onPick = onPick;
    this.t = NaN;
    this.plot = null;
    this.seriesCount = 0;
  }

  /** (Re)builds the plot from the runs' error series. */
  setRuns(runs) {
    const tables = [];
    const series = [{ label: 't (s)' }];
    for (const run of runs) {
      if (run.hasFormation && run.maxError.some((e) => e > 0)) {
        const cols = [Array.from(run.times)];
        const perRobot = run.n <= PER_ROBOT_MAX;
        if (perRobot) {
          for (let s = 0; s < run.n; s++) {
            if (s === run.leaderSlot) continue;
            const col = new Float64Array(run.count);
            for (let k = 0; k < run.count; k++) col[k] = run.errorNorm[k * run.n + s];
            cols.push(positive(col));
            series.push({ label: `${run.label} |e${run.robotIds[s]}|`, stroke: faded(run.colour, 0.45), width: 1, spanGaps: true });
          }
        }
        cols.push(positive(run.maxError));
        series.push({ label: `${run.label} E(t)`, stroke: run.colour, width: 2.2, spanGaps: true });
        tables.push(cols);
      }
      for (const c of run.curves ?? []) {
        tables.push([Array.from(c.t), positive(c.e)]);
        series.push({ label: `${run.label} ${c.label}`, stroke: run.colour, width: 1.6, dash: [6, 3], spanGaps: true });
      }
    }
    this.plot?.destroy();
    this.plot = null;
    this.seriesCount = series.length - 1;
    if (!tables.length) {
      this.element.textContent = 'no error curves';
      return;
    }
    this.element.textContent = '';
    const data = tables.length === 1 ? tables[0] : uPlot.join(tables);
    const self = this;
    const { width } = this.element.getBoundingClientRect();
    this.plot = new uPlot(
      {
        width: Math.max(300, Math.floor(width)),
        height: 260,
        scales: { x: { time: false }, y: { distr: 3 } },
        axes: [{ label: 't (s)' },
          { label: '‖e‖ (m, rad)', size: 60, values: (u, splits) => splits.map((v) => (v == null ? '' : decade(v))) }],
        series,
        legend: { show: false }, // the runs' colours are in the header; thin |e_i|, thick E(t)
        cursor: { drag: { x: true, y: false } },
        hooks: {
          ready: [(u) => {
            // The time cursor: a line over the plot, moved without redrawing the curves.
            self.line = document.createElement('div');
            self.line.className = 'time-cursor';
            u.over.append(self.line);
            u.over.addEventListener('click', () => {
              const t = u.posToVal(u.cursor.left, 'x');
              if (Number.isFinite(t)) self.onPick?.(t);
            });
          }],
          setScale: [() => self.#cursorLine()],
          setSize: [() => self.#cursorLine()],
        },
      },
      data,
      this.element,
    );
  }

  #cursorLine() {
    const u = this.plot;
    if (!u || !this.line) return;
    const x = Number.isFinite(this.t) ? u.valToPos(this.t, 'x') : -10;
    this.line.style.transform = `translateX(${x}px)`;
  }

  /** Moves the cursor line to t (a redraw of the plot's canvas, the data kept). */
  setTime(t) {
    if (t === this.t) return;
    this.t = t;
    this.#cursorLine();
  }

  resize() {
    if (!this.plot) return;
    const { width } = this.element.getBoundingClientRect();
    this.plot.setSize({ width: Math.max(300, Math.floor(width)), height: 260 });
  }
}
