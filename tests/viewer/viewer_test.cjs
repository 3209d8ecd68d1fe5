// The viewer's page in a real browser: a short simulated press (`palpate press`), its page (`palpate view`), and
// Debian's chromium, headless with WebGL through SwiftShader, driven by puppeteer-core (which never downloads a
// browser). Checks: the page is one file under 5 MB that fetches nothing, logs no console error and starts playing;
// the 3D canvas is not blank; scrubbing to the hold changes the rendered pixels and shows the hold; the normal
// force shown at the cursor is trace.csv's value at the cursor's time. Writes a screenshot (out/view.png; also to
// --screenshot PATH). Exit 0 pass, 1 fail, 77 skipped (no chromium).
//
//   node tests/viewer/viewer_test.cjs --palpate build/examples/palpate --chromium /usr/bin/chromium
//        --scenario tests/viewer/short_press.yaml --out /tmp/viewer [--screenshot docs/viewer.png] [--dir PRESS_DIR]
'use strict';
const { spawnSync } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');

function parseArgs(argv) {
  const a = {};
  for (let i = 0; i < argv.length; i += 2) {
    if (!argv[i].startsWith('--') || i + 1 >= argv.length) throw new Error(`bad argument '${argv[i]}'`);
    a[argv[i].slice(2)] = argv[i + 1];
  }
  return a;
}

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) ++failures;
}

function readTrace(file) {
  const lines = fs.readFileSync(file, 'utf8').trim().split('\n');
  const header = lines[0].split(',');
  return lines.slice(1).map((l) => {
    const cells = l.split(',');
    const row = {};
    header.forEach((h, i) => { row[h] = Number(cells[i]); });
    return row;
  });
}

function run(cmd, args) {
  const r = spawnSync(cmd, args, { encoding: 'utf8' });
  process.stdout.write(r.stdout || '');
  process.stderr.write(r.stderr || '');
  if (r.status !== 0) throw new Error(`${cmd} ${args.join(' ')} exited with ${r.status}`);
}

// The canvas's pixels read back in the page (the renderer keeps its drawing buffer): the share of pixels that differ
// from the views' clear colours, the number of distinct colours, and the pixels themselves subsampled for comparisons.
async function canvasPixels(page) {
  return page.evaluate(() => {
    const c = document.getElementById('view3d');
    const tmp = document.createElement('canvas');
    tmp.width = c.width; tmp.height = c.height;
    const g = tmp.getContext('2d');
    g.drawImage(c, 0, 0);
    const px = g.getImageData(0, 0, tmp.width, tmp.height).data;
    let lit = 0;
    const colours = new Set();
    const sample = [];
    for (let i = 0; i < px.length; i += 4) {
      // Neither view's clear colour (the arm's 0x12161c, the close-up's 0x1a2029): something was drawn there.
      const clearMain = Math.abs(px[i] - 0x12) + Math.abs(px[i + 1] - 0x16) + Math.abs(px[i + 2] - 0x1c) < 6;
      const clearClose = Math.abs(px[i] - 0x1a) + Math.abs(px[i + 1] - 0x20) + Math.abs(px[i + 2] - 0x29) < 6;
      if (!clearMain && !clearClose) ++lit;
      if ((i / 4) % 7 !== 0) continue;
      colours.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
      sample.push(px[i], px[i + 1], px[i + 2]);
    }
    return { width: tmp.width, height: tmp.height, lit: lit / (px.length / 4), colours: colours.size, sample };
  });
}

async function setFrame(page, frame) {
  await page.evaluate((f) => {
    const s = document.getElementById('timeline');
    s.value = String(f);
    s.dispatchEvent(new Event('input', { bubbles: true }));
  }, frame);
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}

