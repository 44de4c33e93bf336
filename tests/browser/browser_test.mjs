// End-to-end check of the web build in headless Debian Chromium (WebGL2 on SwiftShader).
//
//   node tests/browser/browser_test.mjs http://127.0.0.1:PORT/
//
// Serves nothing itself: tests/e2e/browser.sh serves dist/ and passes the URL. Steps:
//  1. open the page at 1280×800, collect console messages and page errors;
//  2. wait (polling screenshots) until the canvas is non-blank and #loading_text is gone — the app
//     removes it once started (src/launch_web.rs `start`); fail at once on a panic, a page error, the
//     page's #panic_area becoming visible, or a start-up error written into #loading_text;
//  3. move the mouse along the drag path without the button (the control: what changes by itself,
//     e.g. a running simulation, and by hovering), then drag along the same path, and assert that
//     the drag changed clearly more pixels near the path than the control did;
//  4. save the screenshots into $SCREENSHOT_DIR (default target/e2e/);
//  5. open the page with a crafted share link (`#s1=` + base64url of
//     {"diagnostics":{"grid_per_axis":5000}}): no panic, the start-up notice names the field, and
//     the address bar has no fragment afterwards;
//  6. stage a crash report and press its "Clear saved settings and reload" button: the saved
//     settings and the fragment are gone and the app starts again.
//
// Environment (all optional):
//   SCREENSHOT_DIR         where the PNGs go (default target/e2e, relative to the working directory)
//   CHROMIUM               browser executable (default /usr/bin/chromium)
//   LOAD_TIMEOUT_MS        how long to wait for the first non-blank frame (default 180000)
//   DRAG_AT                drag start as fractions of the canvas "fx,fy" (default "0.5,0.5")
//   DRAG_BY                drag vector in CSS pixels "dx,dy" (default "200,0")
//   DRAG_STEPS             mouse-move steps of the drag (default 10)
//   DRAG_REGION            compared region as fractions of the canvas "x0,y0,x1,y1"
//                          (default: the drag path's bounding box ± DRAG_MARGIN px)
//   DRAG_MARGIN            see DRAG_REGION (default 150)
//   DRAG_CHECK             "0" = report the drag difference but do not assert it (default "1")
//   DRAG_MIN_CHANGED       pixels in the region the drag must change at least (default 500)
//   DRAG_IDLE_FACTOR       the drag must change > factor × what the control changed (default 1.5)
//   MIN_COLOURS            distinct colours a non-blank canvas has at least (default 8)
//   MIN_FOREGROUND_PIXELS  pixels that differ from the most common colour, at least (default 100)
//   PIXEL_TOLERANCE        per-channel difference below which two pixels count as equal (default 8)

import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';
import fs from 'node:fs';
import path from 'node:path';

class TestFailure extends Error {}

function fail(message) {
  throw new TestFailure(message);
}

const t0 = Date.now();
const env = process.env;
const url = process.argv[2] || env.APP_URL;
const screenshotDir = path.resolve(env.SCREENSHOT_DIR || 'target/e2e');
const executablePath = env.CHROMIUM || '/usr/bin/chromium';
const loadTimeoutMs = num('LOAD_TIMEOUT_MS', 180000);
const [dragFx, dragFy] = pair('DRAG_AT', '0.5,0.5');
const [dragDx, dragDy] = pair('DRAG_BY', '200,0');
const dragSteps = Math.max(1, Math.round(num('DRAG_STEPS', 10)));
const dragMargin = num('DRAG_MARGIN', 150);
const dragCheck = (env.DRAG_CHECK ?? '1') !== '0';
const dragMinChanged = num('DRAG_MIN_CHANGED', 500);
const dragIdleFactor = num('DRAG_IDLE_FACTOR', 1.5);
const minColours = num('MIN_COLOURS', 8);
const minForeground = num('MIN_FOREGROUND_PIXELS', 100);
const tolerance = num('PIXEL_TOLERANCE', 8);
const STEP_DELAY_MS = 30;
const SETTLE_MS = 1500;

function num(name, fallback) {
  const raw = env[name];
  if (raw === undefined || raw === '') return fallback;
  const value = Number(raw);
  if (!Number.isFinite(value)) fail(`environment variable ${name}=${raw} is not a number`);
  return value;
}

