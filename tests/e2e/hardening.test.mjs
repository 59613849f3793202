// Offline-first and hardened, in a real browser: installable (manifest,
// icons, service worker), loads and records with the network gone, makes no
// request but for its own files, survives a full storage, two tabs, a
// stream of random bytes and eight sensors for five minutes, and passes an
// accessibility audit (axe-core).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, mkdtempSync, writeFileSync, mkdirSync, cpSync } from 'node:fs';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
import { createRequire } from 'node:module';
import { useServedApp, screenshot, jointlab, replayOf, asSensorPairs, pageWithFakeSerial, recordLongTasks, OUTPUT, DIST, serveDist, createPatient, chooseRecordPatient, startDemo } from './support.mjs';

const app = useServedApp();
const work = mkdtempSync(join(tmpdir(), 'jointlab-hard-'));
const require = createRequire(import.meta.url);
const axeSource = readFileSync(require.resolve('axe-core/axe.min.js'), 'utf8');
const STRESS_S = Number(process.env.STRESS_SECONDS ?? 300);

test('installable, works with the network gone, and asks for nothing but its own files', async () => {
  const page = await app.context.newPage();
  const requests = [];
  const violations = [];
  page.on('request', (r) => requests.push(r.url()));
  page.on('console', (m) => { if (/Content Security Policy/.test(m.text())) violations.push(m.text()); });
  await page.goto(app.server.url);
  const manifest = await (await page.request.get(new URL('manifest.webmanifest', app.server.url).href)).json();
  assert.equal(manifest.display, 'standalone');
  assert.ok(manifest.start_url && manifest.name);
  assert.deepEqual(manifest.icons.map((i) => i.sizes).sort(), ['192x192', '512x512']);
  const csp = await page.locator('meta[http-equiv="Content-Security-Policy"]').getAttribute('content');
  assert.match(csp, /default-src 'self'/);
  assert.ok(!/unsafe-inline|https?:/.test(csp), 'no inline scripts or styles, no other origin');
  await page.evaluate(() => navigator.serviceWorker.ready);
  await page.reload(); // now controlled by the service worker

  // A full session: demo, record, export.
  await createPatient(page, 'CP-NET');
  await chooseRecordPatient(page, 'CP-NET');
  await startDemo(page);
  await page.getByTestId('record').click();
  await page.waitForTimeout(3000);
  await page.getByTestId('stop').click();
  await page.getByTestId('record-message').filter({ hasText: 'saved' }).waitFor({ timeout: 10000 });
  await page.getByTestId('nav-trials').click();
  const [download] = await Promise.all([page.waitForEvent('download'), page.getByTestId('export-csv').first().click()]);
  await download.path();
  // The bundle out and back in, and a backup out and back in (encrypted).
  const [zip] = await Promise.all([page.waitForEvent('download'), page.getByTestId('export-zip').click()]);
  await page.getByTestId('nav-patients').click();
  await page.getByTestId('bundle-import').setInputFiles(await zip.path());
  await page.getByTestId('study-message').filter({ hasText: 'trials imported' }).waitFor({ timeout: 20000 });
  await page.getByTestId('nav-settings').click();
  await page.getByTestId('backup-passphrase').fill('audit');
  const [backup] = await Promise.all([page.waitForEvent('download'), page.getByTestId('backup-write').click()]);
  await page.getByTestId('restore-file').setInputFiles(await backup.path());
  await page.getByTestId('restore-passphrase').fill('audit');
  await page.getByTestId('restore-start').click();
  await page.getByTestId('restore-message').filter({ hasText: 'Restored' }).waitFor({ timeout: 20000 });
  await page.getByTestId('nav-trials').click();
  const origin = new URL(app.server.url).origin;
  const foreign = requests.filter((u) => !u.startsWith(origin) && !u.startsWith('blob:') && !u.startsWith('data:'));
  assert.deepEqual(foreign, [], 'no request leaves the app origin');
  assert.deepEqual(violations, [], 'the policy is never violated');
  const own = requests.filter((u) => u.startsWith(origin)).map((u) => new URL(u).pathname);
  // The build's own files; wasm-bindgen's JS snippets sit under snippets/.
  const staticFile = /^\/($|index\.html$|(snippets\/[\w.\/-]+\/)?[\w.-]+\.(js|wasm|css|png|webmanifest)$)/;
  assert.deepEqual(own.filter((p) => !staticFile.test(p)), [], `only static files: ${own}`);

  // Offline: reload with the network gone; the app loads and records.
  await app.context.setOffline(true);
  try {
    await page.reload();
    await page.getByTestId('app-title').waitFor({ timeout: 10000 });
    // The page's own address comes back offline too.
    assert.equal(new URL(page.url()).hash, '#/trials');
    await page.getByTestId('page-trials').waitFor({ timeout: 5000 });
    await startDemo(page);
    // After a reload no patient is chosen: the user chooses again.
    await chooseRecordPatient(page, 'CP-NET');
    await page.getByTestId('record').click();
    await page.waitForTimeout(2000);
    await page.getByTestId('stop').click();
    await page.getByTestId('record-message').filter({ hasText: 'saved' }).waitFor({ timeout: 10000 });
  } finally {
    await app.context.setOffline(false);
  }
  await page.close();
});

