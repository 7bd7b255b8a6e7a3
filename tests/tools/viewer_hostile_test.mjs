// The viewer against a hostile data file, in a real browser (Debian's chromium, headless,
// driven by playwright-core from tools/view's lock file). A short run's frames are written as
// VTK, one array of every frame renamed to markup that runs a script when parsed as HTML, the
// page is written by `softlab view` and opened with #color=<that name>. Checked, each able to fail
// on a viewer that puts names in as HTML:
//   * no script from the data ran (window.__pwned unset, no dialog);
//   * the legend shows the name as text and holds no element but its colour bar;
//   * the colour selector lists the name as an option's text.
//
// usage: node viewer_hostile_test.mjs SOFTLAB VIEW_DIR WORKDIR
import { execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';

const [softlab, viewDir, work] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(viewDir), 'package.json'));
const { chromium } = require('playwright-core');

function fail(msg) {
  console.log(`FAIL: ${msg}`);
  process.exit(1);
}

// Neither a quote nor a '>' (the .vtp reader ends an attribute at one, an element at the other):
// parsed as HTML it is an <img> whose failed load runs its onerror.
const evil = '<img src=x onerror=window.__pwned=1 ';

fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const frames = path.join(work, 'frames');
execFileSync(softlab, ['run', 'default', '--frames', '20', '--every', '10', '--format', 'vtp', '--frames-out', frames,
  '--csv', path.join(work, 'run.csv')], { stdio: ['ignore', 'ignore', 'pipe'] });
let renamed = 0;
for (const f of fs.readdirSync(frames).filter((n) => /^frame_.*\.vtp$/.test(n))) {
  const file = path.join(frames, f);
  const bytes = fs.readFileSync(file, 'latin1');
  const out = bytes.replace('Name="pressure"', `Name="${evil}"`);
  if (out !== bytes) ++renamed;
  fs.writeFileSync(file, out, 'latin1');
}
if (renamed !== 3) fail(`renamed the pressure array in ${renamed} frames, not 3`);
execFileSync(softlab, ['view', frames], { stdio: ['ignore', 'ignore', 'pipe'] });

const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true,
  args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'] });
try {
  const page = await browser.newPage();
  let dialogs = 0;
  page.on('dialog', (d) => { ++dialogs; d.dismiss(); });
  await page.goto(`file://${path.resolve(frames, 'index.html')}#color=${encodeURIComponent(evil)}`);
  await page.waitForSelector('body[data-ready="1"]', { timeout: 60000 });
  await page.waitForTimeout(500);  // an <img src=x> fails to load at once; its onerror would have run
  const got = await page.evaluate(() => ({
    pwned: window.__pwned,
    legend: document.getElementById('legend').textContent,
    legendTags: [...document.getElementById('legend').querySelectorAll('*')].map((e) => e.tagName),
    images: document.querySelectorAll('img').length,
    options: [...document.getElementById('color').options].map((o) => o.textContent),
    colour: document.getElementById('color').value,
  }));
  if (got.pwned !== undefined || dialogs) fail(`a script from the data file ran (__pwned ${got.pwned}, ${dialogs} dialogs)`);
  if (got.colour !== evil) fail(`the page did not open coloured by the hostile name (colour '${got.colour}')`);
  if (!got.legend.startsWith(evil + ':')) fail(`the legend does not show the name as text: '${got.legend}'`);
  if (got.images || got.legendTags.join() !== 'DIV') fail(`markup from the data became elements: ${got.images} img, legend ${got.legendTags}`);
  if (!got.options.includes(evil)) fail(`the colour menu lacks the name as text: ${got.options}`);
  await page.close();
  console.log(`pass: a script in an array name is shown as text, never run (legend '${got.legend.slice(0, 60)}')`);
} finally {
  await browser.close();
}
