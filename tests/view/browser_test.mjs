// `cotrack view` in headless Chromium on the paper run (docs/viewer.md): the robots drawn at
// a time are where trajectory.csv puts them (and the canvas holds the run's colour there),
// the slider, the step buttons and play move them, two runs overlaid each show their own,
// the certificates of analyze's JSON are in the summary, and the page logs no error and
// requests nothing off this machine.
//   node browser_test.mjs --cli COTRACK --web-src web/ [--chromium PATH] [--screenshot PNG]
import assert from 'node:assert/strict';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import { cotrack, launchBrowser, readPoses, startView } from './view_support.mjs';

const { values: opt } = parseArgs({ options: {
  cli: { type: 'string' }, 'web-src': { type: 'string' }, chromium: { type: 'string', default: '/usr/bin/chromium' },
  screenshot: { type: 'string' } } });
const tmp = mkdtempSync(join(tmpdir(), 'cotrack-view-test-'));
const paper = join(tmp, 'paper');
const slow = join(tmp, 'paper-kv0.3');
cotrack(opt.cli, ['run', '--out', paper]);
cotrack(opt.cli, ['analyze', '--no-empirical', '--json', join(paper, 'analysis.json')]);
cotrack(opt.cli, ['run', '--set', 'controller.kv=0.3', '--set', 'controller.komega=0.2', '--out', slow]);
const paperPoses = readPoses(join(paper, 'trajectory.csv'));
const slowPoses = readPoses(join(slow, 'trajectory.csv'));

const browser = await launchBrowser(opt['web-src'], opt.chromium);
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

/** drawn() of run `r` equals the CSV's poses at the sample it says it drew. */
function assertDrawnAtCsv(drawnRun, csv, label) {
  assert.ok(drawnRun.sample >= 0, `${label}: nothing drawn`);
  assert.equal(drawnRun.t, csv.times[drawnRun.sample], `${label}: sample ${drawnRun.sample} is not t = ${drawnRun.t}`);
  assert.equal(drawnRun.robots.length, 5, `${label}: leader and 4 robots`);
  for (const r of drawnRun.robots) {
    const want = csv.poses.get(`${drawnRun.t}|${r.id}`);
    assert.deepEqual([r.x, r.y, r.theta], want, `${label}: robot ${r.id} at t = ${drawnRun.t}`);
  }
}

/** The canvas's colour at each robot's pixel (a follower's body covers its pose). */
async function pixels(page, points) {
  return page.evaluate((pts) => {
    const c = document.getElementById('formation');
    const ctx = c.getContext('2d');
    const dpr = window.devicePixelRatio || 1;
    return pts.map(([x, y]) => Array.from(ctx.getImageData(Math.round(x * dpr), Math.round(y * dpr), 1, 1).data));
  }, points);
}

const hex = (h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16));

