// Shared helpers for the end-to-end tests: a static server for the release
// build in dist/, and Debian's Chromium launched headless with the flags this
// machine needs (root, closed network, fresh profile).
import { createServer } from 'node:http';
import { readFile, mkdtemp, mkdir } from 'node:fs/promises';
import { readFileSync, existsSync, mkdtempSync, writeFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { extname, join, normalize } from 'node:path';
import { tmpdir } from 'node:os';
import { chromium } from 'playwright-core';
import { before, after } from 'node:test';

export const ROOT = new URL('../../', import.meta.url).pathname;
export const DIST = join(ROOT, 'dist');
/** Screenshots go here; the folder is git-ignored. */
export const OUTPUT = join(ROOT, 'test-output');

const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript',
  '.mjs': 'text/javascript',
  '.wasm': 'application/wasm',
  '.css': 'text/css',
  '.json': 'application/json',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
  '.webmanifest': 'application/manifest+json',
};

/**
 * Serves dist/ (or another build folder) on a free loopback port, under
 * `prefix` (a site's sub-path, `/` by default: nothing is served outside
 * it); resolves to { url, close, requests } (every path asked for).
 */
export async function serveDist(root = DIST, prefix = '/') {
  const requests = [];
  const server = createServer(async (req, res) => {
    const asked = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    requests.push(asked);
    if (!asked.startsWith(prefix)) {
      res.writeHead(404).end('not found');
      return;
    }
    const path = normalize('/' + asked.slice(prefix.length));
    const file = join(root, path.endsWith('/') ? join(path, 'index.html') : path);
    if (!file.startsWith(root)) {
      res.writeHead(403).end();
      return;
    }
    try {
      const body = await readFile(file);
      res.writeHead(200, { 'content-type': MIME[extname(file)] ?? 'application/octet-stream' });
      res.end(body);
    } catch {
      res.writeHead(404).end('not found');
    }
  });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  const { port } = server.address();
  return { url: `http://127.0.0.1:${port}${prefix}`, requests, close: () => new Promise((r) => server.close(r)) };
}

/** Launches headless Chromium with a fresh, throw-away profile. */
export async function launchBrowser() {
  const userDataDir = await mkdtemp(join(tmpdir(), 'jointlab-chromium-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: [
      '--no-sandbox',
      '--disable-gpu',
      '--disable-dev-shm-usage',
      '--disable-quic',
      '--no-first-run',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
    ],
  });
  return context;
}

export async function screenshot(page, name) {
  await mkdir(OUTPUT, { recursive: true });
  const path = join(OUTPUT, `${name}.png`);
  await page.screenshot({ path, fullPage: true });
  return path;
}

/** Runs the native `jointlab` command (release build if there is one). */
export function jointlab(...args) {
  const release = join(ROOT, 'target/release/jointlab');
  const binary = existsSync(release) ? release : join(ROOT, 'target/debug/jointlab');
  return execFileSync(binary, args, { encoding: 'utf8', maxBuffer: 1 << 28 });
}

/** A sensor's 16-bit millisecond counter at `ms`, wrapped as the firmware's does. */
export const wrap16 = (ms) => ((((ms + 32768) % 65536) + 65536) % 65536) - 32768;

/** A Recording CSV's raw dongle lines with their pace: [[offset_ms, "line\r\n"], ...]. */
export function replayOf(recordingPath) {
  const rows = readFileSync(recordingPath, 'utf8')
    .split('\n')
    .filter((l) => l && !l.startsWith('#') && !l.startsWith('host_ms'));
  const first = parseFloat(rows[0]);
  return rows.map((row) => {
    const comma = row.indexOf(',');
    return [parseFloat(row.slice(0, comma)) - first, row.slice(comma + 1) + '\r\n'];
  });
}

/** CRC-16/CCITT-FALSE (CRC-16/IBM-3740), as `crates/protocol/src/radio.rs` computes it. */
function crc16(bytes) {
  let crc = 0xffff;
  for (const byte of bytes) {
    crc ^= byte << 8;
    for (let bit = 0; bit < 8; bit += 1) crc = crc & 0x8000 ? ((crc << 1) ^ 0x1021) & 0xffff : (crc << 1) & 0xffff;
  }
  return crc;
}

