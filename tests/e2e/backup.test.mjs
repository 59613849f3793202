// Backup and restore in a real browser with real IndexedDB: a 60-minute
// trial and 300 short ones backed up encrypted, the browser wiped, the
// backup restored record for record; merging, conflicts, bad files and
// the reminder.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
import { gzipSync, gunzipSync } from 'node:zlib';
import { useServedApp, jointlab, createPatient, openTrials, OUTPUT } from './support.mjs';

const app = useServedApp();
const work = mkdtempSync(join(tmpdir(), 'jointlab-backup-'));

/** Deletes everything in this browser through Settings (the tests of this file share one profile). */
async function wipe(page) {
  await page.getByTestId('nav-settings').click();
  await page.getByTestId('delete-all').click();
  await page.getByTestId('delete-all-confirm').click();
  await page.waitForLoadState('load');
  await page.getByTestId('nav-patients').click();
}

/** Every record of every object store, and the app's settings, as JSON. */
async function dump(page) {
  return page.evaluate(async () => {
    const db = await new Promise((ok, fail) => {
      const r = indexedDB.open('jointlab');
      r.onsuccess = () => ok(r.result);
      r.onerror = () => fail(r.error);
    });
    const out = {};
    for (const name of [...db.objectStoreNames].sort()) {
      out[name] = await new Promise((ok, fail) => {
        const r = db.transaction(name).objectStore(name).getAll();
        r.onsuccess = () => ok(r.result);
        r.onerror = () => fail(r.error);
      });
    }
    db.close();
    out.settings = Object.keys(localStorage).filter((k) => k.startsWith('jointlab.') && k !== 'jointlab.backup.last_epoch_ms').sort().map((k) => [k, localStorage.getItem(k)]);
    return out;
  });
}

const counts = (d) => Object.fromEntries(Object.entries(d).map(([k, v]) => [k, v.length]));

/** Records every value the progress bar `testid` shows, in the page. */
async function watchProgress(page, testid) {
  await page.evaluate((testid) => {
    window.__seen = [];
    const look = () => {
      const bar = document.querySelector(`[data-testid="${testid}"]`);
      if (bar && bar.value !== window.__seen.at(-1)) window.__seen.push(bar.value);
    };
    new MutationObserver(look).observe(document.body, { subtree: true, childList: true, attributes: true });
    window.__progressTimer = setInterval(look, 20);
  }, testid);
}

const seenProgress = (page) => page.evaluate(() => { clearInterval(window.__progressTimer); return window.__seen; });

async function backUp(page, passphrase) {
  await page.getByTestId('nav-settings').click();
  await page.getByTestId('backup-passphrase').fill(passphrase);
  await watchProgress(page, 'backup-progress');
  const started = Date.now();
  const [file] = await Promise.all([page.waitForEvent('download', { timeout: 60000 }), page.getByTestId('backup-write').click()]);
  const path = await file.path();
  const seconds = (Date.now() - started) / 1000;
  await page.getByTestId('backup-message').filter({ hasText: 'Backed up' }).waitFor();
  return { name: file.suggestedFilename(), bytes: readFileSync(path), seconds, progress: await seenProgress(page) };
}

/** Chooses the file and passphrase and starts a restore; the message once it settles. */
async function restore(page, file, passphrase, settled = /Restored|Nothing was restored|choose for each/) {
  await page.getByTestId('nav-settings').click();
  await page.getByTestId('restore-file').setInputFiles(file);
  await page.getByTestId('restore-passphrase').fill(passphrase);
  await page.getByTestId('restore-start').click();
  const message = page.getByTestId('restore-message');
  await message.filter({ hasText: settled }).waitFor({ timeout: 60000 });
  return message.textContent();
}