const single = await startView(opt.cli, [paper]);
try {
  const page = await browser.newPage();
  await page.goto(single.url);
  await page.waitForFunction(() => document.body.dataset.ready === 'true', null, { timeout: 30000 });

  await check('the page lists the run with its samples', async () => {
    const runs = await page.evaluate(() => window.cotrackView.runs());
    assert.equal(runs.length, 1);
    assert.equal(runs[0].kind, 'run');
    assert.equal(runs[0].samples, paperPoses.times.length);
    assert.deepEqual(runs[0].robots, [0, 1, 2, 3, 4]);
  });

  await check('robots drawn at t = 12.36 s are where trajectory.csv puts them', async () => {
    const d = await page.evaluate(() => (window.cotrackView.setTime(12.36), window.cotrackView.drawn()));
    assert.equal(d.runs[0].t, 12.36);
    assertDrawnAtCsv(d.runs[0], paperPoses, 't = 12.36');
    // The picture is a similarity of the world: one scale for x and y, y up.
    const [a, b] = [d.runs[0].robots[1], d.runs[0].robots[3]];
    const sx = (b.px - a.px) / (b.x - a.x), sy = -(b.py - a.py) / (b.y - a.y);
    assert.ok(sx > 0 && Math.abs(sx - sy) < 1e-6 * sx, `scales ${sx}, ${sy}`);
    const colour = hex((await page.evaluate(() => window.cotrackView.runs()))[0].colour);
    const followers = d.runs[0].robots.filter((r) => r.id !== 0);
    const got = await pixels(page, followers.map((r) => [r.px, r.py]));
    got.forEach((p, i) => assert.deepEqual(p.slice(0, 3), colour, `robot ${followers[i].id}'s body at its pixel`));
  });

  await check('between samples the last sample is drawn, step moves by one sample', async () => {
    let d = await page.evaluate(() => (window.cotrackView.setTime(12.379), window.cotrackView.drawn()));
    assert.equal(d.runs[0].t, 12.36);
    const k = d.runs[0].sample;
    await page.click('#forward');
    d = await page.evaluate(() => window.cotrackView.drawn());
    assert.equal(d.runs[0].sample, k + 1);
    assertDrawnAtCsv(d.runs[0], paperPoses, 'forward');
    await page.click('#back');
    await page.click('#back');
    d = await page.evaluate(() => window.cotrackView.drawn());
    assert.equal(d.runs[0].sample, k - 1);
    assertDrawnAtCsv(d.runs[0], paperPoses, 'back');
  });

  await check('a click on the slider moves the robots there', async () => {
    const before = await page.evaluate(() => window.cotrackView.drawn());
    const box = await page.locator('#slider').boundingBox();
    await page.mouse.click(box.x + 0.75 * box.width, box.y + box.height / 2);
    const d = await page.evaluate(() => window.cotrackView.drawn());
    const t1 = paperPoses.times.at(-1);
    assert.ok(Math.abs(d.t - 0.75 * t1) < 0.03 * t1, `slider at 75 % gave t = ${d.t}`);
    assertDrawnAtCsv(d.runs[0], paperPoses, 'slider');
    assert.notDeepEqual(d.runs[0].robots[1], before.runs[0].robots[1]);
    assert.equal(await page.locator('#time').textContent(), `${d.t.toFixed(3)} s`);
  });

  await check('play advances the time and the robots follow', async () => {
    await page.evaluate(() => (window.cotrackView.setTime(5), window.cotrackView.setSpeed(5)));
    await page.click('#play');
    await page.waitForTimeout(800);
    await page.click('#play');
    const d = await page.evaluate(() => ({ d: window.cotrackView.drawn(), playing: window.cotrackView.playing() }));
    assert.equal(d.playing, false);
    assert.ok(d.d.t > 5.5, `after play t = ${d.d.t}`);
    assertDrawnAtCsv(d.d.runs[0], paperPoses, 'after play');
  });

  await check('the summary shows the final error, the threshold and the certificates', async () => {
    const text = await page.locator('#summaries').textContent();
    assert.match(text, /settling time \(E < 0\.001\)/);
    assert.match(text, /final error E/);
    assert.match(text, /certificates \(analysis\.json\)/);
    assert.match(text, /T\* \(Theorem 3\)/);
    assert.match(text, /Assumption 3 \(tree\)holds/);
    assert.equal(await page.evaluate(() => window.cotrackView.plotSeries()), 5);  // |e1..e4| and E(t)
  });
  await page.close();
} finally {
  await single.stop();
}

const overlay = await startView(opt.cli, [paper, slow]);
try {
  const page = await browser.newPage();
  await page.goto(overlay.url);
  await page.waitForFunction(() => document.body.dataset.ready === 'true', null, { timeout: 30000 });
  await check('two runs overlaid: each drawn where its own trajectory.csv puts it, in its colour', async () => {
    const runs = await page.evaluate(() => window.cotrackView.runs());
    assert.deepEqual(runs.map((r) => r.label), ['paper', 'paper-kv0.3']);
    assert.notEqual(runs[0].colour, runs[1].colour);
    const d = await page.evaluate(() => (window.cotrackView.setTime(3.2), window.cotrackView.drawn()));
    assert.equal(d.runs.length, 2);
    assertDrawnAtCsv(d.runs[0], paperPoses, 'overlay paper');
    assertDrawnAtCsv(d.runs[1], slowPoses, 'overlay kv=0.3');
    // The second run is drawn on top; the first where no body of the second is near.
    const top = d.runs[1].robots.filter((r) => r.id !== 0);
    for (const [p, r] of (await pixels(page, top.map((r) => [r.px, r.py]))).map((p, i) => [p, top[i]]))
      assert.deepEqual(p.slice(0, 3), hex(runs[1].colour), `second run's robot ${r.id}`);
    const under = d.runs[0].robots.filter((r) => r.id !== 0 &&
      d.runs[1].robots.every((q) => Math.hypot(q.px - r.px, q.py - r.py) > 16));
    assert.ok(under.length > 0, 'the runs differ at t = 3.2 s');
    for (const p of await pixels(page, under.map((r) => [r.px, r.py]))) assert.deepEqual(p.slice(0, 3), hex(runs[0].colour));
    assert.equal(await page.evaluate(() => window.cotrackView.plotSeries()), 10);
    const text = await page.locator('#summaries').textContent();
    assert.match(text, /paper-kv0\.3/);
  });
  await check('hiding a run leaves the other', async () => {
    await page.click('label.run[data-run="0"] input');
    const d = await page.evaluate(() => window.cotrackView.drawn());
    assert.deepEqual(d.runs.map((r) => r.label), ['paper-kv0.3']);
    await page.click('label.run[data-run="0"] input');
  });
  if (opt.screenshot) {
    await page.evaluate(() => window.cotrackView.setTime(4.0));
    await page.setViewportSize({ width: 1200, height: 700 });
    await page.waitForTimeout(300);
    await page.evaluate(() => window.cotrackView.setTime(4.0));
    await page.screenshot({ path: opt.screenshot });
    console.log(`screenshot: ${opt.screenshot}`);
  }
  await page.close();
} finally {
  await overlay.stop();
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
