// Which wrist a trial measured, in a real browser: it defaults from the
// patient's affected side, can be changed before Record and edited after,
// and names deviation radial or ulnar live, in the trial view and in the
// summary export, the two names swapping with the side.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { gunzipSync } from 'node:zlib';
import { join } from 'node:path';
import { useServedApp, screenshot, startDemo, openTrials, download, createPatient } from './support.mjs';

const app = useServedApp();

const selectedLabel = (locator) => locator.evaluate((el) => el.selectedOptions[0]?.textContent ?? '');
const degrees = async (page, id) => Number.parseFloat(await page.getByTestId(id).textContent());

test('the wrist measured defaults from the patient, names deviation, and is editable afterwards', async () => {
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  await createPatient(page, 'CP-SIDE', undefined, 'left');

  await startDemo(page);
  assert.equal(await selectedLabel(page.getByTestId('record-side')), '(not recorded)', 'no patient, no side');
  await page.getByTestId('record-patient').selectOption({ label: 'CP-SIDE' });
  assert.equal(await selectedLabel(page.getByTestId('record-side')), 'Left', 'from the affected side');

  // Live, once the joint is identified, deviation is named for the left wrist.
  await page.waitForSelector('[data-testid="live-angle"][data-state="live"]', { timeout: 30000 });
  await page.waitForFunction(() => /^(radial|ulnar)$/.test(document.querySelector('[data-testid="live-deviation-name"]').textContent), null, { timeout: 5000 });
  const signed = Number(await page.getByTestId('live-deviation').getAttribute('data-deviation-deg'));
  const shown = await page.getByTestId('live-deviation-name').textContent();
  // Positive deviation is towards the little finger on a left hand.
  if (Math.abs(signed) > 0.5) assert.equal(shown, signed > 0 ? 'ulnar' : 'radial', `${signed} deg on a left wrist`);
  assert.match(await page.getByTestId('live-flexion-name').textContent(), /^(flexion|extension)$/);

  await page.getByTestId('record').click();
  await page.getByTestId('recording-banner').waitFor({ timeout: 5000 });
  assert.equal(await page.getByTestId('banner-side').textContent(), 'left wrist');
  assert.ok(await page.getByTestId('record-side').isDisabled(), 'the side is fixed while recording');
  await page.waitForFunction(() => Number(document.querySelector('[data-testid="record-samples"]').dataset.stored) > 800, null, { timeout: 20000 });
  await page.getByTestId('stop').click();
  await page.getByTestId('record-message').filter({ hasText: 'saved' }).waitFor({ timeout: 10000 });

  await openTrials(page, 'CP-SIDE');
  const row = page.locator('[data-testid^="trial-"][data-status="complete"]').first();
  await row.waitFor({ timeout: 10000 });
  assert.equal(await row.getByTestId('trial-row-side').textContent(), 'left');
  await row.getByTestId('trial-open').click();
  await page.getByTestId('rom-table').waitFor({ timeout: 30000 });
  assert.equal(await selectedLabel(page.getByTestId('trial-side')), 'Left');
  const left = { radial: await degrees(page, 'rom-radial'), ulnar: await degrees(page, 'rom-ulnar') };
  assert.ok(Number.isFinite(left.radial) && Number.isFinite(left.ulnar), JSON.stringify(left));
  const range = await degrees(page, 'rom-deviation-range');
  assert.ok(Math.abs(range - (left.radial + left.ulnar)) < 0.15, `${range} against ${left.radial} + ${left.ulnar}`);
  assert.ok(range > 5, `the demo deviates: ${range}`);
  // Beside the published normal values, with the source named.
  assert.match(await page.getByTestId('rom-normal-source').textContent(), /^Normal \(AAOS 1965\)$/);
  assert.equal(await page.getByTestId('rom-deviation-note').textContent(), '', 'named: nothing to explain');
  await screenshot(page, 'trial-sides');

  // The other wrist: the same extremes, the names swapped, stored.
  await page.getByTestId('trial-side').selectOption('right');
  await page.getByTestId('trial-side-message').filter({ hasText: 'Side saved' }).waitFor({ timeout: 5000 });
  assert.equal(await degrees(page, 'rom-radial'), left.ulnar);
  assert.equal(await degrees(page, 'rom-ulnar'), left.radial);
  const summary = await download(page, page.getByTestId('export-summary'));
  const [header, first] = summary.text.trim().split('\n').map((l) => l.split(','));
  const cell = (name) => first[header.indexOf(name)];
  assert.equal(cell('side'), 'right');
  // The page shows one decimal of the figure the summary gives in full.
  const near = (a, b) => Math.abs(a - b) <= 0.05 + 1e-9;
  assert.ok(near(Number(cell('max_radial_deg')), left.ulnar), `${cell('max_radial_deg')} against ${left.ulnar}`);
  assert.ok(near(Number(cell('max_ulnar_deg')), left.radial), `${cell('max_ulnar_deg')} against ${left.radial}`);
  assert.equal(cell('deviation'), 'measured');

  // Not recorded: the extremes stay, unnamed, and the reason is said.
  await page.getByTestId('trial-side').selectOption('');
  await page.getByTestId('rom-deviation-note').filter({ hasText: 'side not recorded' }).waitFor({ timeout: 5000 });
  assert.equal(await degrees(page, 'rom-deviation-range'), range, 'the arc stays');

  await page.reload();
  await openTrials(page, 'CP-SIDE');
  assert.equal(await page.locator('[data-testid^="trial-"][data-status="complete"]').first().getByTestId('trial-row-side').textContent(), '—', 'the edit was stored');
  await page.close();
});

test('what the method could not tell is said beside the figures and in the visit report', async (t) => {
  const real = join(import.meta.dirname, '../../../shared/data/real/openaxes-triangle-200.rec.csv.gz');
  if (!existsSync(real)) {
    t.skip('../shared/data/real is not here');
    return;
  }
  // A robot's hinge with the sensors strapped on anyhow: flexion alone, its sign unknown.
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  await createPatient(page, 'CP-HINGE', undefined, 'right');
  await openTrials(page, 'CP-HINGE');
  await page.getByTestId('import-file').setInputFiles({ name: 'hinge.csv', mimeType: 'text/csv', buffer: gunzipSync(readFileSync(real)) });
  await page.getByTestId('trials-message').filter({ hasText: 'imported as trial' }).waitFor({ timeout: 30000 });
  const row = page.locator('[data-testid^="trial-"][data-status="imported"]').first();
  assert.match(await row.getByTestId('trial-row-caveats').textContent(), /sign unknown/);
  await page.getByTestId('visit-report-open').click();
  const remarks = await page.getByTestId('visit-remark').allTextContents();
  assert.ok(remarks.some((r) => /^Trial \d+: sign unknown/.test(r)), JSON.stringify(remarks));
  assert.ok(!remarks.some((r) => /hinge only/.test(r)), 'the hinge has its own line');
  await page.close();
});
