// The viewer in a real browser: Debian's chromium, headless, driven by playwright-core (from
// tools/view's npm lock file). A short wine-glass run at beta = 1 is written as VTK frames,
// `softlab view` writes its page, and the page is opened from file://. Checked, each able to fail:
//   * the canvas is not blank (pixels unlike the background);
//   * the body's drawn box moves when the frame slider moves, and the body's pixels are there;
//   * the plot's cursor sits at each shown frame's time, moving right as the frames go on;
//   * colouring by pressure changes the body's pixels;
//   * the page logs no error.
// Screenshots of the first and last frame and of the pressure colouring are written as PNG. Then
// a 6,000-frame run of the same 1,986-point blob, written every 20 frames, is opened and its load
// time printed (measured, not asserted).
//
// usage: node viewer_browser_test.mjs SOFTLAB VIEW_DIR WORKDIR [--skip-load-time]
import { execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';

const [softlab, viewDir, work, option] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(viewDir), 'package.json'));
const { chromium } = require('playwright-core');

function fail(msg) {
  console.log(`FAIL: ${msg}`);
  process.exit(1);
}
function softlabRun(dir, frames, every) {
  fs.mkdirSync(dir, { recursive: true });
  execFileSync(softlab, ['run', 'wine_glass', '--frames', String(frames), '--every', String(every), '--format', 'vtp',
    '--frames-out', path.join(dir, 'frames'), '--csv', path.join(dir, 'wine_glass.csv'), '--set', 'beta=1'],
  { stdio: ['ignore', 'ignore', 'pipe'] });
  return execFileSync(softlab, ['view', path.join(dir, 'frames')], { encoding: 'utf8' }).trim();
}

// Pixels of the canvas unlike the background (0x1d2330), within a box of page pixels or the whole canvas.
async function drawnPixels(page, box) {
  return page.evaluate((b) => {
    const c = document.getElementById('canvas'), r = c.getBoundingClientRect(), s = c.width / r.width;
    const x0 = Math.max(0, Math.floor(((b ? b.x0 : r.left) - r.left) * s)), y0 = Math.max(0, Math.floor(((b ? b.y0 : r.top) - r.top) * s));
    const x1 = Math.min(c.width, Math.ceil(((b ? b.x1 : r.right) - r.left) * s)), y1 = Math.min(c.height, Math.ceil(((b ? b.y1 : r.bottom) - r.top) * s));
    const tmp = document.createElement('canvas');
    tmp.width = c.width; tmp.height = c.height;
    const g = tmp.getContext('2d');
    g.drawImage(c, 0, 0);
    const px = g.getImageData(0, 0, c.width, c.height).data;
    let drawn = 0, total = 0, sum = 0;
    for (let y = y0; y < y1; ++y) for (let x = x0; x < x1; ++x) {
      const i = 4 * (y * c.width + x);
      ++total;
      sum += px[i] * 3 + px[i + 1] * 5 + px[i + 2] * 7;
      if (Math.abs(px[i] - 0x1d) + Math.abs(px[i + 1] - 0x23) + Math.abs(px[i + 2] - 0x30) > 24) ++drawn;
    }
    return { drawn, total, sum };
  }, box);
}

// The body's pixels as a list of RGB triples, for comparing two colourings of the same frame.
async function bodyColours(page) {
  return page.evaluate(() => {
    const v = window.softlabViewer, b = v.bodyScreenBox(), c = document.getElementById('canvas');
    const r = c.getBoundingClientRect(), s = c.width / r.width;
    const tmp = document.createElement('canvas');
    tmp.width = c.width; tmp.height = c.height;
    const g = tmp.getContext('2d');
    g.drawImage(c, 0, 0);
    const x0 = Math.floor((b.x0 - r.left) * s), y0 = Math.floor((b.y0 - r.top) * s);
    return Array.from(g.getImageData(x0, y0, Math.ceil((b.x1 - b.x0) * s), Math.ceil((b.y1 - b.y0) * s)).data);
  });
}

async function open(browser, dir, errors) {
  const page = await browser.newPage({ viewport: { width: 1200, height: 900 } });
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
  await page.goto('file://' + path.resolve(dir, 'frames', 'index.html'));
  await page.waitForSelector('body[data-ready="1"]', { timeout: 60000 });
  return page;
}