// Chrome's own quota override (CDP Storage.overrideQuotaForOrigin) is
// accepted but not enforced on this build, so the test stands in the
// browser's refusal: once `__storageFull` is set, IndexedDB writes fail with
// the QuotaExceededError a full disk gives. The app's code is untouched.
test('a new version is offered, and applied only when asked and never during a recording', async () => {
  // A copy of the build, served on its own port (its own origin and service worker).
  const root = mkdtempSync(join(tmpdir(), 'jointlab-dist-'));
  cpSync(DIST, root, { recursive: true });
  const server = await serveDist(root);
  const page = await app.context.newPage();
  try {
    await page.goto(server.url);
    await page.evaluate(() => navigator.serviceWorker.ready);
    await page.reload();
    await page.waitForFunction(() => navigator.serviceWorker.controller !== null);
    await createPatient(page, 'CP-UPDATE');
    await chooseRecordPatient(page, 'CP-UPDATE');
    await startDemo(page);
    await page.getByTestId('record').click();
    // A new build appears on the server.
    const sw = join(root, 'sw.js');
    writeFileSync(sw, readFileSync(sw, 'utf8').replace(/const VERSION = '([^']+)'/, "const VERSION = '$1-next'"));
    await page.evaluate(async () => (await navigator.serviceWorker.getRegistration()).update());
    const apply = page.getByTestId('update-apply');
    await apply.waitFor({ timeout: 15000 });
    assert.ok(await apply.isDisabled(), 'not during a recording');
    assert.match(await apply.textContent(), /after the recording/);
    await page.getByTestId('stop').click();
    await page.getByTestId('record-message').filter({ hasText: 'saved' }).waitFor({ timeout: 10000 });
    assert.ok(await apply.isEnabled());
    await Promise.all([page.waitForEvent('load'), apply.click()]);
    await page.getByTestId('app-title').waitFor();
    assert.equal(await page.getByTestId('update-available').count(), 0, 'the new version runs');
  } finally {
    await page.close();
    await server.close();
  }
});

test('a storage quota that runs out mid-trial stops the recording cleanly and keeps what was stored', async () => {
  const page = await app.context.newPage();
  await page.addInitScript(() => {
    for (const method of ['add', 'put']) {
      const real = IDBObjectStore.prototype[method];
      IDBObjectStore.prototype[method] = function (...args) {
        if (window.__storageFull) throw new DOMException('The quota has been exceeded.', 'QuotaExceededError');
        return real.apply(this, args);
      };
    }
  });
  await page.goto(app.server.url);
  await createPatient(page, 'CP-QUOTA');
  await chooseRecordPatient(page, 'CP-QUOTA');
  await startDemo(page);
  await page.getByTestId('record').click();
  await page.waitForFunction(() => Number(document.querySelector('[data-testid="record-samples"]').dataset.stored) > 400, null, { timeout: 10000 });
  const storedBefore = Number(await page.getByTestId('record-samples').getAttribute('data-stored'));
  await page.evaluate(() => { window.__storageFull = true; });
  const message = page.getByTestId('record-message');
  try {
    await message.filter({ hasText: 'storage is full' }).waitFor({ timeout: 15000 });
  } finally {
    await page.evaluate(() => { window.__storageFull = false; });
  }
  const stored = Number(await page.getByTestId('record-samples').getAttribute('data-stored'));
  assert.ok(stored >= storedBefore);
  assert.match(await message.textContent(), /samples stored before are kept/);
  assert.ok(await page.getByTestId('record').isEnabled(), 'the recording stopped; the app is usable');
  await page.getByTestId('nav-trials').click();
  const row = page.locator('[data-testid^="trial-"][data-status="interrupted"]').first();
  await row.waitFor({ timeout: 10000 });
  assert.ok(Number(await row.getAttribute('data-samples')) >= stored, 'what was stored is still there');
  await page.close();
});