function pair(name, fallback) {
  const raw = env[name] || fallback;
  const parts = raw.split(',').map(Number);
  if (parts.length !== 2 || !parts.every(Number.isFinite)) {
    fail(`environment variable ${name}=${raw} must be two numbers "a,b"`);
  }
  return parts;
}

function log(message) {
  console.log(`[browser-test ${((Date.now() - t0) / 1000).toFixed(1)}s] ${message}`);
}

const consoleMessages = [];
const pageErrors = [];
let browser;
let page;


/** Decodes a PNG buffer into {width, height, data (RGBA)}. */
function decode(buffer) {
  return PNG.sync.read(buffer);
}

/** Distinct colours and the number of pixels that differ from the most common colour. */
function analyse(img) {
  const counts = new Map();
  const { data } = img;
  for (let i = 0; i < data.length; i += 4) {
    const key = (data[i] << 16) | (data[i + 1] << 8) | data[i + 2];
    counts.set(key, (counts.get(key) || 0) + 1);
  }
  let modeKey = 0;
  let modeCount = -1;
  for (const [key, count] of counts) {
    if (count > modeCount) {
      modeKey = key;
      modeCount = count;
    }
  }
  const mr = (modeKey >> 16) & 255, mg = (modeKey >> 8) & 255, mb = modeKey & 255;
  let foreground = 0;
  for (let i = 0; i < data.length; i += 4) {
    if (Math.abs(data[i] - mr) > tolerance || Math.abs(data[i + 1] - mg) > tolerance ||
        Math.abs(data[i + 2] - mb) > tolerance) {
      foreground += 1;
    }
  }
  const hex = '#' + modeKey.toString(16).padStart(6, '0');
  return { colours: counts.size, foreground, background: hex, pixels: data.length / 4 };
}

/** Pixels in `region` (canvas pixels, {x0, y0, x1, y1}) that differ by more than the tolerance. */
function changedPixels(a, b, region) {
  if (a.width !== b.width || a.height !== b.height) {
    fail(`screenshots have different sizes: ${a.width}×${a.height} vs ${b.width}×${b.height}`);
  }
  let changed = 0;
  for (let y = region.y0; y < region.y1; y += 1) {
    for (let x = region.x0; x < region.x1; x += 1) {
      const i = (y * a.width + x) * 4;
      if (Math.abs(a.data[i] - b.data[i]) > tolerance ||
          Math.abs(a.data[i + 1] - b.data[i + 1]) > tolerance ||
          Math.abs(a.data[i + 2] - b.data[i + 2]) > tolerance) {
        changed += 1;
      }
    }
  }
  return changed;
}

/** The compared region: DRAG_REGION (fractions), else the drag path's box ± DRAG_MARGIN px. */
function compareRegion(box, x0, y0) {
  const w = Math.round(box.width);
  const h = Math.round(box.height);
  const clamp = (v, hi) => Math.max(0, Math.min(hi, Math.round(v)));
  let r;
  if (env.DRAG_REGION) {
    const f = env.DRAG_REGION.split(',').map(Number);
    if (f.length !== 4 || !f.every(Number.isFinite)) {
      fail(`DRAG_REGION=${env.DRAG_REGION} must be four fractions "x0,y0,x1,y1"`);
    }
    r = { x0: f[0] * w, y0: f[1] * h, x1: f[2] * w, y1: f[3] * h };
  } else {
    const sx = x0 - box.x;
    const sy = y0 - box.y;
    r = {
      x0: Math.min(sx, sx + dragDx) - dragMargin, y0: Math.min(sy, sy + dragDy) - dragMargin,
      x1: Math.max(sx, sx + dragDx) + dragMargin, y1: Math.max(sy, sy + dragDy) + dragMargin,
    };
  }
  r = { x0: clamp(r.x0, w), y0: clamp(r.y0, h), x1: clamp(r.x1, w), y1: clamp(r.y1, h) };
  if (r.x1 - r.x0 < 1 || r.y1 - r.y0 < 1) fail(`the compared region is empty: ${JSON.stringify(r)}`);
  return r;
}

function sleep(ms) {
  return new Promise((resolve) => setTimeout(resolve, ms));
}

