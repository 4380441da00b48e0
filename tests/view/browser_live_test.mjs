// The viewer's live mode in headless Chromium (docs/viewer.md, "Live"): `cotrack view --live`
// on a loopback DDS domain, the page it prints opened, then a lockstep sim-time launch of the
// paper scenario paced at real time. The page, a client of the Foxglove WebSocket, must receive
// and draw every robot while the fleet runs; once it has ended, the robots drawn at a sample
// are where the launch's trajectory.csv puts them (x, y exactly: the same odometry messages;
// θ to 1e-9, rebuilt from the quaternion), each follower's pixel holds the run's colour, and
// the page logs no error and requests nothing off this machine.
//   node browser_live_test.mjs --cli COTRACK --web-src web/ --domain D [--chromium PATH] [--screenshot PNG]
// (tests/live/check.sh browser claims the domain and runs it.)
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import { launchBrowser, readPoses } from './view_support.mjs';

const { values: opt } = parseArgs({ options: {
  cli: { type: 'string' }, 'web-src': { type: 'string' }, chromium: { type: 'string', default: '/usr/bin/chromium' },
  domain: { type: 'string' }, screenshot: { type: 'string' } } });
const tmp = mkdtempSync(join(tmpdir(), 'cotrack-live-test-'));
const out = join(tmp, 'launch');
let failures = 0;
async function check(name, f) {
  try {
    await f();
    console.log(`ok   ${name} (${new Date().toISOString()})`);
  } catch (e) {
    failures++;
    console.log(`FAIL ${name}\n${e.stack}`);
  }
}
const exited = (child, ms, what) => new Promise((resolve, reject) => {
  if (child.exitCode !== null) return resolve(child.exitCode);
  const timer = setTimeout(() => reject(new Error(`${what} still running after ${ms} ms`)), ms);
  child.once('exit', (code, signal) => (clearTimeout(timer), resolve(code ?? signal)));
});

const view = spawn(opt.cli, ['view', '--live', '--domain', opt.domain, '--port', '0', '--http-port', '0'],
  { stdio: ['ignore', 'pipe', 'inherit'] });
let viewOut = '';
const url = await new Promise((resolve, reject) => {
  const timer = setTimeout(() => reject(new Error(`cotrack view --live printed no URL in 30 s:\n${viewOut}`)), 30000);
  view.stdout.on('data', (d) => {
    viewOut += d;
    const m = viewOut.match(/(http:\/\/127\.0\.0\.1:\d+\/\?live=ws:\/\/127\.0\.0\.1:\d+)/);
    if (m) clearTimeout(timer), resolve(m[1]);
  });
  view.once('exit', (code) => reject(new Error(`cotrack view --live exited ${code}:\n${viewOut}`)));
});

