// Patients and trials in a real browser with real IndexedDB: record, reload,
// export, a closed tab mid-recording, imports good and bad, and a hostile name.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, writeFileSync, openSync, ftruncateSync, closeSync } from 'node:fs';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
import { useServedApp, screenshot, jointlab, replayOf, pageWithFakeSerial, createPatient, chooseRecordPatient, openTrials, download, fetchedByPage, startDemo, wrap16 } from './support.mjs';

const app = useServedApp();
const work = mkdtempSync(join(tmpdir(), 'jointlab-trials-'));

/** Records for `ms` from whatever source is running; returns the counters just before stop. */
async function recordFor(page, ms) {
  await page.getByTestId('nav-live').click();
  await page.getByTestId('record').click();
  await page.waitForFunction(() => Number(document.querySelector('[data-testid="record-samples"]').dataset.samples) > 0, null, { timeout: 5000 });
  await page.waitForTimeout(ms);
  const counters = await page.getByTestId('record-samples').evaluate((el) => ({ ...el.dataset }));
  return counters;
}

const dataRows = (csv) => csv.split('\n').filter((l) => l && !l.startsWith('#') && !l.startsWith('host_ms'));

test('record 10 s of demo, reload, and the trial is there with the same sample count', async () => {
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  await createPatient(page, 'CP-RELOAD', 'Ada Example');
  await chooseRecordPatient(page, 'CP-RELOAD');
  await page.getByTestId('nav-live').click();
  await page.getByTestId('demo').click();
  await page.waitForSelector('[data-testid="sensor-status-12"][data-state="online"]', { timeout: 10000 });
  assert.match(await page.getByTestId('sensor-history-11').textContent(), /none yet/, 'a fresh store knows nothing of the units');
  await page.getByTestId('record-type').selectOption({ label: 'Shaking task' });
  await recordFor(page, 10000);
  await page.getByTestId('mark-repetition').click();
  await page.keyboard.press('m');
  await page.getByTestId('stop').click();
  await page.getByTestId('record-message').filter({ hasText: 'saved' }).waitFor({ timeout: 10000 });
  // The finished trial adds to both units' histories; the live view uses them at once.
  for (const id of ['11', '12']) {
    await page.getByTestId(`sensor-history-${id}`).filter({ hasText: 'from 1 earlier trial' }).waitFor({ timeout: 10000 });
  }
  await openTrials(page, 'CP-RELOAD');
  const row = page.locator('[data-testid^="trial-"][data-status="complete"]').first();
  await row.waitFor();
  const samples = Number(await row.getAttribute('data-samples'));
  assert.ok(samples > 10 * 200 * 0.9, `about 10 s of two sensors at 100 Hz: ${samples}`);
  assert.match(await row.textContent(), /Shaking task/);
  assert.match(await row.textContent(), /flexion/, 'the range of motion is worked out at stop');
  assert.equal(await row.getByTestId('trial-markers').textContent(), '2', 'a button and a key press');
  await screenshot(page, 'trials-list');

  await page.reload();
  // The histories are stored: after a reload the demo's sensors are corrected by them.
  await page.getByTestId('nav-live').click();
  await page.getByTestId('demo').click();
  await page.getByTestId('sensor-history-12').filter({ hasText: 'from 1 earlier trial' }).waitFor({ timeout: 10000 });
  await page.getByTestId('demo').click(); // stops it
  await openTrials(page, 'CP-RELOAD');
  const again = page.locator('[data-testid^="trial-"][data-status="complete"]').first();
  await again.waitFor();
  assert.equal(Number(await again.getAttribute('data-samples')), samples, 'the same count after a reload');

  const raw = await download(page, again.getByTestId('export-csv'));
  assert.match(raw.name, /^CP-RELOAD_trial-\d+_Shaking-task\.csv$/);
  assert.equal(dataRows(raw.text).length, samples, 'the export holds every stored row');
  assert.match(raw.text, /^# patient=CP-RELOAD$/m);
  assert.ok(!raw.text.includes('Ada'), 'de-identified by default');
  assert.ok(!/started_at/.test(raw.text), 'no wall-clock date by default');
  const summary = await download(page, page.getByTestId('export-summary'));
  assert.match(summary.text.split('\n')[1], /^CP-RELOAD,\d+,Shaking task,complete,/);
  const exportModule = (urls) => urls.filter((u) => u.includes('jointlab-files'));
  assert.deepEqual(exportModule(await fetchedByPage(page)), [], 'the CSV exports need no file module');
  const book = await download(page, page.getByTestId('export-xlsx'));
  assert.equal(readFileSync(book.path).subarray(0, 2).toString(), 'PK', 'an XLSX is a zip');
  assert.equal(exportModule(await fetchedByPage(page)).length, 2, 'the workbook loaded the file module (its JS and wasm)');
  await page.getByTestId('export-identifying').check();
  const named = await download(page, again.getByTestId('export-csv'));
  assert.match(named.text, /^# patient_name=Ada Example$/m, 'names only on opt-in');

  // A sensor's history can be forgotten (its unit replaced): the other's stays.
  await page.getByTestId('nav-calibrate').click();
  const histories = page.getByTestId('unit-history-list');
  await histories.filter({ hasText: 'Sensor 11: from 1 trial' }).waitFor();
  await page.getByTestId('unit-forget-11').click();
  await page.getByTestId('unit-forget-11').waitFor({ state: 'detached' });
  await page.getByTestId('nav-live').click();
  await page.getByTestId('demo').click();
  await page.getByTestId('sensor-history-11').filter({ hasText: 'none yet' }).waitFor({ timeout: 10000 });
  assert.match(await page.getByTestId('sensor-history-12').textContent(), /from 1 earlier trial/);
  await page.getByTestId('demo').click();
  await page.close();
});

test('the exported CSV holds exactly the lines streamed', async () => {
  jointlab('simulate', '--scenario', 'fixed-angle-30', '--seed', '5', '-o', work);
  const lines = replayOf(join(work, 'fixed-angle-30.rec.csv'));
  const page = await pageWithFakeSerial(app.context, lines);
  await page.goto(app.server.url);
  await createPatient(page, 'CP-EXACT');
  await chooseRecordPatient(page, 'CP-EXACT');
  await page.getByTestId('nav-live').click();
  await page.getByTestId('connect').click();
  await page.waitForSelector('[data-testid="sensor-status-12"][data-state="online"]', { timeout: 5000 });
  await recordFor(page, 5000);
  await page.getByTestId('stop').click();
  await page.getByTestId('record-message').filter({ hasText: 'saved' }).waitFor({ timeout: 10000 });
  await openTrials(page, 'CP-EXACT');
  const row = page.locator('[data-testid^="trial-"][data-status]').first();
  const { text } = await download(page, row.getByTestId('export-csv'));
  const exported = dataRows(text).map((r) => r.slice(r.indexOf(',') + 1));
  const streamed = lines.map(([, l]) => l.trim()).filter((l) => /^\d\d,/.test(l));
  const start = streamed.indexOf(exported[0]);
  assert.ok(start >= 0, 'the first exported row is a streamed line');
  assert.ok(exported.length > 900, `5 s of two sensors: ${exported.length}`);
  assert.deepEqual(exported, streamed.slice(start, start + exported.length), 'every line, once, in order, unaltered');
  await page.close();
});

/** A Recording CSV of `copies` times the simulated free wrist, one after the other (host times and counters carry on). */
function longRecording(path, copies) {
  jointlab('simulate', '--scenario', 'free-wrist', '--seed', '6', '-o', join(work, 'long'));
  const text = readFileSync(join(work, 'long', 'free-wrist.rec.csv'), 'utf8');
  const head = text.split('\n').filter((l) => l.startsWith('#') || l.startsWith('host_ms'));
  const rows = dataRows(text).map((l) => l.split(',')).filter((f) => f.length === 12);
  const span = Math.round(Number(rows[rows.length - 1][0]) - Number(rows[0][0])) + 10;
  // The simulated radio's corrupted lines stay as they are.
  const stamp = (field, k) => (/^-?\d+$/.test(field) ? wrap16(Number(field) + k * span) : field);
  const parts = [head.join('\n')];
  for (let k = 0; k < copies; k += 1) {
    parts.push(rows.map((f) => [(Number(f[0]) + k * span).toFixed(1), f[1], stamp(f[2], k), ...f.slice(3)].join(',')).join('\n'));
  }
  writeFileSync(path, `${parts.join('\n')}\n`);
}

test('a large import is read in slices with its progress shown while a trial records, and the trial loses nothing', { timeout: 240000 }, async () => {
  const big = join(work, 'big.csv');
  longRecording(big, 40);
  // The samples the command line reads in it (the simulated radio's corrupted lines aside).
  const samples = JSON.parse(jointlab('inspect', big, '--json')).sensors.reduce((n, s) => n + s.packets, 0);
  const tooBig = join(work, 'too-big.csv');
  const fd = openSync(tooBig, 'w');
  ftruncateSync(fd, 300 * 1024 * 1024);
  closeSync(fd);
  jointlab('simulate', '--scenario', 'free-wrist', '--seed', '7', '-o', work);
  const lines = replayOf(join(work, 'free-wrist.rec.csv'));
  const page = await pageWithFakeSerial(app.context, lines);
  await page.goto(app.server.url);
  await createPatient(page, 'CP-BIG');
  await chooseRecordPatient(page, 'CP-BIG');
  await page.getByTestId('connect').click();
  await page.waitForSelector('[data-testid="sensor-status-12"][data-state="online"]', { timeout: 5000 });
  await recordFor(page, 1000);
  await openTrials(page, 'CP-BIG');
  const trials = page.locator('[data-testid^="trial-"][data-status]');
  const before = await trials.count();
  const message = page.getByTestId('trials-message');
  // Over the cap: refused by its size, before a byte of it is read; nothing stored.
  await page.getByTestId('import-file').setInputFiles(tooBig);
  await message.filter({ hasText: 'too-big.csv' }).waitFor({ timeout: 10000 });
  assert.match(await message.textContent(), /Not imported: too-big\.csv: the file is 315 MB and the app imports files up to 268 MB/);
  assert.equal(await trials.count(), before, 'the store is unchanged');
  // A large file: read in slices, its progress shown, while the trial records.
  await page.evaluate(() => {
    window.__progress = [];
    new MutationObserver(() => {
      const shown = document.querySelector('[data-testid="import-progress"]')?.textContent;
      if (shown && shown !== window.__progress.at(-1)) window.__progress.push(shown);
    }).observe(document.body, { subtree: true, childList: true, characterData: true });
  });
  await page.getByTestId('import-file').setInputFiles(big);
  await message.filter({ hasText: 'big.csv: imported as trial' }).waitFor({ timeout: 150000 });
  assert.match(await message.textContent(), new RegExp(`big\\.csv: imported as trial \\d+ \\(${samples} samples\\)`));
  const progress = await page.evaluate(() => window.__progress);
  assert.ok(progress.length >= 3 && progress.every((p) => /^Importing big\.csv: \d+ %/.test(p)), `the progress moved: ${progress}`);
  assert.ok(!(await page.getByTestId('import-progress').isVisible()), 'the progress goes when done');
  await page.getByTestId('nav-live').click();
  // Enough lines to compare, however fast the import went (it may take under 5 s).
  await page.waitForFunction(() => Number(document.querySelector('[data-testid="record-samples"]').dataset.samples) > 1200, null, { timeout: 20000 });
  await page.getByTestId('stop').click();
  await page.getByTestId('record-message').filter({ hasText: 'saved' }).waitFor({ timeout: 10000 });
  await openTrials(page, 'CP-BIG');
  const recorded = page.locator('[data-testid^="trial-"][data-status="complete"]').first();
  const { text } = await download(page, recorded.getByTestId('export-csv'));
  const exported = dataRows(text).map((r) => r.slice(r.indexOf(',') + 1));
  // The stream's well-formed packets (the simulated radio corrupts a few lines).
  const streamed = lines.map(([, l]) => l.trim()).filter((l) => /^\d\d(,-?\d+){10}$/.test(l));
  const start = streamed.indexOf(exported[0]);
  assert.ok(start >= 0 && exported.length > 1000, `the recording's lines are the stream's: ${exported.length}`);
  assert.deepEqual(exported, streamed.slice(start, start + exported.length), 'every line streamed during the import, once, in order');
  await page.close();
});

test('a tab closed mid-recording leaves an interrupted trial missing at most 1 s', async () => {
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  await createPatient(page, 'CP-CRASH');
  await chooseRecordPatient(page, 'CP-CRASH');
  await page.getByTestId('nav-live').click();
  await page.getByTestId('demo').click();
  await page.waitForSelector('[data-testid="sensor-status-12"][data-state="online"]', { timeout: 10000 });
  const counters = await recordFor(page, 6000);
  await page.close(); // no stop: the tab is gone
  const received = Number(counters.samples);

  const reopened = await app.context.newPage();
  await reopened.goto(app.server.url);
  await openTrials(reopened, 'CP-CRASH');
  const row = reopened.locator('[data-testid^="trial-"][data-status="interrupted"]').first();
  await row.waitFor({ timeout: 10000 });
  const stored = Number(await row.getAttribute('data-samples'));
  assert.ok(stored >= received - 200, `at most 1 s (200 rows) missing: ${stored} stored of ${received} seen`);
  // Resume it: the time between is a gap, and the trial grows.
  await reopened.getByTestId('nav-live').click();
  await reopened.getByTestId('demo').click();
  await reopened.waitForSelector('[data-testid="sensor-status-12"][data-state="online"]', { timeout: 10000 });
  await openTrials(reopened, 'CP-CRASH');
  await reopened.locator('[data-testid^="trial-"][data-status="interrupted"]').first().getByTestId('trial-resume').click();
  await reopened.getByTestId('nav-live').click();
  await reopened.waitForTimeout(2500);
  await reopened.getByTestId('stop').click();
  await reopened.getByTestId('record-message').filter({ hasText: 'saved' }).waitFor({ timeout: 10000 });
  await openTrials(reopened, 'CP-CRASH');
  const resumed = reopened.locator('[data-testid^="trial-"][data-status]').filter({ hasText: 'complete (was interrupted)' }).first();
  await resumed.waitFor({ timeout: 10000 });
  const after = Number(await resumed.getAttribute('data-samples'));
  assert.ok(after > stored + 300, `the resumed part was added: ${stored} then ${after}; ${await reopened.getByTestId('trials-message').textContent()}`);
  assert.match(await resumed.getByTestId('trial-status').textContent(), /s missing at/, 'the gap is shown');
  await reopened.close();
});

test('imports: a malformed file is refused with its name and line, a thesis file is taken', async () => {
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  await createPatient(page, 'CP-IMPORT');
  await openTrials(page, 'CP-IMPORT');
  const before = await page.locator('[data-testid^="trial-"][data-status]').count();
  const bad = 'host_ms,sensor,timestamp,ax,ay,az,gx,gy,gz,mx,my,mz\n1,11,0,1,2,3,4,5,6,7,8,9\n2,11,10,1,2\n3,11,x,1,2,3,4,5,6,7,8,9\n';
  await page.getByTestId('import-file').setInputFiles({ name: 'broken.csv', mimeType: 'text/csv', buffer: Buffer.from(bad) });
  const message = page.getByTestId('trials-message');
  await message.filter({ hasText: 'broken.csv' }).waitFor();
  assert.match(await message.textContent(), /Not imported: broken\.csv, line 3: /);
  assert.equal(await page.locator('[data-testid^="trial-"][data-status]').count(), before, 'nothing was stored');

  jointlab('simulate', '--scenario', 'fixed-angle-30', '--seed', '5', '-o', work); // each test makes its own files
  const thesis = readFileSync(join(work, 'fixed-angle-30.rec.csv'), 'utf8')
    .split('\n').filter((l) => /^[\d.]+,\d\d,/.test(l)).slice(0, 2000).map((l) => l.slice(l.indexOf(',') + 1)).join('\r\n');
  await page.getByTestId('import-file').setInputFiles({ name: 'thesis.txt', mimeType: 'text/plain', buffer: Buffer.from(thesis) });
  await message.filter({ hasText: 'imported as trial' }).waitFor();
  const row = page.locator('[data-testid^="trial-"][data-status="imported"]').first();
  await row.waitFor();
  assert.equal(Number(await row.getAttribute('data-samples')), 2000);
  await page.close();
});

test('a patient named like markup is shown as text', async () => {
  const page = await app.context.newPage();
  let dialogs = 0;
  page.on('dialog', (d) => { dialogs += 1; d.dismiss(); });
  await page.goto(app.server.url);
  const hostile = '<img src=x onerror=alert(1)>';
  await createPatient(page, hostile);
  const shown = page.getByTestId('patient-code-text').filter({ hasText: hostile });
  assert.equal(await shown.textContent(), hostile);
  assert.equal(await page.locator('[data-testid="patient-list"] img').count(), 0, 'no element was made from it');
  await page.waitForTimeout(500);
  assert.equal(dialogs, 0, 'no script ran');
  await page.close();
});

test("trial types are the user's: added, saved, offered when recording; duplicates refused", async () => {
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  await page.getByTestId('nav-settings').click();
  const names = page.getByTestId('trial-type-name');
  await names.first().waitFor();
  const count = await names.count();
  assert.ok(count >= 10, `at least ten types: ${count}`);
  await page.getByTestId('trial-type-add').click();
  await names.nth(count).fill('Pouring water');
  await names.nth(count).press('Tab');
  await page.getByTestId('trial-types-save').click();
  await page.getByTestId('nav-live').click();
  await page.getByTestId('record-type').locator('option', { hasText: 'Pouring water' }).waitFor({ state: 'attached' });
  await page.reload();
  await page.getByTestId('nav-settings').click();
  await names.nth(count).waitFor();
  assert.equal(await names.nth(count).inputValue(), 'Pouring water', 'kept after a reload');
  await names.nth(1).fill(await names.nth(0).inputValue());
  await names.nth(1).press('Tab');
  await page.getByTestId('trial-types-save').click();
  await page.getByTestId('trial-types-error').filter({ hasText: 'listed twice' }).waitFor();
  await page.close();
});

test("a patient's details can be edited, and stay hidden until asked for", async () => {
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  await createPatient(page, 'CP-EDIT', 'First Name');
  const item = page.getByTestId('patient-item').filter({ hasText: 'CP-EDIT' });
  await item.getByTestId('patient-edit').click();
  await page.getByTestId('patient-name').fill('Second Name');
  await page.getByTestId('patient-side').selectOption('left');
  await page.getByTestId('patient-save').click();
  // The form closes once the patient is stored; a reload before that would race the write.
  await page.getByTestId('patient-save').waitFor({ state: 'detached' });
  await page.reload();
  await page.getByTestId('nav-patients').click();
  const details = page.getByTestId('patient-item').filter({ hasText: 'CP-EDIT' }).getByTestId('patient-details');
  assert.ok(!(await details.isVisible()), 'hidden by default');
  await page.getByTestId('show-identifying').check();
  assert.match(await details.textContent(), /^Second Name, affected side: left$/);
  assert.equal(await page.getByTestId('patient-item').filter({ hasText: 'CP-EDIT' }).count(), 1, 'edited, not duplicated');
  await page.close();
});

test('the patient list is searched and sorted, with each patient\'s trials and last visit', async () => {
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  for (const code of ['LIST-B', 'LIST-A', 'OTHER-C']) await createPatient(page, code);
  await startDemo(page);
  await chooseRecordPatient(page, 'LIST-B');
  await recordFor(page, 1500);
  await page.getByTestId('stop').click();
  await page.getByTestId('record-message').filter({ hasText: 'saved' }).waitFor({ timeout: 10000 });
  await page.getByTestId('nav-patients').click();
  const codes = () => page.getByTestId('patient-code-text').allTextContents();
  const item = (code) => page.getByTestId('patient-item').filter({ hasText: code });
  await item('LIST-B').getByTestId('patient-activity').filter({ hasText: /^1 trial · last visit \d{4}-\d\d-\d\d$/ }).waitFor({ timeout: 10000 });
  assert.equal(await item('LIST-A').getByTestId('patient-activity').textContent(), 'no trials yet');
  await page.getByTestId('patient-search').fill('list');
  assert.deepEqual((await codes()).filter((c) => c.startsWith('LIST') || c.startsWith('OTHER')), ['LIST-A', 'LIST-B']);
  await page.getByTestId('patient-sort').selectOption('last visit');
  assert.deepEqual((await codes()).slice(0, 1), ['LIST-B'], 'the latest visit first');
  await page.getByTestId('patient-search').fill('zzz');
  await page.getByTestId('patient-search-empty').waitFor();
  await page.close();
});

test('markers are renamed, moved, added and removed after recording, and the exports follow', async () => {
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  await createPatient(page, 'CP-MARK');
  await startDemo(page);
  await chooseRecordPatient(page, 'CP-MARK');
  await recordFor(page, 1000);
  await page.getByTestId('mark-repetition').click();
  await page.waitForTimeout(2500);
  await page.getByTestId('stop').click();
  await page.getByTestId('record-message').filter({ hasText: 'saved' }).waitFor({ timeout: 10000 });
  await openTrials(page, 'CP-MARK');
  const row = page.locator('[data-testid^="trial-"][data-status="complete"]').first();
  await row.getByTestId('trial-open').click();
  const items = page.getByTestId('marker-item');
  await items.first().waitFor();
  const saved = () => page.getByTestId('marker-message').filter({ hasText: 'Markers saved' }).waitFor({ timeout: 5000 });
  const labels = async () => (await page.getByTestId('marker-label').allTextContents()).map((l) => l.replace(/^\d+:\d\d\.\d /, ''));

  await items.first().getByTestId('marker-text').fill('first flexion');
  await items.first().getByTestId('marker-rename').click();
  await saved();
  assert.deepEqual(await labels(), ['first flexion']);
  await page.getByTestId('marker-new-at').fill('0.5');
  await page.getByTestId('marker-new-text').fill('cup lifted');
  await page.getByTestId('marker-add').click();
  await page.getByTestId('marker-item').nth(1).waitFor({ timeout: 5000 });
  assert.deepEqual(await labels(), ['cup lifted', 'first flexion'], 'in time order');
  // Beyond the trial: refused, nothing changed.
  await items.first().getByTestId('marker-at').fill('999');
  await items.first().getByTestId('marker-move').click();
  await page.getByTestId('marker-message').filter({ hasText: 'Not changed: a marker must be within the trial' }).waitFor({ timeout: 5000 });
  await items.first().getByTestId('marker-at').fill('2.0');
  await items.first().getByTestId('marker-move').click();
  await page.waitForFunction(() => document.querySelector('[data-testid="marker-item"]')?.dataset.atS !== '0.500', null, { timeout: 5000 });
  assert.deepEqual(await labels(), ['first flexion', 'cup lifted'], 'moved past the repetition');
  const moved = await page.getByTestId('marker-item').evaluateAll((els) => els.map((e) => [Number(e.dataset.atS), e.textContent]));
  assert.ok(moved.some(([at, text]) => at === 2 && text.includes('cup lifted')), JSON.stringify(moved));
  // Removed; and what is stored is what the angles file carries.
  const flexion = page.getByTestId('marker-item').filter({ hasText: 'first flexion' });
  await flexion.getByTestId('marker-remove').click();
  // The list shows what was stored (the message still reads "Markers
  // saved." from the move): the removed marker gone is the store written.
  await flexion.waitFor({ state: 'detached', timeout: 5000 });
  await page.reload();
  await openTrials(page, 'CP-MARK');
  const processed = await download(page, page.locator('[data-testid^="trial-"][data-status="complete"]').first().getByTestId('export-processed'));
  const markerLines = processed.text.split('\n').filter((l) => l.startsWith('# marker='));
  assert.deepEqual(markerLines, ['# marker=2.000,event,cup lifted']);
  await page.close();
});