async function checkShortRun(browser) {
  const dir = path.join(work, 'short');
  console.log(softlabRun(dir, 400, 20));
  const errors = [];
  const page = await open(browser, dir, errors);
  const v = await page.evaluate(() => ({ frames: window.softlabViewer.frameCount, colors: window.softlabViewer.colors }));
  if (v.frames !== 21) fail(`the page has ${v.frames} frames, the run wrote 21`);
  for (const c of ['|velocity|', 'density', 'pressure', 'contact'])
    if (!v.colors.includes(c)) fail(`no '${c}' to colour by (has ${v.colors.join(', ')})`);

  const all = await drawnPixels(page, null);
  if (all.drawn < 0.02 * all.total) fail(`the canvas is blank: ${all.drawn} of ${all.total} pixels drawn`);
  await page.screenshot({ path: path.join(work, 'viewer_frame_first.png') });
  const box0 = await page.evaluate(() => window.softlabViewer.bodyScreenBox());
  const in0 = await drawnPixels(page, box0);
  if (in0.drawn < 0.3 * in0.total) fail(`the body's box at frame 0 is mostly empty: ${in0.drawn} of ${in0.total}`);

  const cursors = [];
  for (const k of [0, 10, 20]) {
    await page.locator('#frame').fill(String(k));  // moves the slider as a person would, firing 'input'
    const got = await page.evaluate((f) => ({ at: window.softlabViewer.frame(), cursor: window.softlabViewer.plotCursor(),
      want: window.softlabViewer.expectedCursorLeft(f) }), k);
    if (got.at !== k) fail(`the slider at ${k} shows frame ${got.at}`);
    if (!got.cursor || Math.abs(got.cursor.left - got.want) > 0.5) fail(`frame ${k}: plot cursor at ${got.cursor && got.cursor.left}, the frame's time at ${got.want}`);
    cursors.push(got.cursor.left);
  }
  if (!(cursors[0] < cursors[1] && cursors[1] < cursors[2])) fail(`the plot cursor does not move right with the frames: ${cursors}`);

  const box1 = await page.evaluate(() => window.softlabViewer.bodyScreenBox());
  const moved = Math.hypot((box1.x0 + box1.x1 - box0.x0 - box0.x1) / 2, (box1.y0 + box1.y1 - box0.y0 - box0.y1) / 2);
  if (moved < 10) fail(`the body's drawn box moved ${moved.toFixed(1)} px between frames 0 and 20`);
  const in1 = await drawnPixels(page, box1);
  if (in1.drawn < 0.3 * in1.total) fail(`the body's box at frame 20 is mostly empty: ${in1.drawn} of ${in1.total}`);
  await page.screenshot({ path: path.join(work, 'viewer_frame_last.png') });

  await page.locator('#frame').fill('10');
  const plain = await bodyColours(page);
  await page.selectOption('#color', 'pressure');
  const coloured = await bodyColours(page);
  let changed = 0;
  for (let i = 0; i < plain.length; i += 4)
    if (Math.abs(plain[i] - coloured[i]) + Math.abs(plain[i + 1] - coloured[i + 1]) + Math.abs(plain[i + 2] - coloured[i + 2]) > 30) ++changed;
  if (changed < 0.1 * plain.length / 4) fail(`colouring by pressure changed ${changed} of ${plain.length / 4} body pixels`);
  await page.screenshot({ path: path.join(work, 'viewer_pressure.png') });
  if (errors.length) fail(`the page logged errors:\n  ${errors.join('\n  ')}`);
  await page.close();
  return { moved, changed };
}

async function loadTime(browser) {
  const dir = path.join(work, 'long');
  const line = softlabRun(dir, 6000, 20);
  const errors = [];
  const t0 = Date.now();
  const page = await open(browser, dir, errors);
  const ms = await page.evaluate(() => window.softlabViewer.loadMs);
  const frames = await page.evaluate(() => window.softlabViewer.frameCount);
  if (errors.length) fail(`the 6,000-frame page logged errors:\n  ${errors.join('\n  ')}`);
  await page.close();
  return { line, ms, frames, wall: Date.now() - t0 };
}

fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true,
  args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'] });
try {
  const s = await checkShortRun(browser);
  console.log(`screenshots: ${['viewer_frame_first.png', 'viewer_frame_last.png', 'viewer_pressure.png'].map((f) => path.join(work, f)).join(' ')}`);
  if (option === '--skip-load-time') {
    console.log('load: not measured (--skip-load-time: a sanitizer build)');
  } else {
    const l = await loadTime(browser);
    console.log(`load: ${l.line}; page ready ${l.ms.toFixed(0)} ms after navigation (${l.frames} frames; ${l.wall} ms with the browser's page set-up)`);
  }
  console.log(`pass: the viewer draws, scrubs (box moved ${s.moved.toFixed(0)} px), tracks the plot and colours by pressure (${s.changed} px changed)`);
} finally {
  await browser.close();
}
