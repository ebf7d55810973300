#!/usr/bin/env node
// Opens a built viewer page in headless Chromium (the system's binary, through puppeteer-core)
// and checks what it draws, from screenshots: the robot and both hands' paths at two frames, that
// the posed model's tips sit on the run's actual hand positions, that the slider and the play
// button move the robot, that the page makes no request and logs no error. Screenshots go to
// OUT_DIR. Exit code 77 (skipped) when Chromium or puppeteer-core is missing.
//
// usage: node viewer/test/browser_test.mjs PAGE_HTML OUT_DIR
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';
import { pathToFileURL } from 'node:url';

const SKIP = 77;
const [pagePath, outDir] = process.argv.slice(2);
if (!pagePath || !outDir) {
  console.error('usage: browser_test.mjs PAGE_HTML OUT_DIR');
  process.exit(2);
}
// About 10 s on an idle machine; a shared, loaded one has taken 60 s (most of it loading
// puppeteer-core and starting Chromium). EACIK_VIEWER_TEST_LIMIT_MS overrides the limit.
const begin = Date.now();
const elapsed = () => `${((Date.now() - begin) / 1000).toFixed(1)} s`;
const limitMs = Number(process.env.EACIK_VIEWER_TEST_LIMIT_MS || 100000);
let browser = null;
let profile = null;
const watchdog = setTimeout(() => {
  console.log(`FAIL the browser test took longer than ${limitMs / 1000} s`);
  if (browser && browser.process()) browser.process().kill('SIGKILL');
  if (profile) fs.rmSync(profile, { recursive: true, force: true });
  process.exit(1);
}, limitMs);
const chromium = [process.env.CHROMIUM, '/usr/bin/chromium', '/usr/bin/chromium-browser']
  .find((p) => p && fs.existsSync(p));
if (!chromium) {
  console.log('viewer_browser: skipped: no Chromium (apt-get install chromium, or set CHROMIUM)');
  process.exit(SKIP);
}
let puppeteer;
try {
  puppeteer = (await import('puppeteer-core')).default;
} catch {
  console.log('viewer_browser: skipped: puppeteer-core not installed (scripts/setup.sh)');
  process.exit(SKIP);
}

// A decoded screenshot: 8-bit RGB(A), non-interlaced, as Chromium writes them.
function decodePng(buf) {
  let pos = 8;
  let width = 0;
  let height = 0;
  let channels = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos);
    const type = buf.toString('ascii', pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      const depth = data[8];
      const color = data[9];
      if (depth !== 8 || (color !== 2 && color !== 6) || data[12] !== 0) {
        throw new Error(`unsupported PNG (depth ${depth}, colour type ${color}, interlace ${data[12]})`);
      }
      channels = color === 6 ? 4 : 3;
    } else if (type === 'IDAT') {
      idat.push(data);
    }
    pos += 12 + len;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const px = Buffer.alloc(height * stride);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; ++x) {
      const a = x >= channels ? px[y * stride + x - channels] : 0;
      const b = y > 0 ? px[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? px[(y - 1) * stride + x - channels] : 0;
      let v = line[x];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c;
        const pa = Math.abs(p - a);
        const pb = Math.abs(p - b);
        const pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      px[y * stride + x] = v & 255;
    }
  }
  const rgb = (x, y) => {
    const i = (Math.round(y) * width + Math.round(x)) * channels;
    return [px[i], px[i + 1], px[i + 2]];
  };
  return { width, height, rgb };
}

const differs = (p, q, threshold = 40) =>
  Math.abs(p[0] - q[0]) + Math.abs(p[1] - q[1]) + Math.abs(p[2] - q[2]) > threshold;

// Pixels of the (2r+1)^2 square around (x, y) inside the image for which `test(x, y)` holds.
function countAround(img, x, y, r, test) {
  let hit = 0;
  let all = 0;
  for (let dy = -r; dy <= r; ++dy) {
    for (let dx = -r; dx <= r; ++dx) {
      const px = Math.round(x) + dx;
      const py = Math.round(y) + dy;
      if (px < 0 || py < 0 || px >= img.width || py >= img.height) continue;
      ++all;
      if (test(px, py)) ++hit;
    }
  }
  return { hit, all };
}

let failures = 0;
let passes = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (ok) ++passes; else ++failures;
}


