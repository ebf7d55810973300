#!/usr/bin/env node
// A PNG screenshot of a built viewer page at one sample, in headless Chromium (the docs' images).
// usage: node viewer/screenshot.mjs PAGE_HTML OUT_PNG [--at FRACTION] [--size WxH]
//   --at    the sample, as a fraction of the run (default 0.5)
//   --size  the window in CSS pixels (default 960x680)
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import puppeteer from 'puppeteer-core';

const args = process.argv.slice(2);
const opt = (name, fallback) => {
  const i = args.indexOf(name);
  if (i < 0) return fallback;
  const v = args[i + 1];
  args.splice(i, 2);
  return v;
};
const at = Number(opt('--at', '0.5'));
const [width, height] = opt('--size', '960x680').split('x').map(Number);
const [pagePath, outPath] = args;
if (!pagePath || !outPath || !(at >= 0 && at <= 1) || !(width > 0 && height > 0)) {
  console.error('usage: screenshot.mjs PAGE_HTML OUT_PNG [--at FRACTION] [--size WxH]');
  process.exit(2);
}
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'eacik-viewer-chromium-'));
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  userDataDir: profile,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width, height, deviceScaleFactor: 1 });
  await page.goto(pathToFileURL(path.resolve(pagePath)).href, { waitUntil: 'load' });
  await page.waitForFunction(() => window.__viewer && window.__viewer.ready, { timeout: 20000 });
  await page.evaluate((f) => window.__viewer.setFrame(Math.round(f * (window.__viewer.frameCount - 1))), at);
  fs.writeFileSync(outPath, Buffer.from(await page.screenshot({ type: 'png' })));
  console.log(outPath);
} finally {
  await browser.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