/**
 * `replay`'s v1 packet lines as the project's dongle prints them in v2
 * (`docs/formats.md`): each sensor's lines numbered from 0, and
 * `statusOf(sensor, offsetMs)` -> `{ battery, flags }` (battery 255:
 * unknown); other lines as they are.
 */
export function asV2(replay, statusOf) {
  const sequence = {};
  return replay.map(([offset, line]) => {
    const fields = line.trim().split(',');
    if (fields.length !== 11 || !fields.every((f) => /^-?\d+$/.test(f))) return [offset, line];
    const [sensor, ...values] = fields.map(Number);
    const seq = sequence[sensor] ?? 0;
    sequence[sensor] = (seq + 1) & 0xffff;
    const { battery, flags } = statusOf(fields[0], offset);
    const bytes = new Uint8Array(28);
    const view = new DataView(bytes.buffer);
    bytes[0] = 0xa2;
    bytes[1] = sensor;
    view.setUint16(2, seq, true);
    values.forEach((v, k) => view.setInt16(4 + 2 * k, v, true));
    bytes[24] = battery;
    bytes[25] = flags;
    const crc = crc16(bytes.subarray(0, 26)).toString(16).toUpperCase().padStart(4, '0');
    return [offset, `v2,${fields[0]},${seq},${values.join(',')},${battery},${flags},${crc}\r\n`];
  });
}

/**
 * `replay`, one simulated pair (sensors 11 and 12), as `pairs` pairs: the
 * same lines again as 21 and 22, 31 and 32, ..., pair k (from 1) delayed by
 * `firstMs + (k - 1) * spacingMs`; in time order.
 */
export function asSensorPairs(replay, pairs, spacingMs, firstMs = 0) {
  const lines = [];
  for (const [offset, line] of replay) {
    for (let pair = 1; pair <= pairs; pair += 1) {
      lines.push([offset + firstMs + (pair - 1) * spacingMs, line.replace(/^1([12]),/, `${pair}$1,`)]);
    }
  }
  return lines.sort((a, b) => a[0] - b[0]);
}

/** An init script: every long task's duration, ms, in `window.__longTasks`. */
export function recordLongTasks() {
  window.__longTasks = [];
  new PerformanceObserver((list) => {
    for (const e of list.getEntries()) window.__longTasks.push(e.duration);
  }).observe({ type: 'longtask', buffered: true });
}

const fakeSerialSource = readFileSync(new URL('./fake-serial.js', import.meta.url), 'utf8');

/**
 * `lines` as the fake port's replay, packed: the lines' bytes, each line's
 * end and its offset (ms), each base64. Handed to the page through a
 * binding, not written into an init script: a script's source stays in the
 * page's heap for good, and a replay of minutes (tens of MB as text) there
 * made every memory-reducing garbage collection of the page mark and move
 * it: 32 ms for 100 s of eight sensors, 146 ms for 500 s, on an empty page.
 */
function packReplay(lines) {
  const text = Buffer.from(lines.map((l) => l[1]).join(''), 'latin1');
  const offsets = new Float64Array(lines.length);
  const ends = new Uint32Array(lines.length);
  let end = 0;
  lines.forEach(([offset, line], i) => {
    offsets[i] = offset;
    end += line.length; // latin1: a byte per character
    ends[i] = end;
  });
  const base64 = (typed) => Buffer.from(typed.buffer, typed.byteOffset, typed.byteLength).toString('base64');
  return { bytes: text.toString('base64'), ends: base64(ends), offsets: base64(offsets) };
}

/** A new page whose navigator.serial is the stand-in of fake-serial.js, replaying `lines`. */
export async function pageWithFakeSerial(context, lines, extraInit, errors = {}) {
  const page = await context.newPage();
  const packed = packReplay(lines);
  await page.exposeBinding('__fakeSerialReplay', () => packed);
  await page.addInitScript(({ source, errors }) => {
    (0, eval)(source);
    window.__installFakeSerial(errors);
  }, { source: fakeSerialSource, errors });
  if (extraInit) await page.addInitScript(extraInit);
  return page;
}

/**
 * Serves dist/ and launches Chromium before the file's tests, closes both
 * after; returns the object that holds them (`server`, `context`).
 */
