// The release build hosted under a site's sub-path (as a hospital server
// would put it beside other tools): every file it asks for is under that
// path, it runs the demo, and its service worker installs there; and the
// archive scripts/package.sh makes, unpacked and served the same way.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';
import { execFileSync } from 'node:child_process';
import { basename, join } from 'node:path';
import { tmpdir } from 'node:os';
import { ROOT, DIST, serveDist, fetchedByPage, launchBrowser, startDemo, jointlab, replayOf, pageWithFakeSerial, createPatient, chooseRecordPatient, openTrials, download } from './support.mjs';

/** The first load's wasm, gzip -9, at most (bytes): 700 KiB (issue 25). */
const FIRST_LOAD_GZIP_MAX = 700 * 1024;

test('the first load is the app alone: at most 700 KiB of gzip wasm, no file module', async () => {
  const gzip = gzipSync(readFileSync(join(DIST, 'jointlab-app_bg.wasm')), { level: 9 }).length;
  console.log(`first-load wasm: ${gzip} bytes gzip -9 (at most ${FIRST_LOAD_GZIP_MAX})`);
  assert.ok(gzip <= FIRST_LOAD_GZIP_MAX, `the app's wasm is ${gzip} bytes gzip, over ${FIRST_LOAD_GZIP_MAX}`);
  const server = await serveDist();
  const context = await launchBrowser();
  try {
    const page = await context.newPage();
    await page.goto(server.url);
    await page.getByTestId('app-title').waitFor();
    const fetched = await fetchedByPage(page);
    assert.ok(fetched.some((f) => f.endsWith('/jointlab-app_bg.wasm')), `the app's wasm: ${fetched}`);
    assert.ok(!fetched.some((f) => f.includes('jointlab-files')), `no file module before a file needs it: ${fetched}`);
  } finally {
    await context.close();
    await server.close();
  }
});

test('served from a sub-path, the app loads only from it and runs the demo', async () => {
  const server = await serveDist(undefined, '/tools/jointlab/');
  const context = await launchBrowser();
  try {
    const page = await context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(server.url);
    await page.getByTestId('app-title').waitFor();
    await startDemo(page);
    await page.waitForSelector('[data-testid="live-angle"][data-state="live"]', { timeout: 30000 });
    const scope = await page.evaluate(async () => (await navigator.serviceWorker.ready).scope);
    assert.equal(new URL(scope).pathname, '/tools/jointlab/', 'the offline worker is scoped to the sub-path');
    const outside = server.requests.filter((path) => !path.startsWith('/tools/jointlab/'));
    assert.deepEqual(outside, [], 'nothing asked for outside the sub-path');
    assert.ok(server.requests.includes('/tools/jointlab/jointlab-app_bg.wasm'), `the wasm from the sub-path: ${server.requests}`);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
    await server.close();
  }
});

test('the packaged archive, unpacked under a sub-path, records from a dongle and works offline', { timeout: 120000 }, async () => {
  const out = mkdtempSync(join(tmpdir(), 'jointlab-package-'));
  const archive = execFileSync(join(ROOT, 'scripts/package.sh'), ['--no-build', '--out', out], { encoding: 'utf8' }).trim().split('\n').at(-1);
  const name = basename(archive).replace(/\.tar\.gz$/, '');
  assert.match(name, /^jointlab-\d+\.\d+\.\d+(\+[0-9a-f]+(-dirty)?)?$/, 'a versioned name');
  execFileSync('sha256sum', ['--check', '--quiet', `${name}.tar.gz.sha256`], { cwd: out }); // throws on a mismatch
  execFileSync('tar', ['-xzf', archive, '-C', out]);
  const server = await serveDist(join(out, name), '/clinic/jointlab/');
  const context = await launchBrowser();
  try {
    jointlab('simulate', '--scenario', 'fixed-angle-30', '--seed', '2', '-o', out);
    const page = await pageWithFakeSerial(context, replayOf(join(out, 'fixed-angle-30.rec.csv')));
    await page.goto(server.url);
    await page.evaluate(() => navigator.serviceWorker.ready);
    await page.reload(); // now controlled by the service worker
    await createPatient(page, 'CP-HOSTED');
    await chooseRecordPatient(page, 'CP-HOSTED');
    await page.getByTestId('connect').click();
    await page.waitForSelector('[data-testid="sensor-status-12"][data-state="online"]', { timeout: 5000 });
    await page.getByTestId('record').click();
    await page.waitForTimeout(3000);
    await page.getByTestId('stop').click();
    await page.getByTestId('record-message').filter({ hasText: 'saved' }).waitFor({ timeout: 10000 });
    await openTrials(page, 'CP-HOSTED');
    const { text } = await download(page, page.getByTestId('export-csv').first());
    assert.ok(text.split('\n').filter((l) => /^[\d.]+,1[12],/.test(l)).length > 400, 'the export holds the trial');
    assert.deepEqual(server.requests.filter((path) => !path.startsWith('/clinic/jointlab/')), [], 'nothing asked for outside the sub-path');
    // Offline: the hosted app loads from its worker, keeps its trials and runs.
    await context.setOffline(true);
    await page.reload();
    await page.getByTestId('app-title').waitFor({ timeout: 10000 });
    await openTrials(page, 'CP-HOSTED');
    await page.locator('[data-testid^="trial-"][data-status="complete"]').first().waitFor({ timeout: 5000 });
    // The file module too: the workbook is written offline.
    const book = await download(page, page.getByTestId('export-xlsx'));
    assert.equal(readFileSync(book.path).subarray(0, 2).toString(), 'PK', 'an XLSX offline');
    await startDemo(page);
    await page.waitForSelector('[data-testid="live-angle"][data-state="live"]', { timeout: 30000 });
  } finally {
    await context.close();
    await server.close();
  }
});
