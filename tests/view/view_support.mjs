// Driving `cotrack view` and headless Chromium from Node, for the browser test and the
// viewer's bench: start the server on a free loopback port (killed by its pid), launch
// Debian's chromium through playwright-core with a fresh profile, collect what the page
// says went wrong (console errors, page errors, failed or off-machine requests).
import { spawn, spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';

export const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

/** playwright-core from web/node_modules (installed by the web build's npm ci). */
export function playwright(webSource) {
  return createRequire(resolve(webSource, 'package.json'))('playwright-core');
}

export function cotrack(cli, args, options = {}) {
  const r = spawnSync(cli, args, { encoding: 'utf8', maxBuffer: 1 << 26, ...options });
  if (r.status !== 0 && r.status !== 1) throw new Error(`cotrack ${args.join(' ')}: exit ${r.status}\n${r.stderr}`);
  return r;
}

/** Starts `cotrack view --port 0 DIR…`; resolves {url, stop} once it printed its URL. */
export function startView(cli, dirs, extra = []) {
  const child = spawn(cli, ['view', '--port', '0', ...extra, ...dirs], { stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '';
  let err = '';
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => {
      child.kill('SIGTERM');
      reject(new Error(`cotrack view printed no URL in 20 s\n${out}${err}`));
    }, 20000);
    child.stderr.on('data', (d) => (err += d));
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/(http:\/\/127\.0\.0\.1:\d+\/)/);
      if (m) {
        clearTimeout(timer);
        resolve({
          url: m[1],
          stderr: () => err,
          stop: () => new Promise((done) => {
            if (child.exitCode !== null) return done(child.exitCode);
            child.once('exit', (code) => done(code));
            child.kill('SIGTERM');
          }),
        });
      }
    });
    child.once('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`cotrack view exited ${code}\n${out}${err}`));
    });
  });
}

/** Chromium with a fresh profile; problems() lists what went wrong on its pages. */
export async function launchBrowser(webSource, executablePath = '/usr/bin/chromium') {
  const { chromium } = playwright(webSource);
  const profile = mkdtempSync(join(tmpdir(), 'cotrack-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath, headless: true, args: CHROMIUM_ARGS, viewport: { width: 1280, height: 800 },
  });
  const problems = [];
  const watch = (page) => {
    page.on('console', (m) => m.type() === 'error' && problems.push(`console: ${m.text()}`));
    page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
    page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText} (at ${new Date().toISOString()})`));
    page.on('request', (r) => {
      const u = new URL(r.url());
      if (u.protocol !== 'data:' && u.hostname !== '127.0.0.1') problems.push(`request off this machine: ${r.url()}`);
    });
  };
  context.on('page', watch);
  for (const p of context.pages()) watch(p);
  return {
    context,
    problems,
    newPage: async () => {
      const page = await context.newPage();
      return page;
    },
    close: async () => {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/** trajectory.csv / record.csv as a Map "t|robot" → [x, y, θ], numbers as Number() reads them. */
export function readPoses(path) {
  const lines = readFileSync(path, 'utf8').trim().split('\n');
  const head = lines[0].split(',');
  const [it, ir, ix, iy, ith] = ['t', 'robot', 'x', 'y', 'theta'].map((c) => head.indexOf(c));
  const poses = new Map();
  const times = [];
  for (let i = 1; i < lines.length; i++) {
    const f = lines[i].split(',');
    const t = Number(f[it]);
    if (times.length === 0 || times[times.length - 1] !== t) times.push(t);
    poses.set(`${t}|${Number(f[ir])}`, [Number(f[ix]), Number(f[iy]), Number(f[ith])]);
  }
  return { poses, times };
}
