// How fast `cotrack view` plays a large fleet record in headless Chromium (issue 21: a 10^4-
// robot record at ≥ 30 frames per second). Not a timed test: scripts/bench --only viewer
// runs it and writes its row in bench/results.md.
//
//   node bench/view_fps.mjs --cli build/default/cotrack --web-src web [--robots 10000]
//        [--t-final 4] [--seconds 5]
//
// It records every robot of `cotrack fleet --robots N` (random:3 graph, T0 = 0.04 s) at every
// sample, serves the folder, plays it at 1× and counts the animation frames the page drew
// (each one the whole formation at a new time) over `seconds` of wall time. Prints one JSON
// line: frames per second, the frame intervals' p50/p95, the page's own drawing time per frame,
// and the load time of the record.
import { mkdtempSync, rmSync, statSync } from 'node:fs';
import { loadavg, tmpdir } from 'node:os';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import { cotrack, launchBrowser, startView } from '../tests/view/view_support.mjs';

const { values: o } = parseArgs({ options: {
  cli: { type: 'string' }, 'web-src': { type: 'string' }, chromium: { type: 'string', default: '/usr/bin/chromium' },
  robots: { type: 'string', default: '10000' }, 't-final': { type: 'string', default: '4' },
  seconds: { type: 'string', default: '5' } } });
const n = Number(o.robots);
const tmp = mkdtempSync(join(tmpdir(), 'cotrack-view-bench-'));
const folder = join(tmp, `fleet-${n}`);
const record = Array.from({ length: n + 1 }, (_, i) => i).join(',');
cotrack(o.cli, ['fleet', '--robots', String(n), '--record', record, '--set', `simulation.t_final=${o['t-final']}`,
  '--out', folder]);
const bytes = statSync(join(folder, 'record.csv')).size;

const view = await startView(o.cli, [folder]);
const browser = await launchBrowser(o['web-src'], o.chromium);
try {
  const page = await browser.newPage();
  const t0 = Date.now();
  await page.goto(view.url);
  await page.waitForFunction(() => document.body.dataset.ready === 'true', null, { timeout: 300000 });
  const loadS = (Date.now() - t0) / 1000;
  const runs = await page.evaluate(() => window.cotrackView.runs());
  const seconds = Number(o.seconds);
  const m = await page.evaluate(async (wall) => {
    const v = window.cotrackView;
    v.setTime(0);
    // Slow enough that the record lasts the whole measurement.
    v.setSpeed(Math.min(1, (v.runs()[0].t1 - v.runs()[0].t0) / wall));
    v.resetFrameStats();
    const stamps = [];
    let drawnTimes = new Set();
    await new Promise((done) => {
      const start = performance.now();
      v.play();
      const tick = (now) => {
        stamps.push(now);
        drawnTimes.add(v.drawnSamples()[0]);
        if (now - start < wall * 1000 && v.playing()) requestAnimationFrame(tick);
        else done();
      };
      requestAnimationFrame(tick);
    });
    v.pause();
    const gaps = stamps.slice(1).map((s, i) => s - stamps[i]).sort((a, b) => a - b);
    const q = (p) => gaps[Math.min(gaps.length - 1, Math.floor(p * gaps.length))];
    const stats = v.frameStats();
    return { fps: (stamps.length - 1) / ((stamps.at(-1) - stamps[0]) / 1000), p50_ms: q(0.5), p95_ms: q(0.95),
      page_frames: stats.frames, draw_ms_per_frame: stats.drawMs / Math.max(1, stats.frames),
      samples_shown: drawnTimes.size };
  }, seconds);
  const robotsDrawn = (await page.evaluate(() => window.cotrackView.drawn())).runs[0].robots.length;
  const problems = browser.problems;
  console.log(JSON.stringify({ robots: n, drawn_per_frame: robotsDrawn, samples: runs[0].samples, record_bytes: bytes,
    load_s: loadS, ...m, problems, loadavg: loadavg(), chromium: await browser.context.browser()?.version?.() ?? null }));
} finally {
  await browser.close();
  await view.stop();
  rmSync(tmp, { recursive: true, force: true });
}
