// Size and speed: a 60-minute two-sensor trial is stored, reloaded and
// exported in Chromium; the storage used and the times are reported.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
import { useServedApp, jointlab } from './support.mjs';

const app = useServedApp();
const work = mkdtempSync(join(tmpdir(), 'jointlab-size-'));

test('a 60-minute two-sensor trial stores, reloads and exports', { timeout: 600000 }, async (t) => {
  jointlab('simulate', '--scenario', 'session-60min', '--seed', '1', '-o', work);
  const file = join(work, 'session-60min.rec.csv');
  // Well-formed rows, as the command line counts them (the simulated link corrupts a few).
  const sourceRows = JSON.parse(jointlab('inspect', file, '--json')).sensors.reduce((n, s) => n + s.packets, 0);
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  await page.getByTestId('nav-patients').click();
  await page.getByTestId('patient-new').click();
  await page.getByTestId('patient-code').fill('CP-HOUR');
  await page.getByTestId('patient-save').click();
  await page.getByTestId('nav-trials').click();

  let started = Date.now();
  await page.getByTestId('import-file').setInputFiles(file);
  await page.getByTestId('trials-message').filter({ hasText: 'imported as trial' }).waitFor({ timeout: 300000 });
  const importS = (Date.now() - started) / 1000;
  const usage = await page.evaluate(async () => (await navigator.storage.estimate()).usage);

  await page.reload();
  started = Date.now();
  await page.getByTestId('nav-trials').click();
  // After a reload no patient is chosen for the user.
  await page.getByTestId('trials-patient').selectOption({ label: 'CP-HOUR' });
  const row = page.locator('[data-testid^="trial-"][data-status="imported"]').first();
  await row.waitFor({ timeout: 60000 });
  const reloadS = (Date.now() - started) / 1000;
  assert.equal(Number(await row.getAttribute('data-samples')), sourceRows, 'every row stored');

  started = Date.now();
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 300000 }), row.getByTestId('export-csv').click()]);
  const path = await download.path();
  const exportS = (Date.now() - started) / 1000;
  const exported = JSON.parse(jointlab('inspect', path, '--json'));
  assert.equal(exported.sensors.reduce((n, s) => n + s.packets, 0), sourceRows, 'every row exported');
  assert.equal(exported.malformed.total, 0, 'and nothing else');
  t.diagnostic(`60-min trial: ${sourceRows} rows, file ${(statSync(file).size / 1e6).toFixed(1)} MB; ` +
    `import ${importS.toFixed(1)} s, reload to list ${reloadS.toFixed(1)} s, export ${exportS.toFixed(1)} s, ` +
    `IndexedDB usage ${(usage / 1e6).toFixed(1)} MB`);
  await page.close();
});