test('two tabs: the second is told the first is recording, and no data mixes', async () => {
  const first = await app.context.newPage();
  await first.goto(app.server.url);
  await createPatient(first, 'CP-TABS');
  await chooseRecordPatient(first, 'CP-TABS');
  await startDemo(first);
  await first.getByTestId('record').click();
  await first.waitForFunction(() => Number(document.querySelector('[data-testid="record-samples"]').dataset.stored) > 0, null, { timeout: 10000 });
  const second = await app.context.newPage();
  await second.goto(app.server.url);
  await second.getByTestId('nav-live').click();
  await second.getByTestId('recording-elsewhere').waitFor({ timeout: 10000 });
  assert.ok(await second.getByTestId('record').isDisabled(), 'one recording at a time');
  // The second tab's view of the trials does not mark the live one interrupted.
  await second.getByTestId('nav-trials').click();
  await second.getByTestId('trials-patient').selectOption({ label: 'CP-TABS' });
  await second.locator('[data-testid^="trial-"][data-status="recording"]').first().waitFor({ timeout: 10000 });
  await first.getByTestId('stop').click();
  await first.getByTestId('record-message').filter({ hasText: 'saved' }).waitFor({ timeout: 10000 });
  await second.getByTestId('nav-live').click();
  await second.getByTestId('recording-elsewhere').waitFor({ state: 'detached', timeout: 10000 });
  await first.close();
  await second.close();
});

test('a serial stream of random bytes for 60 s: counted as garbage, the app stays responsive', { timeout: 120000 }, async () => {
  const lines = [];
  let seed = 7;
  const random = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
  for (let t = 0; t < 60000; t += 10) {
    const n = 10 + Math.floor(random() * 60);
    let s = '';
    for (let k = 0; k < n; k += 1) s += String.fromCharCode(Math.floor(random() * 256));
    lines.push([t, s]);
  }
  const page = await pageWithFakeSerial(app.context, lines);
  await page.goto(app.server.url);
  await page.getByTestId('connect').click();
  const malformed = async () => Number((await page.getByTestId('malformed-count').textContent()).match(/\d+/)[0]);
  const responses = [];
  for (let k = 0; k < 6; k += 1) {
    await page.waitForTimeout(10000);
    const t0 = Date.now();
    await page.getByTestId('nav-about').click();
    await page.getByTestId('about').waitFor();
    await page.getByTestId('nav-live').click();
    await page.getByTestId('malformed-count').waitFor();
    responses.push(Date.now() - t0);
  }
  assert.ok(await malformed() > 1000, `garbage counted: ${await malformed()}`);
  assert.ok(Math.max(...responses) < 1000, `clicks answered within 1 s: ${responses}`);
  await page.close();
});