test('a 60-minute trial and 300 short ones: backed up encrypted in under 10 s, restored into a wiped browser in under 20 s, record for record', { timeout: 600000 }, async () => {
  jointlab('simulate', '--scenario', 'session-60min', '-o', work);
  jointlab('simulate', '--scenario', 'pan-tilt-250ms', '-o', work);
  const long = join(work, 'session-60min.rec.csv');
  // 300 short trials: 2 s slices of a simulated one.
  const short = readFileSync(join(work, 'pan-tilt-250ms.rec.csv'), 'utf8').split('\n');
  const head = short.filter((l) => l.startsWith('#') || l.startsWith('host_ms'));
  const rows = short.filter((l) => l && !l.startsWith('#') && !l.startsWith('host_ms'));
  const files = Array.from({ length: 300 }, (_, k) => ({
    name: `short-${k}.csv`,
    mimeType: 'text/csv',
    buffer: Buffer.from([...head, ...rows.slice((k % 10) * 400, (k % 10) * 400 + 400)].join('\n') + '\n'),
  }));
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  await createPatient(page, 'BK-LONG', 'Ada Example', 'left');
  await openTrials(page, 'BK-LONG');
  await page.getByTestId('import-file').setInputFiles(long);
  const message = page.getByTestId('trials-message');
  await message.filter({ hasText: 'session-60min.rec.csv: imported as trial' }).waitFor({ timeout: 240000 });
  await createPatient(page, 'BK-SHORT');
  await openTrials(page, 'BK-SHORT');
  await page.getByTestId('import-file').setInputFiles(files);
  await message.filter({ hasText: 'short-299.csv: imported as trial' }).waitFor({ timeout: 240000 });
  await page.getByTestId('nav-settings').click();
  await page.getByTestId('settings-clinic').fill('Example Clinic');
  await page.getByTestId('settings-report-save').click();
  const before = await dump(page);
  assert.equal(before.trials.length, 301);
  assert.ok(before.chunks.length > 1000, `the 60-minute trial's chunks: ${before.chunks.length}`);

  const backup = await backUp(page, 'correct horse battery');
  assert.match(backup.name, /^jointlab-backup-\d{4}-\d\d-\d\d\.jlbackup$/);
  assert.equal(backup.bytes.subarray(0, 12).toString(), 'JLBACKUP-GCM', 'encrypted');
  assert.ok(!backup.bytes.includes('Ada Example'), 'no name in the clear');
  assert.ok(backup.seconds < 10, `written in ${backup.seconds} s`);
  assert.ok(backup.progress.some((v) => v > 0 && v < 1), `the progress bar moved: ${backup.progress}`);
  const file = join(work, backup.name);
  writeFileSync(file, backup.bytes);

  // Bad files: one clear message each, the store unchanged.
  const newer = gzipSync(Buffer.from('{"format":"jointlab-backup","version":99,"schema":9,"created_epoch_ms":0,"app":"9"}\n{"end":{"records":0}}\n'));
  const bad = [
    [{ name: 'cut.jlbackup', mimeType: 'application/octet-stream', buffer: backup.bytes.subarray(0, backup.bytes.length - 1000) }, 'correct horse battery', /Nothing was restored\. cut\.jlbackup: the passphrase does not open this backup \(or the file is damaged\)/],
    [{ name: 'wrong.jlbackup', mimeType: 'application/octet-stream', buffer: backup.bytes }, 'wrong horse', /Nothing was restored\. wrong\.jlbackup: the passphrase does not open this backup/],
    [{ name: 'nopass.jlbackup', mimeType: 'application/octet-stream', buffer: backup.bytes }, '', /Nothing was restored\. nopass\.jlbackup: this backup is encrypted: enter its passphrase/],
    [{ name: 'bundle.zip', mimeType: 'application/zip', buffer: Buffer.from('PK\x03\x04 not a backup') }, '', /Nothing was restored\. bundle\.zip: this file is not a JointLab backup/],
    [{ name: 'newer.jlbackup', mimeType: 'application/octet-stream', buffer: newer }, '', /Nothing was restored\. newer\.jlbackup: this backup was made by a newer JointLab \(backup format 99/],
    [{ name: 'plaincut.jlbackup', mimeType: 'application/octet-stream', buffer: gzipSync(gunzipSync(newer).subarray(0, 40)) }, '', /Nothing was restored\. plaincut\.jlbackup: .*not a JointLab backup|cut short/],
  ];
  for (const [badFile, passphrase, expected] of bad) {
    const text = await restore(page, badFile, passphrase, /Nothing was restored/);
    assert.match(text, expected);
  }
  assert.deepEqual(counts(await dump(page)), counts(before), 'bad files leave the store as it was');

  // The same backup into the same browser: nothing new, nothing duplicated.
  const again = await restore(page, file, 'correct horse battery');
  assert.match(again, /Restored: 0 new records, \d+ already here unchanged, 0 conflicts/);
  assert.deepEqual(await dump(page), before);

  // Wipe the browser, then restore.
  await wipe(page);
  await page.evaluate(() => localStorage.removeItem('jointlab.clinic'));
  assert.equal((await dump(page)).trials.length, 0, 'wiped');
  await page.getByTestId('nav-settings').click();
  await watchProgress(page, 'restore-progress');
  const started = Date.now();
  const restored = await restore(page, file, 'correct horse battery', /Restored/);
  const restoreSeconds = (Date.now() - started) / 1000;
  const progress = await seenProgress(page);
  assert.match(restored, /Restored: \d+ new records, \d+ already here unchanged, 0 conflicts/);
  assert.ok(restoreSeconds < 20, `restored in ${restoreSeconds} s`);
  assert.ok(progress.some((v) => v > 0 && v < 1), `the progress bar moved: ${progress}`);
  const after = await dump(page);
  for (const name of Object.keys(before)) assert.deepEqual(after[name], before[name], `${name} restored record for record`);
  writeFileSync(join(OUTPUT, 'backup-timing.json'), JSON.stringify({ backup_s: backup.seconds, restore_s: restoreSeconds, bytes: backup.bytes.length, counts: counts(before) }, null, 2));
  await page.close();
});

test('merging a backup into a used browser: new records added, conflicts shown and decided', { timeout: 120000 }, async () => {
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  await wipe(page);
  await createPatient(page, 'MG-ONE', 'First Name');
  const plain = await backUp(page, '');
  assert.deepEqual([...plain.bytes.subarray(0, 2)], [0x1f, 0x8b], 'without a passphrase: gzip');
  const file = join(work, 'plain.jlbackup');
  writeFileSync(file, plain.bytes);
  // This browser moves on: a new patient, and the first one's name edited.
  await createPatient(page, 'MG-TWO');
  await page.getByTestId('nav-patients').click();
  const before = await dump(page);
  const one = before.patients.find((p) => p.code === 'MG-ONE');
  await page.evaluate((one) => new Promise((ok) => {
    const r = indexedDB.open('jointlab');
    r.onsuccess = () => {
      const tx = r.result.transaction('patients', 'readwrite');
      tx.objectStore('patients').put({ ...one, notes: 'edited here' });
      tx.oncomplete = () => { r.result.close(); ok(); };
    };
  }), one);
  await page.reload();
  // Keeping this browser's version changes nothing.
  let text = await restore(page, file, '');
  assert.match(text, /1 records differ/);
  const conflict = page.getByTestId('conflict-0');
  assert.match(await conflict.textContent(), /patient MG-ONE differs in notes/);
  await page.getByTestId('restore-apply').click();
  await page.getByTestId('restore-message').filter({ hasText: 'Restored' }).waitFor();
  assert.match(await page.getByTestId('restore-message').textContent(), /1 conflicts \(0 taken from the backup, 1 kept as they were\)/);
  let now = await dump(page);
  assert.equal(now.patients.length, 2, 'never duplicated');
  assert.equal(now.patients.find((p) => p.code === 'MG-ONE').notes, 'edited here');
  // Taking the backup's.
  text = await restore(page, file, '');
  await page.getByTestId('conflict-0-take').check();
  await page.getByTestId('restore-apply').click();
  await page.getByTestId('restore-message').filter({ hasText: 'Restored' }).waitFor();
  now = await dump(page);
  assert.equal(now.patients.length, 2);
  assert.equal(now.patients.find((p) => p.code === 'MG-ONE').notes, '');
  assert.equal(now.patients.find((p) => p.code === 'MG-ONE').id, one.id, 'under this browser\'s key');
  await page.close();
});

test('the reminder shows when the last backup is older than the days set, and a backup clears it', { timeout: 60000 }, async () => {
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  await wipe(page);
  await createPatient(page, 'RM-ONE');
  const reminder = page.getByTestId('backup-reminder');
  await page.getByTestId('nav-settings').click();
  await page.getByTestId('backup-remind-days').fill('3');
  await page.getByTestId('backup-remind-days').dispatchEvent('change');
  await page.evaluate(() => localStorage.setItem('jointlab.backup.last_epoch_ms', String(Date.now() - 4 * 86400000)));
  await page.reload();
  await reminder.waitFor();
  assert.match(await reminder.textContent(), /The last backup of this browser is 4 days old/);
  await page.getByTestId('backup-reminder-open').click();
  await page.getByTestId('page-settings').waitFor();
  await backUp(page, '');
  await reminder.waitFor({ state: 'detached' });
  // A longer interval set in Settings takes the reminder away at once, no reload.
  await page.evaluate(() => localStorage.setItem('jointlab.backup.last_epoch_ms', String(Date.now() - 4 * 86400000)));
  await page.reload();
  await reminder.waitFor();
  await page.getByTestId('nav-settings').click();
  await page.getByTestId('backup-remind-days').fill('10');
  await page.getByTestId('backup-remind-days').dispatchEvent('change');
  await reminder.waitFor({ state: 'detached', timeout: 2000 });
  await page.getByTestId('backup-remind-days').fill('0');
  await page.getByTestId('backup-remind-days').dispatchEvent('change');
  await page.evaluate(() => localStorage.setItem('jointlab.backup.last_epoch_ms', '0'));
  await page.reload();
  await page.getByTestId('nav-patients').click();
  assert.equal(await reminder.count(), 0, '0 days: never');
  await page.close();
});