function save(name, buffer) {
  const file = path.join(screenshotDir, name);
  fs.writeFileSync(file, buffer);
  log(`saved ${file}`);
  return file;
}

/** Fails at once when the page reports a crash. */
async function checkForCrash() {
  const panics = consoleMessages.filter((m) => m.text.includes('panicked'));
  if (panics.length > 0) fail(`the app panicked:\n${panics.map((m) => m.text).join('\n')}`);
  if (pageErrors.length > 0) fail(`page error(s):\n${pageErrors.join('\n')}`);
  const state = await page.evaluate(() => {
    const panic = document.getElementById('panic_area');
    const loading = document.getElementById('loading_text');
    return {
      panicVisible: !!panic && !panic.hidden,
      panicText: panic ? panic.innerText : '',
      loadingPresent: !!loading && loading.isConnected && loading.offsetParent !== null,
      loadingText: loading ? loading.innerText.trim() : '',
    };
  });
  if (state.panicVisible) fail(`the page shows a crash report:\n${state.panicText}`);
  if (state.loadingPresent && state.loadingText && !/^Loading/i.test(state.loadingText)) {
    fail(`the app failed to start; #loading_text says:\n${state.loadingText}`);
  }
  return state;
}

async function canvasBox() {
  const canvas = await page.$('#the_canvas_id');
  if (!canvas) fail('the page has no <canvas id="the_canvas_id">');
  const box = await canvas.boundingBox();
  if (!box || box.width < 10 || box.height < 10) {
    fail(`the canvas is not visible or too small: ${JSON.stringify(box)}`);
  }
  return box;
}

async function canvasShot(box) {
  const buffer = await page.screenshot({
    clip: { x: box.x, y: box.y, width: box.width, height: box.height },
    animations: 'allow',
    caret: 'initial',
  });
  return { buffer, img: decode(buffer) };
}

/** Waits until the app draws a non-blank canvas and has removed #loading_text; returns the
 *  canvas box. Fails on a crash, or after LOAD_TIMEOUT_MS (saving the last frame as `timeoutShot`). */
async function waitForApp(timeoutShot) {
  const deadline = Date.now() + loadTimeoutMs;
  let box;
  let last;
  let lastState;
  while (Date.now() < deadline) {
    lastState = await checkForCrash();
    box = await canvasBox();
    last = await canvasShot(box);
    const stats = analyse(last.img);
    const nonBlank = stats.colours >= minColours && stats.foreground >= minForeground;
    if (nonBlank && !lastState.loadingPresent) {
      log(`canvas ${box.width}×${box.height} is non-blank: ${stats.colours} colours, ` +
          `${stats.foreground} foreground pixels on ${stats.background}`);
      return box;
    }
    await sleep(1000);
  }
  if (last) save(timeoutShot, last.buffer);
  const stats = last ? analyse(last.img) : null;
  fail(`no non-blank frame within ${loadTimeoutMs / 1000} s ` +
       `(#loading_text still shown: ${lastState?.loadingPresent}; last canvas: ${JSON.stringify(stats)})`);
}

