// The built page (CMake's web build, ${build}/web): every file index.html loads is there and
// local, and nothing in the bundle names a network address — the page fetches nothing but
// what `cotrack view` serves.
//   node check_bundle.mjs WEB_OUT
import { existsSync, readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';

const out = process.argv[2];
const fail = (why) => {
  console.error(`check_bundle: ${why}`);
  process.exit(1);
};
if (!out) fail('usage: node check_bundle.mjs WEB_OUT');
const html = readFileSync(join(out, 'index.html'), 'utf8');
const refs = [...html.matchAll(/\b(?:src|href)="([^"]*)"/g)].map((m) => m[1]).filter((r) => !r.startsWith('data:'));
for (const want of ['viewer.js', 'viewer.css']) if (!refs.includes(want)) fail(`index.html does not load ${want}`);
for (const ref of refs) {
  if (/^[a-z]+:|^\/\//i.test(ref)) fail(`index.html loads ${ref} from elsewhere`);
  const path = join(out, ref);
  if (!existsSync(path) || statSync(path).size === 0) fail(`index.html loads ${ref}, which is not built`);
}
for (const file of ['index.html', 'viewer.js', 'viewer.css']) {
  const text = readFileSync(join(out, file), 'utf8');
  const url = text.match(/(?:https?|wss?):\/\/[^\s"'`)]+/);
  if (url) fail(`${file} names a network address: ${url[0]}`);
  if (/@import\s+url\(|\bimportScripts\(/.test(text)) fail(`${file} imports at run time`);
}
const js = readFileSync(join(out, 'viewer.js'), 'utf8');
if (!js.includes('cotrackView')) fail('viewer.js does not define window.cotrackView');
if (!js.includes('uPlot') && !js.includes('uplot')) fail('viewer.js does not hold uPlot');
console.log(`check_bundle: ${refs.length} local files, no network address`);