const browser = await launchBrowser(opt['web-src'], opt.chromium);
let launch = null;
try {
  const page = await browser.newPage();
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready === 'true', null, { timeout: 30000 });
  await page.waitForFunction(() => window.cotrackView.live()?.connected, null, { timeout: 10000 });
  launch = spawn(opt.cli, ['launch', '--sim-time', '--duration', '8', '--domain', opt.domain, '--out', out],
    { stdio: ['ignore', 'pipe', 'pipe'] });
  let launchLog = '';
  launch.stdout.on('data', (d) => (launchLog += d));
  launch.stderr.on('data', (d) => (launchLog += d));

  await check('while the fleet runs the page receives and draws every robot, and they move', async () => {
    // 2 s of the fleet at 25 samples per second (bounded by 60 s of wall time for the start-up).
    await page.waitForFunction(() => (window.cotrackView.live()?.samples ?? 0) >= 50, null, { timeout: 60000 });
    const a = await page.evaluate(() => ({ d: window.cotrackView.drawn(), s: window.cotrackView.live() }));
    assert.equal(a.d.runs.length, 1);
    assert.deepEqual(a.d.runs[0].robots.map((r) => r.id), [0, 1, 2, 3, 4]);
    for (const id of [0, 1, 2, 3, 4]) assert.ok(a.s.odometry[id] > 0, `no odometry of robot ${id}`);
    assert.equal(a.s.undecodable, 0);
    await page.waitForTimeout(1000);
    const b = await page.evaluate(() => window.cotrackView.drawn());
    assert.ok(b.t > a.d.t, `the cursor follows the fleet: t = ${a.d.t} then ${b.t}`);
    for (let i = 0; i < 5; i++) {
      const [p, q] = [a.d.runs[0].robots[i], b.runs[0].robots[i]];
      assert.ok(Math.hypot(q.x - p.x, q.y - p.y) > 0.1, `robot ${p.id} moved ${Math.hypot(q.x - p.x, q.y - p.y)} m in 1 s`);
    }
    if (opt.screenshot) {
      await page.waitForTimeout(2000);
      await page.screenshot({ path: opt.screenshot });
      console.log(`screenshot: ${opt.screenshot}`);
    }
  });
  const code = await exited(launch, 120000, 'cotrack launch');
  if (code !== 0) throw new Error(`cotrack launch exited with ${code}:\n${launchLog}`);
  await page.waitForTimeout(500); // the last samples on their way

  await check('after the run the robots drawn at a sample are where trajectory.csv puts them', async () => {
    const csv = readPoses(join(out, 'trajectory.csv'));
    const live = await page.evaluate(() => window.cotrackView.live());
    assert.ok(live.samples >= 150, `${live.samples} samples of an 8 s run at T0 = 0.04 s`);
    let compared = 0;
    for (const t of [2.0, 4.56, 7.0]) {
      const d = await page.evaluate((tt) => (window.cotrackView.setTime(tt), window.cotrackView.drawn()), t);
      const r = d.runs[0];
      assert.ok(Math.abs(r.t - t) < 1e-9, `the sample drawn at ${t} is t = ${r.t}`);
      const tc = csv.times.find((x) => Math.abs(x - r.t) < 1e-9);
      assert.ok(tc !== undefined, `trajectory.csv has no t = ${r.t}`);
      for (const robot of r.robots) {
        const want = csv.poses.get(`${tc}|${robot.id}`);
        // The page places REP 105 odometry by /tf_static as the recorder does, in JavaScript's
        // cos and sin: equal to 1e-9 m.
        assert.ok(Math.abs(robot.x - want[0]) < 1e-9 && Math.abs(robot.y - want[1]) < 1e-9,
          `robot ${robot.id} at t = ${tc}: (${robot.x}, ${robot.y}), trajectory.csv (${want[0]}, ${want[1]})`);
        assert.ok(Math.abs(robot.theta - want[2]) < 1e-9, `robot ${robot.id} at t = ${tc}: θ ${robot.theta}, ${want[2]}`);
        ++compared;
      }
      const colour = (await page.evaluate(() => window.cotrackView.runs()))[0].colour;
      const rgb = [1, 3, 5].map((i) => parseInt(colour.slice(i, i + 2), 16));
      const px = await page.evaluate((pts) => {
        const c = document.getElementById('formation');
        const dpr = window.devicePixelRatio || 1;
        return pts.map(([x, y]) => Array.from(c.getContext('2d').getImageData(Math.round(x * dpr), Math.round(y * dpr), 1, 1).data));
      }, r.robots.filter((q) => q.id !== 0).map((q) => [q.px, q.py]));
      for (const p of px) assert.deepEqual(p.slice(0, 3), rgb);
    }
    assert.equal(compared, 15);
  });
  await check('the monitor\'s errors reach the page', async () => {
    const live = await page.evaluate(() => window.cotrackView.live());
    assert.ok(live.errors >= 150 && live.lastErrors.errors.length === 4, JSON.stringify(live.lastErrors));
    assert.match(await page.locator('#summaries').textContent(), /E = /);
  });
  await page.close();
} finally {
  if (launch && launch.exitCode === null) launch.kill('SIGTERM'), await exited(launch, 20000, 'cotrack launch');
  view.kill('SIGTERM');
  await exited(view, 10000, 'cotrack view --live');
}
await check('no console error, no failed request, nothing requested off this machine', async () => {
  assert.deepEqual(browser.problems, []);
});
await browser.close();
rmSync(tmp, { recursive: true, force: true });
if (failures) {
  console.log(`${failures} check(s) failed`);
  process.exit(1);
}
console.log('all checks passed');
