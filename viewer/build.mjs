#!/usr/bin/env node
// Builds the self-contained viewer page of one run (docs/viewer.md): three.js, urdf-loader and
// src/main.js bundled inline, with the run, the URDF text and its meshes embedded. The page
// fetches nothing.
//
// usage: node viewer/build.mjs RUN_JSON OUT_HTML [--package NAME=DIR]...
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));

function die(message) {
  console.error(`view: ${message}`);
  process.exit(1);
}

const args = process.argv.slice(2);
const packages = {};
const positional = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--package') {
    const m = /^([^=]+)=(.+)$/.exec(args[++i] || '');
    if (!m) die('--package needs NAME=DIR');
    packages[m[1]] = path.resolve(m[2]);
  } else {
    positional.push(args[i]);
  }
}
if (positional.length !== 2) die('usage: build.mjs RUN_JSON OUT_HTML [--package NAME=DIR]...');
const [runPath, outPath] = positional.map((p) => path.resolve(p));

let run;
try {
  run = JSON.parse(fs.readFileSync(runPath, 'utf8'));
} catch (e) {
  die(`cannot read the run file ${runPath}: ${e.message}`);
}
if (typeof run.urdf !== 'string') die(`${runPath}: "urdf" (the robot's URDF file) is missing`);
const urdfPath = path.resolve(path.dirname(runPath), run.urdf);
if (!fs.existsSync(urdfPath)) die(`${runPath}: the URDF ${urdfPath} does not exist`);
const urdf = fs.readFileSync(urdfPath, 'utf8');

// package://NAME/... : --package, then ROS_PACKAGE_PATH, then the URDF's ancestor folders.
function packageDir(name) {
  if (packages[name]) return packages[name];
  const roots = (process.env.ROS_PACKAGE_PATH || '').split(':').filter(Boolean);
  for (let d = path.dirname(urdfPath); ; d = path.dirname(d)) {
    if (path.basename(d) === name) return d;
    roots.push(d);
    if (path.dirname(d) === d) break;
  }
  for (const r of roots) {
    if (fs.existsSync(path.join(r, name))) return path.join(r, name);
  }
  return null;
}

const meshes = {};
for (const m of urdf.matchAll(/<mesh\b[^>]*\bfilename\s*=\s*["']([^"']+)["']/g)) {
  const name = m[1];
  if (name in meshes) continue;
  let file = null;
  const pkg = /^package:\/\/([^/]+)\/(.+)$/.exec(name);
  if (pkg) {
    const dir = packageDir(pkg[1]);
    if (dir) file = path.join(dir, pkg[2]);
  } else if (name.startsWith('file://')) {
    file = fileURLToPath(name);
  } else {
    file = path.resolve(path.dirname(urdfPath), name);
  }
  if (file && fs.existsSync(file)) {
    meshes[name] = fs.readFileSync(file).toString('base64');
  } else {
    console.error(`view: mesh ${name} not found${pkg ? ` (pass --package ${pkg[1]}=DIR)` : ''}:` +
      ' its link is drawn as a skeleton');
  }
}

let esbuild;
try {
  esbuild = await import('esbuild');
} catch {
  die(`the viewer's packages are not installed: run scripts/setup.sh (it runs npm ci in ${here})`);
}
const bundled = await esbuild.build({
  entryPoints: [path.join(here, 'src', 'main.js')],
  bundle: true,
  format: 'iife',
  minify: true,
  write: false,
  target: 'es2020',
  logLevel: 'error',
});
const script = bundled.outputFiles[0].text.replace(/<\/script/gi, '<\\/script');
const title = path.basename(path.dirname(runPath)) + '/' + path.basename(runPath);
// '<' escaped so that no text in the data can close the <script> element.
const data = JSON.stringify({ title, run, urdf, meshes }).replace(/</g, '\\u003c');
const escapeHtml = (s) => s.replace(/&/g, '&amp;').replace(/</g, '&lt;');
const page = fs.readFileSync(path.join(here, 'src', 'page.html'), 'utf8')
  .replace('%TITLE%', () => escapeHtml(`${title} — eacik viewer`))
  .replace('%DATA%', () => data)
  .replace('%SCRIPT%', () => script);
fs.mkdirSync(path.dirname(outPath), { recursive: true });
fs.writeFileSync(outPath, page);
console.log(outPath);