async function main() {
  const a = parseArgs(process.argv.slice(2));
  if (!a.chromium || !fs.existsSync(a.chromium)) {
    console.log(`skipped: no chromium ('${a.chromium || ''}'); apt-get install chromium`);
    process.exit(77);
  }
  const puppeteer = require('puppeteer-core');
  fs.mkdirSync(a.out, { recursive: true });
  let dir = a.dir;
  if (!dir) {
    dir = path.join(a.out, 'press');
    fs.rmSync(dir, { recursive: true, force: true });
    run(a.palpate, ['press', '--scenario', a.scenario, '--out', dir]);
  }
  const html = path.join(a.out, 'view.html');
  run(a.palpate, ['view', dir, '--out', html]);
  const size = fs.statSync(html).size;
  check(size < 5e6, `the page is ${(size / 1e6).toFixed(2)} MB (< 5 MB)`);
  const text = fs.readFileSync(html, 'utf8');
  check(!/<script[^>]+src=/i.test(text) && !/<link[^>]+stylesheet/i.test(text), 'no <script src> or <link stylesheet>');
  const trace = readTrace(path.join(dir, 'trace.csv'));

  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'palpate-viewer-chromium-'));
  const browser = await puppeteer.launch({
    executablePath: a.chromium,
    headless: true,
    args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--no-sandbox', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', '--no-first-run', `--user-data-dir=${profile}`,
           '--window-size=1500,1000'],
    defaultViewport: { width: 1500, height: 1000 },
  });
  try {
    const page = await browser.newPage();
    const errors = [], fetched = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(String(e)));
    page.on('request', (r) => { if (!/^(file|data|blob):/.test(r.url())) fetched.push(r.url()); });
    await page.goto('file://' + path.resolve(html), { waitUntil: 'load' });
    await page.waitForFunction(() => window.palpateViewer && window.palpateViewer.ready, { timeout: 30000 });
    // Playing: the frame advances by itself (SwiftShader renders a frame in a few hundred ms: allow 20 s).
    const f0 = await page.evaluate(() => window.palpateViewer.frame());
    let f1 = f0;
    for (let k = 0; k < 40 && f1 <= f0; ++k) {
      await new Promise((r) => setTimeout(r, 500));
      f1 = await page.evaluate(() => window.palpateViewer.frame());
    }
    check(f1 > f0 && (await page.evaluate(() => window.palpateViewer.playing())), `plays on open (frame ${f0} -> ${f1})`);
    await page.click('#play');
    check(!(await page.evaluate(() => window.palpateViewer.playing())), 'the button pauses');

    await setFrame(page, 0);
    const start = await canvasPixels(page);
    check(start.lit > 0.2 && start.colours > 200,
          `the 3D canvas is not blank (${(100 * start.lit).toFixed(1)}% of ${start.width} x ${start.height} drawn, ` +
          `${start.colours} colours)`);
    const phases = await page.evaluate(() => window.palpateViewer.phases);
    const hold = phases.map((p, i) => (p === 'hold' ? i : -1)).filter((i) => i >= 0);
    check(hold.length > 0, `the trace has a hold (${hold.length} frames)`);
    const mid = hold[Math.floor(hold.length / 2)];
    await setFrame(page, mid);
    const held = await canvasPixels(page);
    let changed = 0;
    for (let i = 0; i < held.sample.length; i += 3)
      if (Math.abs(held.sample[i] - start.sample[i]) + Math.abs(held.sample[i + 1] - start.sample[i + 1]) +
          Math.abs(held.sample[i + 2] - start.sample[i + 2]) > 30) ++changed;
    const share = changed / (held.sample.length / 3);
    check(share > 0.005, `scrubbing to the hold changes the rendered pixels (${(100 * share).toFixed(2)}% changed)`);
    const phase = await page.$eval('#phase', (e) => e.textContent);
    check(phase === 'hold', `the phase shown at the hold is '${phase}'`);

    // The force at the cursor against trace.csv at the cursor's time.
    const shown = await page.evaluate(() => ({
      t: Number(document.getElementById('readout-t').dataset.value),
      F: Number(document.getElementById('readout-F_true').dataset.value),
      text: document.getElementById('readout-F_true').textContent,
      Fest: Number(document.getElementById('readout-F_est').dataset.value),
    }));
    const row = trace.reduce((best, r) => (Math.abs(r.t_s - shown.t) < Math.abs(best.t_s - shown.t) ? r : best));
    check(Math.abs(row.t_s - shown.t) < 1e-6, `the cursor's time ${shown.t} s is a row of trace.csv (${row.t_s})`);
    check(Math.abs(row.F_normal_true - shown.F) < 1e-5 && shown.text === row.F_normal_true.toFixed(3),
          `the true normal force shown, ${shown.text} N (${shown.F}), is trace.csv's ${row.F_normal_true} at t = ${row.t_s}`);
    check(Math.abs(row.F_est_Pz - shown.Fest) < 1e-5,
          `the estimated force shown, ${shown.Fest} N, is trace.csv's F_est_Pz ${row.F_est_Pz}`);
    check(row.F_normal_true > 1.0, `the hold presses (${row.F_normal_true} N true)`);

    // The viewer itself: the header, the views and plots, the timeline (not the notes below).
    const bottom = await page.$eval('footer', (e) => e.getBoundingClientRect().bottom);
    const clip = { x: 0, y: 0, width: 1500, height: Math.ceil(bottom) };
    await page.screenshot({ path: path.join(a.out, 'view.png'), clip });
    if (a.screenshot) await page.screenshot({ path: a.screenshot, clip });
    check(errors.length === 0, `no console error${errors.length ? ': ' + errors.join(' | ') : ''}`);
    check(fetched.length === 0, `nothing fetched from outside the file${fetched.length ? ': ' + fetched.join(' ') : ''}`);
  } finally {
    await browser.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
  console.log(failures ? `${failures} check(s) failed` : 'all checks passed');
  process.exit(failures ? 1 : 0);
}

main().catch((e) => { console.error(e); process.exit(1); });