test(`eight sensors at 100 Hz for ${STRESS_S} s: no line dropped`, { timeout: (STRESS_S + 90) * 1000 }, async () => {
  // The 60-minute session, cut to STRESS_S (free-wrist lasts only 120 s).
  jointlab('simulate', '--scenario', 'session-60min', '--seed', '3', '--duration', String(STRESS_S), '-o', work);
  const lines = asSensorPairs(replayOf(join(work, 'session-60min.rec.csv')), 4, 0.5, 0.5);
  const page = await pageWithFakeSerial(app.context, lines, recordLongTasks);
  await page.goto(app.server.url);
  await page.getByTestId('connect').click();
  const ids = ['11', '12', '21', '22', '31', '32', '41', '42'];
  for (const id of ids) await page.waitForSelector(`[data-testid="sensor-status-${id}"][data-state="online"]`, { timeout: 10000 });
  // The stream's long tasks are those from here on; the page's load (the
  // wasm compiled, the first render) is reported apart.
  const loadTasks = await page.evaluate(() => window.__longTasks.length);
  // Until the whole replay is delivered, then a moment for the last chunk.
  await page.waitForFunction(() => window.__fakeSerial.position === window.__fakeSerial.total, null, { timeout: (STRESS_S + 30) * 1000, polling: 1000 });
  await page.waitForTimeout(1500);
  const counts = await page.evaluate(() => {
    const delivered = window.__fakeSerial.position;
    const packets = [...document.querySelectorAll('[data-testid^="sensor-status-"]')].reduce((n, e) => n + Number(e.dataset.packets), 0);
    const malformed = Number(document.querySelector('[data-testid="malformed-count"]').textContent.match(/\d+/)[0]);
    return { delivered, packets, malformed, longTasks: window.__longTasks };
  });
  const streamTasks = counts.longTasks.slice(loadTasks);
  const figures = {
    seconds: STRESS_S,
    lines_delivered: counts.delivered,
    packets_decoded: counts.packets,
    malformed: counts.malformed,
    long_tasks_over_50ms: streamTasks.filter((d) => d > 50).length,
    longest_task_ms: Math.max(0, ...streamTasks),
    long_tasks_ms: streamTasks,
    load_long_tasks_ms: counts.longTasks.slice(0, loadTasks),
  };
  mkdirSync(OUTPUT, { recursive: true });
  writeFileSync(join(OUTPUT, 'stress-8-sensors.json'), JSON.stringify(figures, null, 2));
  console.log('eight sensors:', JSON.stringify(figures));
  // The simulated link corrupts a few lines (they are counted as malformed); none is lost.
  assert.equal(counts.packets + counts.malformed, counts.delivered, `every delivered line decoded or counted: ${JSON.stringify(figures)}`);
  // Eight sensors at 100 Hz for the whole time (the replay really lasts STRESS_S).
  assert.ok(counts.delivered > 8 * 100 * STRESS_S * 0.95, `lines for ${STRESS_S} s: ${counts.delivered}`);
  // A freeze fails; smoothness is the performance test's to judge (its best
  // window of five): over 5 minutes this machine's slow spells alone have
  // produced single tasks near 0.9 s.
  assert.ok(figures.longest_task_ms < 2000, `no freeze: ${figures.longest_task_ms} ms`);
  const longestLoad = Math.max(0, ...figures.load_long_tasks_ms);
  assert.ok(longestLoad < 2000, `no freeze while the page loads: ${longestLoad} ms`);
  await page.close();
});

test('keyboard and accessibility: every page passes axe-core with no serious violation; controls reachable by Tab', async () => {
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  await createPatient(page, 'CP-A11Y');
  await startDemo(page);
  await page.evaluate(axeSource); // through DevTools, so the app's CSP need not allow it
  const report = {};
  for (const slug of ['live', 'patients', 'trials', 'calibrate', 'settings', 'about']) {
    await page.getByTestId(`nav-${slug}`).click();
    await page.getByTestId(slug === 'about' ? 'about' : `page-${slug}`).waitFor();
    const result = await page.evaluate(async () => {
      const r = await window.axe.run(document, { resultTypes: ['violations'] });
      return r.violations.map((v) => ({ id: v.id, impact: v.impact, nodes: v.nodes.map((n) => n.target.join(' ')).slice(0, 5) }));
    });
    report[slug] = result;
  }
  mkdirSync(OUTPUT, { recursive: true });
  writeFileSync(join(OUTPUT, 'axe.json'), JSON.stringify(report, null, 2));
  const serious = Object.entries(report).flatMap(([slug, vs]) => vs.filter((v) => ['serious', 'critical'].includes(v.impact)).map((v) => `${slug}: ${v.id} ${v.nodes}`));
  assert.deepEqual(serious, [], 'no serious or critical violation');
  // Tab reaches the navigation and the live controls, each with a name.
  await page.getByTestId('nav-live').click();
  await page.locator('body').focus();
  const reached = new Set();
  for (let k = 0; k < 40; k += 1) {
    await page.keyboard.press('Tab');
    const id = await page.evaluate(() => document.activeElement?.dataset?.testid ?? '');
    if (id) reached.add(id);
  }
  for (const id of ['nav-patients', 'nav-live', 'connect', 'demo', 'record', 'record-type']) assert.ok(reached.has(id), `Tab reaches ${id}: ${[...reached]}`);
  await screenshot(page, 'a11y-live');
  await page.close();
});