export function useServedApp() {
  const env = {};
  before(async () => {
    env.server = await serveDist();
    env.context = await launchBrowser();
  });
  after(async () => {
    await env.context?.close();
    await env.server?.close();
  });
  return env;
}

/** Creates a patient on the Patients page (it becomes the selected one). */
export async function createPatient(page, code, name, side) {
  await page.getByTestId('nav-patients').click();
  await page.getByTestId('patient-new').click();
  await page.getByTestId('patient-code').fill(code);
  if (name) await page.getByTestId('patient-name').fill(name);
  if (side) await page.getByTestId('patient-side').selectOption(side);
  await page.getByTestId('patient-save').click();
  await page.getByTestId('patient-code-text').filter({ hasText: code }).first().waitFor();
}

/** Chooses on the Live page the patient the next trial is for (the app never chooses one itself). */
export async function chooseRecordPatient(page, code) {
  await page.getByTestId('nav-live').click();
  await page.getByTestId('record-patient').selectOption({ label: code });
}

/** Opens the Trials page on the patient with this code. */
export async function openTrials(page, code) {
  await page.getByTestId('nav-trials').click();
  await page.getByTestId('trials-patient').selectOption({ label: code });
  await page.getByTestId('trial-list').waitFor();
}

/** Clicks an export button and returns the downloaded file's name and text. */
/** The URLs this page has fetched since it loaded (its resource timing). */
export async function fetchedByPage(page) {
  return page.evaluate(() => performance.getEntriesByType('resource').map((e) => e.name));
}

export async function download(page, locator) {
  const [file] = await Promise.all([page.waitForEvent('download'), locator.click()]);
  const path = await file.path();
  return { name: file.suggestedFilename(), text: readFileSync(path, 'utf8'), path };
}

/** Starts the built-in simulated sensors and waits for both to be online. */
export async function startDemo(page) {
  await page.getByTestId('nav-live').click();
  await page.getByTestId('demo').click();
  await page.waitForSelector('[data-testid="sensor-status-12"][data-state="online"]', { timeout: 10000 });
}

/** Serves one empty page of its own origin (no app, no service worker). */
export async function serveEmptyPage() {
  const root = mkdtempSync(join(tmpdir(), 'jointlab-empty-'));
  writeFileSync(join(root, 'index.html'), '<!doctype html><html lang="en"><title>empty</title><p>empty</p></html>');
  return serveDist(root);
}

/** Opens the page's (fake) port and reads it with a few lines of JavaScript, counting bytes in `window.__bytes`. */
export async function readPortInPage(page) {
  await page.evaluate(async () => {
    const port = await navigator.serial.requestPort();
    await port.open({ baudRate: 500000 });
    const reader = port.readable.getReader();
    window.__bytes = 0;
    (async () => {
      for (;;) {
        const { value, done } = await reader.read();
        if (done) break;
        window.__bytes += value.length;
      }
    })();
  });
}

/**
 * What the test harness and the browser cost on their own: the same replay
 * through the same fake port for `seconds`, read by [`readPortInPage`] on
 * an empty page, with JointLab not running. Resolves to `{ tasks, busy_percent }`:
 * the long tasks' durations (ms) and the main thread's busy share over
 * those seconds. The live view's own figures can only be judged against these.
 */
export async function harnessFloor(context, lines, seconds) {
  const server = await serveEmptyPage();
  const page = await pageWithFakeSerial(context, lines, recordLongTasks);
  try {
    await page.goto(server.url);
    await readPortInPage(page);
    await page.waitForTimeout(2000);
    const cdp = await context.newCDPSession(page);
    await cdp.send('Performance.enable');
    const busy = async () => Object.fromEntries((await cdp.send('Performance.getMetrics')).metrics.map((x) => [x.name, x.value])).TaskDuration;
    const before = await page.evaluate(() => window.__longTasks.length);
    const [start, wallStart] = [await busy(), Date.now()];
    await page.waitForTimeout(seconds * 1000);
    const [end, wallEnd] = [await busy(), Date.now()];
    const tasks = await page.evaluate((n) => window.__longTasks.slice(n), before);
    if ((await page.evaluate(() => window.__bytes)) === 0) throw new Error('the empty page read nothing from the fake port');
    return { tasks, busy_percent: (100 * (end - start) * 1000) / (wallEnd - wallStart) };
  } finally {
    await page.close();
    await server.close();
  }
}