/** base64url without padding, as the share links use. */
function base64url(text) {
  return Buffer.from(text, 'utf8').toString('base64').replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

/** 5. A crafted share link (a field over its limit): the app starts, says why the link was not
 *  used, and removes the fragment from the address bar. */
async function craftedLink() {
  const fragment = '#s1=' + base64url('{"diagnostics":{"grid_per_axis":5000}}');
  await page.goto('about:blank');
  const seen = consoleMessages.length;
  log(`opening ${url}${fragment}`);
  await page.goto(url + fragment, { waitUntil: 'load', timeout: 60000 });
  const box = await waitForApp('browser-link-timeout.png');
  await sleep(SETTLE_MS);
  await checkForCrash();
  const hash = await page.evaluate(() => window.location.hash);
  if (hash !== '') fail(`the address bar still has the link's fragment: ${hash}`);
  const notice = consoleMessages.slice(seen).find((m) => m.text.includes('the shared link was not used'));
  if (!notice) fail('no notice said why the crafted link was not used');
  if (!notice.text.includes('diagnostics.grid_per_axis')) fail(`the notice names no field: ${notice.text}`);
  log(`crafted link: no panic, fragment removed, notice: ${notice.text.slice(notice.text.indexOf('start-up notice'))}`);
  save('browser-crafted-link.png', (await canvasShot(box)).buffer);
}

/** 6. The crash report's button clears the saved settings and the fragment, and reloads. */
async function startAfreshButton() {
  await page.evaluate(() => {
    window.localStorage.setItem('app', '(saved by the test)');
    window.localStorage.setItem('rkhs-mrac.settings.json', '(saved by the test)');
    window.history.replaceState(null, '', window.location.pathname + '#s1=%25%25%25');
    window.rkhsMracShowPanic('The app panicked', 'a crash staged by the browser test');
  });
  const reloaded = page.waitForEvent('domcontentloaded', { timeout: 60000 });
  await page.click('#reset_button');
  await reloaded;
  const after = await page.evaluate(() => ({
    saved: window.localStorage.getItem('app') ?? window.localStorage.getItem('rkhs-mrac.settings.json'),
    hash: window.location.hash,
  }));
  // Read before the app starts again: the page's own script has removed the keys by then.
  if (after.saved !== null) fail(`the button left the saved settings: ${after.saved}`);
  if (after.hash !== '') fail(`the button left the fragment: ${after.hash}`);
  await waitForApp('browser-afresh-timeout.png');
  await checkForCrash();
  log('start-afresh button: settings and fragment cleared, the app started again');
}

async function main() {
  if (!url) fail('usage: node browser_test.mjs URL   (or set APP_URL)');
  if (!fs.existsSync(executablePath)) {
    fail(`no browser at ${executablePath} (install Debian's chromium, or set CHROMIUM)`);
  }
  fs.mkdirSync(screenshotDir, { recursive: true });

  browser = await chromium.launch({
    executablePath,
    headless: true,
    args: [
      '--no-sandbox',
      '--enable-unsafe-swiftshader',
      '--use-angle=swiftshader',
      '--ignore-gpu-blocklist',
      '--disable-quic',
      '--no-first-run',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
    ],
  });
  log(`browser ${browser.version()} (${executablePath})`);
  const context = await browser.newContext({
    viewport: { width: 1280, height: 800 },
    deviceScaleFactor: 1,
    colorScheme: 'light',
  });
  page = await context.newPage();
  page.on('console', (msg) => {
    const entry = { type: msg.type(), text: msg.text() };
    consoleMessages.push(entry);
    if (entry.type === 'error' || entry.type === 'warning' || entry.text.includes('panicked') ||
        entry.text.includes('frame stats')) {
      log(`console.${entry.type}: ${entry.text.slice(0, 2000)}`);
    }
  });
  page.on('pageerror', (error) => {
    const text = error.stack || String(error);
    if (/ResizeObserver loop/.test(text)) return; // benign layout notice, not a crash
    pageErrors.push(text);
    log(`page error: ${text}`);
  });
  page.on('requestfailed', (request) => {
    log(`request failed: ${request.url()} (${request.failure()?.errorText})`);
  });
  page.on('response', (response) => {
    if (response.status() >= 400) log(`HTTP ${response.status()} for ${response.url()}`);
  });
  page.on('crash', () => pageErrors.push('the page (renderer process) crashed'));

  log(`opening ${url}`);
  const response = await page.goto(url, { waitUntil: 'load', timeout: 60000 });
  if (!response || !response.ok()) fail(`GET ${url} answered ${response ? response.status() : 'nothing'}`);

  const gl = await page.evaluate(() => {
    const c = document.createElement('canvas');
    const ctx = c.getContext('webgl2');
    if (!ctx) return 'no WebGL2 context';
    const ext = ctx.getExtension('WEBGL_debug_renderer_info');
    return ext ? ctx.getParameter(ext.UNMASKED_RENDERER_WEBGL) : ctx.getParameter(ctx.RENDERER);
  });
  log(`WebGL2: ${gl}; WebGPU: ${await page.evaluate(() => 'gpu' in navigator)}`);

  // 2. Wait for the first non-blank frame.
  const box = await waitForApp('browser-timeout.png');

  // Let the first frames settle (fonts, layout).
  await sleep(SETTLE_MS);
  await checkForCrash();

  // 3. The drag, against a control: the same mouse path without the button pressed, which takes
  //    as long and shows what changes without a drag (a running simulation, hover effects).
  const x0 = box.x + box.width * dragFx;
  const y0 = box.y + box.height * dragFy;
  const path = [];
  for (let i = 1; i <= dragSteps; i += 1) {
    path.push([x0 + (dragDx * i) / dragSteps, y0 + (dragDy * i) / dragSteps]);
  }
  const region = compareRegion(box, x0, y0);
  log(`drag from (${x0.toFixed(0)}, ${y0.toFixed(0)}) by (${dragDx}, ${dragDy}) in ${dragSteps} steps; ` +
      `compared region x ${region.x0}..${region.x1}, y ${region.y0}..${region.y1} (canvas pixels)`);

  await page.mouse.move(x0, y0);
  await sleep(SETTLE_MS);
  const hoverStart = await canvasShot(box);
  let t = Date.now();
  for (const [x, y] of path) {
    await page.mouse.move(x, y);
    await sleep(STEP_DELAY_MS);
  }
  await sleep(SETTLE_MS);
  const hoverEnd = await canvasShot(box);
  const hoverMs = Date.now() - t;
  const idleChanged = changedPixels(hoverStart.img, hoverEnd.img, region);

  await page.mouse.move(x0, y0, { steps: 1 });
  await sleep(SETTLE_MS);
  await checkForCrash();
  const before = await canvasShot(box);
  save('browser-loaded.png', before.buffer);
  t = Date.now();
  await page.mouse.down();
  for (const [x, y] of path) {
    await page.mouse.move(x, y);
    await sleep(STEP_DELAY_MS);
  }
  await page.mouse.up();
  await sleep(SETTLE_MS);
  const after = await canvasShot(box);
  const dragMs = Date.now() - t;
  save('browser-after-drag.png', after.buffer);
  await checkForCrash();
  const stats = analyse(after.img);
  if (stats.colours < minColours || stats.foreground < minForeground) {
    fail(`the canvas went blank after the drag: ${JSON.stringify(stats)}`);
  }
  const dragChanged = changedPixels(before.img, after.img, region);
  const area = (region.x1 - region.x0) * (region.y1 - region.y0);
  log(`pixels changed in the region (${area} px): without the button ${idleChanged} ` +
      `(${(hoverMs / 1000).toFixed(1)} s), with the drag ${dragChanged} (${(dragMs / 1000).toFixed(1)} s)`);
  if (dragCheck) {
    if (dragChanged < dragMinChanged) {
      fail(`the drag changed only ${dragChanged} pixels (need ≥ ${dragMinChanged}); ` +
           'is a draggable view (the 3D view) under DRAG_AT?');
    }
    if (dragIdleFactor > 0 && dragChanged <= dragIdleFactor * idleChanged) {
      fail(`the drag changed ${dragChanged} pixels, not clearly more than the ${idleChanged} that ` +
           `changed when the mouse moved the same way without the button (factor ${dragIdleFactor})`);
    }
  } else {
    log('DRAG_CHECK=0: the drag difference is reported, not asserted');
  }

  await craftedLink();
  await startAfreshButton();

  // Final crash check: nothing may have panicked at any point.
  await checkForCrash();
  const warnings = consoleMessages.filter((m) => m.type === 'error');
  log(`${consoleMessages.length} console messages (${warnings.length} errors), no panic, no page error`);
}

let exitCode = 0;
try {
  await main();
  log('PASS');
} catch (error) {
  exitCode = 1;
  const message = error instanceof TestFailure ? error.message : (error.stack || String(error));
  console.error(`\nBROWSER TEST FAILED: ${message}\n`);
  if (consoleMessages.length > 0) {
    console.error(`last console messages (${consoleMessages.length} in all):`);
    for (const m of consoleMessages.slice(-40)) console.error(`  [${m.type}] ${m.text.slice(0, 1000)}`);
  }
  try {
    if (page) {
      fs.mkdirSync(screenshotDir, { recursive: true });
      save('browser-failure.png', await page.screenshot({ fullPage: false }));
    }
  } catch (_) {
    // the page may be gone; the message above is what matters
  }
} finally {
  if (browser) await browser.close().catch(() => {});
}
process.exit(exitCode);