fs.mkdirSync(outDir, { recursive: true });
profile = fs.mkdtempSync(path.join(os.tmpdir(), 'eacik-viewer-chromium-'));
browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  userDataDir: profile,
  args: [
    '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  ],
});
console.log(`Chromium started after ${elapsed()}`);
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1100, height: 760, deviceScaleFactor: 1 });
  const consoleErrors = [];
  const requests = [];
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(String(e)));
  const url = pathToFileURL(path.resolve(pagePath)).href;
  await page.setRequestInterception(true);
  page.on('request', (r) => {
    if (r.url() === url || /^(data|blob|about):/.test(r.url())) {
      r.continue();
    } else {
      requests.push(r.url());
      r.abort();
    }
  });
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.__viewer && window.__viewer.ready, { timeout: 20000 });
  console.log(`page ready after ${elapsed()}`);
  const n = await page.evaluate(() => window.__viewer.frameCount);
  const bg = await page.evaluate(() => window.__viewer.background);
  const background = [1, 3, 5].map((i) => parseInt(bg.slice(i, i + 2), 16));
  const shot = async (name) => {
    const png = Buffer.from(await page.screenshot({ type: 'png', optimizeForSpeed: true }));
    fs.writeFileSync(path.join(outDir, name), png);
    return decodePng(png);
  };
  check(n >= 10, `the run has ${n} samples`);

  // The robot and the hands at two frames: pixels near each hand differ from the background,
  // and the posed model's tip links sit where the run says the hands are.
  const frames = [Math.round(0.25 * (n - 1)), Math.round(0.75 * (n - 1))];
  for (const f of frames) {
    await page.evaluate((i) => window.__viewer.setFrame(i), f);
    const img = await shot(`viewer_frame_${f}.png`);
    const hands = await page.evaluate(() => window.__viewer.handScreenPositions());
    for (const h of ['left', 'right']) {
      for (const kind of ['actual', 'ref']) {
        const [x, y] = hands[h][kind];
        const c = countAround(img, x, y, 4, (px, py) => differs(img.rgb(px, py), background));
        check(c.all > 0 && c.hit >= 0.5 * c.all,
          `frame ${f}: ${h} ${kind} at (${x.toFixed(0)}, ${y.toFixed(0)}) drawn (${c.hit}/${c.all} px off the background)`);
      }
      const err = await page.evaluate((hand) => window.__viewer.tipError(hand), h);
      check(err < 1e-3, `frame ${f}: ${h} tip link of the posed URDF ${(err * 1e6).toFixed(1)} um from the run's actual hand`);
      const [tx, ty] = hands[h].tip;
      const [ax, ay] = hands[h].actual;
      check(Math.hypot(tx - ax, ty - ay) < 2, `frame ${f}: ${h} tip on screen within 2 px of the actual hand`);
    }
  }

  // Each path is drawn: hiding it changes the pixels along it (a path point may be hidden behind
  // the arm, so half of them suffice).
  await page.evaluate((i) => window.__viewer.setFrame(i), frames[0]);
  const full = await shot('viewer_paths.png');
  for (const h of ['left', 'right']) {
    for (const kind of ['ref', 'actual']) {
      const points = await page.evaluate((a, b) => window.__viewer.pathScreenPoints(a, b, 20), h, kind);
      await page.evaluate((a, b) => window.__viewer.setPathVisible(a, b, false), h, kind);
      const without = await shot(`viewer_without_${h}_${kind}.png`);
      await page.evaluate((a, b) => window.__viewer.setPathVisible(a, b, true), h, kind);
      const seen = points.filter(([x, y]) =>
        countAround(full, x, y, 4, (px, py) => differs(full.rgb(px, py), without.rgb(px, py))).hit > 0).length;
      check(seen >= points.length / 2, `${h} ${kind} path drawn at ${seen}/${points.length} of its points`);
    }
  }

  // The slider moves the robot: two positions of its thumb, by mouse clicks on the track.
  const track = await (await page.$('#slider')).boundingBox();
  const states = [];
  for (const [i, at] of [[0, 0.1], [1, 0.9]]) {
    await page.mouse.click(track.x + at * track.width, track.y + track.height / 2);
    await new Promise((r) => setTimeout(r, 100));
    states.push({
      frame: await page.evaluate(() => window.__viewer.frame()),
      joints: await page.evaluate(() => window.__viewer.jointState()),
      box: await page.evaluate(() => window.__viewer.robotScreenBox()),
      img: await shot(`viewer_slider_${i}.png`),
    });
  }
  check(Math.abs(states[0].frame - 0.1 * (n - 1)) < 0.05 * n && Math.abs(states[1].frame - 0.9 * (n - 1)) < 0.05 * n,
    `the slider set frames ${states[0].frame} and ${states[1].frame} of ${n - 1}`);
  const moved = Math.max(...Object.keys(states[0].joints).map((k) => Math.abs(states[0].joints[k] - states[1].joints[k])));
  check(moved > 1e-3, `the slider changed the joint state (largest change ${moved.toFixed(4)} rad)`);
  const [x0, y0, x1, y1] = [
    Math.max(0, Math.min(states[0].box[0], states[1].box[0])), Math.max(0, Math.min(states[0].box[1], states[1].box[1])),
    Math.min(states[0].img.width - 1, Math.max(states[0].box[2], states[1].box[2])),
    Math.min(states[0].img.height - 1, Math.max(states[0].box[3], states[1].box[3])),
  ];
  let changed = 0;
  for (let y = Math.ceil(y0); y <= y1; ++y) {
    for (let x = Math.ceil(x0); x <= x1; ++x) {
      if (differs(states[0].img.rgb(x, y), states[1].img.rgb(x, y))) ++changed;
    }
  }
  check(changed > 200, `the slider changed ${changed} px in the robot's screen box`);

  // Play advances the frame; pause stops it (at 0.1x, so that a slow machine stays inside the run).
  await page.evaluate(() => window.__viewer.setFrame(0));
  await page.select('#speed', '0.1');
  await page.click('#play');
  await new Promise((r) => setTimeout(r, 700));
  await page.click('#play');
  const played = await page.evaluate(() => window.__viewer.frame());
  await new Promise((r) => setTimeout(r, 300));
  const paused = await page.evaluate(() => window.__viewer.frame());
  check(played > 2 && played < n - 1 && paused === played, `play advanced to frame ${played.toFixed(1)}; pause held it`);

  check(requests.length === 0, `the page requested nothing${requests.length ? ': ' + requests.join(', ') : ''}`);
  check(consoleErrors.length === 0, `no console errors${consoleErrors.length ? ': ' + consoleErrors.join(' | ') : ''}`);
} catch (e) {
  check(false, `browser test aborted: ${e.stack || e}`);
} finally {
  await browser.close();
  fs.rmSync(profile, { recursive: true, force: true });
  clearTimeout(watchdog);
}
console.log(`viewer_browser: ${passes} passed, ${failures} failed in ${elapsed()} (screenshots in ${outDir})`);
process.exit(failures ? 1 : 0);
