// A collaborator's bundle: exported by one browser, imported into a fresh
// one (another site), the same trials, figures and angles; a .csv.gz; and
// bad zips refused with the store unchanged.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, writeFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
import { execFileSync } from 'node:child_process';
import { gzipSync } from 'node:zlib';
import { useServedApp, launchBrowser, jointlab, createPatient, openTrials, download } from './support.mjs';

const app = useServedApp();
const work = mkdtempSync(join(tmpdir(), 'jointlab-bundle-'));
let otherSite;
after(async () => otherSite?.close());

/** A zip of something else (made by Python's zipfile). */
function photosZip() {
  const path = join(work, 'photos.zip');
  execFileSync('python3', ['-c', 'import sys, zipfile; z = zipfile.ZipFile(sys.argv[1], "w"); z.writestr("photos/a.jpg", b"not a recording"); z.close()', path]);
  return readFileSync(path);
}

/** The zip's files: path to text. */
function unzipped(zipPath, into) {
  execFileSync('unzip', ['-q', '-o', zipPath, '-d', into]);
  const out = {};
  for (const dir of ['recordings', 'processed']) {
    for (const f of readdirSync(join(into, dir))) out[`${dir}/${f}`] = readFileSync(join(into, dir, f), 'utf8');
  }
  out['summary.csv'] = readFileSync(join(into, 'summary.csv'), 'utf8');
  return out;
}

/** What the trial list shows of each trial: type, side, duration, samples, loss, markers, figures, status. */
async function listed(page) {
  return page.locator('[data-testid^="trial-"][data-status]').evaluateAll((rows) => rows.map((r) => [...r.cells].slice(2, 10).map((c) => c.textContent)));
}

async function counts(page) {
  return page.evaluate(async () => {
    const db = await new Promise((ok) => { const r = indexedDB.open('jointlab'); r.onsuccess = () => ok(r.result); });
    const count = (name) => new Promise((ok) => { const r = db.transaction(name).objectStore(name).count(); r.onsuccess = () => ok(r.result); });
    const out = { patients: await count('patients'), trials: await count('trials'), chunks: await count('chunks') };
    db.close();
    return out;
  });
}

test('a bundle exported here and imported into a fresh browser shows the same trials, figures and angles', { timeout: 180000 }, async () => {
  jointlab('simulate', '--scenario', 'free-wrist', '--seed', '5', '-o', work);
  jointlab('simulate', '--scenario', 'pan-tilt-250ms', '--seed', '2', '-o', work);
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  await createPatient(page, 'SITE-A-07', 'Ada Example', 'left');
  await openTrials(page, 'SITE-A-07');
  await page.getByTestId('import-file').setInputFiles([join(work, 'free-wrist.rec.csv'), join(work, 'pan-tilt-250ms.rec.csv')]);
  const message = page.getByTestId('trials-message');
  await message.filter({ hasText: 'pan-tilt-250ms.rec.csv: imported as trial' }).waitFor({ timeout: 60000 });
  const plainText = await message.textContent();
  const here = await listed(page);
  const exported = await download(page, page.getByTestId('export-zip'));
  const zipA = join(work, exported.name);
  writeFileSync(zipA, readFileSync(exported.path));
  const filesA = unzipped(zipA, join(work, 'a'));
  assert.ok(!JSON.stringify(filesA).includes('Ada Example'), 'de-identified');

  otherSite = await launchBrowser();
  const there = await otherSite.newPage();
  await there.goto(app.server.url);
  await there.getByTestId('nav-patients').click();
  await there.getByTestId('bundle-import').setInputFiles(zipA);
  const status = there.getByTestId('study-message');
  await status.filter({ hasText: 'trials imported' }).waitFor({ timeout: 60000 });
  assert.equal(await status.textContent(), `${exported.name}: 2 trials imported, new patients: SITE-A-07`);
  await there.getByTestId('show-identifying').check();
  const details = await there.getByTestId('patient-details').first().textContent();
  assert.equal(details.trim(), '', 'no name, date or side invented');
  await openTrials(there, 'SITE-A-07');
  assert.deepEqual(await listed(there), here, 'the same trials and figures');
  const again = await download(there, there.getByTestId('export-zip'));
  const zipB = join(work, 'b.zip');
  writeFileSync(zipB, readFileSync(again.path));
  const filesB = unzipped(zipB, join(work, 'b'));
  assert.deepEqual(Object.keys(filesB).sort(), Object.keys(filesA).sort());
  for (const [path, text] of Object.entries(filesA)) {
    if (path.startsWith('processed/')) assert.equal(filesB[path], text, `${path}: the same angles`);
  }
  const rows = (csv) => csv.split('\n').filter((l) => l && !l.startsWith('#'));
  for (const path of Object.keys(filesA).filter((p) => p.startsWith('recordings/'))) {
    assert.deepEqual(rows(filesB[path]), rows(filesA[path]), `${path}: the same samples`);
  }
  // Bad zips: one sentence each, nothing stored.
  const before = await counts(there);
  const zipBytes = readFileSync(zipA);
  const bad = [
    [{ name: 'cut.zip', mimeType: 'application/zip', buffer: zipBytes.subarray(0, zipBytes.length - 100) }, 'Not imported: cut.zip: this is not a zip, or the zip is damaged or cut short: nothing was imported'],
    [{ name: 'empty.zip', mimeType: 'application/zip', buffer: Buffer.alloc(0) }, 'Not imported: empty.zip: this is not a zip, or the zip is damaged or cut short: nothing was imported'],
    [{ name: 'photos.zip', mimeType: 'application/zip', buffer: photosZip() }, 'Not imported: photos.zip: this zip holds no recordings (a JointLab bundle has recordings/*.csv): nothing was imported'],
  ];
  await there.getByTestId('nav-patients').click();
  for (const [file, expected] of bad) {
    await there.getByTestId('bundle-import').setInputFiles(file);
    await status.filter({ hasText: file.name }).waitFor({ timeout: 10000 });
    assert.equal(await status.textContent(), expected);
  }
  assert.deepEqual(await counts(there), before, 'the store is unchanged');
  // A .csv.gz imports as its .csv does.
  await openTrials(there, 'SITE-A-07');
  await there.getByTestId('import-file').setInputFiles({ name: 'free-wrist.rec.csv.gz', mimeType: 'application/gzip', buffer: gzipSync(readFileSync(join(work, 'free-wrist.rec.csv'))) });
  await there.getByTestId('trials-message').filter({ hasText: 'free-wrist.rec.csv.gz' }).waitFor({ timeout: 60000 });
  const samples = (text) => Number(/\((\d+) samples\)/.exec(text)[1]);
  assert.match(await there.getByTestId('trials-message').textContent(), /free-wrist\.rec\.csv\.gz: imported as trial \d+ \(\d+ samples\)/);
  assert.equal(samples(await there.getByTestId('trials-message').textContent()), samples(plainText.split('\n')[0]));
  await there.close();
  await page.close();
});
