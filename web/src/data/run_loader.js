// The offline source: the runs `cotrack view` serves (GET /api/runs, then each run's files
// under /api/runs/ID/files/NAME), read into RunModels. The drawing never calls this; a live
// source (a WebSocket client) makes RunModels of its own and appends to them.

import { fetchCsv } from './csv.js';
import { RunModel } from './run_model.js';

export const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b', '#e377c2'];

function fileUrl(run, name) {
  return `api/runs/${encodeURIComponent(run.id)}/files/${encodeURIComponent(name)}`;
}

function hasFile(run, name) {
  return run.files.some((f) => f.name === name);
}

/**
 * Rows t,robot,… sorted by time then robot (trajectory.csv, record.csv) into samples: the
 * robots of the first time are the run's robots, every time has each of them once.
 */
function fillPoses(model, table, source) {
  const t = table.col.t, robot = table.col.robot, x = table.col.x, y = table.col.y, th = table.col.theta;
  if (!t || !robot || !x || !y || !th) throw new Error(`${source}: expected columns t,robot,x,y,theta`);
  let n = 0;
  while (n < table.rows && t[n] === t[0]) n++;
  const ids = Array.from(robot.subarray(0, n));
  return { n, ids, add: () => {
    if (table.rows % n !== 0) throw new Error(`${source}: ${table.rows} rows are not whole samples of ${n} robots`);
    const poses = new Float64Array(n * 3);
    for (let r = 0; r < table.rows; r += n) {
      for (let s = 0; s < n; s++) {
        const i = r + s;
        if (robot[i] !== ids[s] || t[i] !== t[r]) throw new Error(`${source}: line ${i + 2}: expected robot ${ids[s]} at t = ${t[r]}`);
        poses[3 * s] = x[i];
        poses[3 * s + 1] = y[i];
        poses[3 * s + 2] = th[i];
      }
      model.appendSample(t[r], poses);
    }
  } };
}

/** The scenario's robots as the run drew them: generated fleets (fleet --robots N) have none. */
function scenarioGraph(info, ids) {
  const sc = info.meta.scenario;
  const offsets = new Map();
  const edges = [];
  if (!sc) return { offsets, edges, note: 'no scenario.yaml: graph and offsets not drawn' };
  const summary = info.meta.summary;
  if (summary && summary.num_robots !== undefined && summary.num_robots !== sc.robots.length)
    return { offsets, edges, note: `robots made up by cotrack fleet (seed ${summary.seed}): zero offsets, graph not drawn` };
  for (const r of sc.robots) offsets.set(r.id, r.offset);
  for (const [from, to] of sc.edges) edges.push([from, to]);
  void ids;
  return { offsets, edges, note: null };
}

async function loadFormation(info, model) {
  const poseFile = hasFile(info, 'trajectory.csv') ? 'trajectory.csv' : hasFile(info, 'record.csv') ? 'record.csv' : null;
  if (!poseFile) return;
  const [table, errors] = await Promise.all([
    fetchCsv(fileUrl(info, poseFile)),
    hasFile(info, 'errors.csv') ? fetchCsv(fileUrl(info, 'errors.csv')) : Promise.resolve(null),
  ]);
  if (table.rows === 0) return;
  const filler = fillPoses(model, table, poseFile);
  const graph = scenarioGraph(info, filler.ids);
  if (graph.note) model.meta.notes = [...(model.meta.notes ?? []), graph.note];
  model.setRobots(filler.ids, graph.offsets, graph.edges);
  filler.add();
  if (errors && errors.rows > 0) {
    // errors.csv: t,robot,ex,ey,etheta,… for robots 1..N at the same times.
    const norms = new Float64Array(model.count * model.n).fill(NaN);
    const { t, robot, ex, ey, etheta } = errors.col;
    let k = 0;
    for (let i = 0; i < errors.rows; i++) {
      while (k < model.count - 1 && model._times[k] < t[i]) k++;
      const s = model.slotOf.get(robot[i]);
      if (s !== undefined && model._times[k] === t[i]) norms[k * model.n + s] = Math.hypot(ex[i], ey[i], etheta[i]);
    }
    model.setErrors(norms);
  }
}

/** compare: curves.csv (law,run,t,error,…): E(t) per law of run 0. */
async function loadCurves(info, model) {
  const c = await fetchCsv(fileUrl(info, 'curves.csv'));
  const byLaw = new Map();
  for (let i = 0; i < c.rows; i++) {
    if (c.col.run[i] !== 0) continue;
    const law = String(c.col.law[i]);
    if (!byLaw.has(law)) byLaw.set(law, { t: [], e: [] });
    byLaw.get(law).t.push(c.col.t[i]);
    byLaw.get(law).e.push(c.col.error[i]);
  }
  model.curves = [...byLaw].map(([label, v]) => ({ label, t: Float64Array.from(v.t), e: Float64Array.from(v.e) }));
}

/** Every run the server lists, each with its colour; loaded in parallel. */
export async function loadServedRuns(base = '') {
  const response = await fetch(`${base}api/runs`);
  if (!response.ok) throw new Error(`api/runs: HTTP ${response.status}`);
  const list = await response.json();
  return Promise.all(
    list.map(async (info, i) => {
      const model = new RunModel({ id: info.id, label: info.label, kind: info.kind, colour: PALETTE[i % PALETTE.length],
        meta: { ...info.meta, files: info.files } });
      if (info.kind === 'compare') await loadCurves(info, model);
      else if (info.kind === 'sweep') model.table = await fetchCsv(fileUrl(info, info.files[0].name));
      else await loadFormation(info, model);
      return model;
    }),
  );
}
