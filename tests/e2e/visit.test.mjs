// A therapist's whole two-sided visit in a real browser, once by keyboard
// alone and once by mouse: the clinic set, a patient made, both wrists
// recorded from a simulated dongle whose motion is known, and the visit
// report read. Its figures are checked against the simulator's truth
// (within the method's error) and against `jointlab summary` on the
// exported files (to 0.1 deg); each walk counts its presses and clicks, and
// axe-core audits the report and the trial view.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, readdirSync, mkdirSync, writeFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import { basename, join } from 'node:path';
import { tmpdir } from 'node:os';
import { useServedApp, screenshot, jointlab, pageWithFakeSerial, OUTPUT, wrap16 } from './support.mjs';

const app = useServedApp();
const work = mkdtempSync(join(tmpdir(), 'jointlab-visit-'));
const require = createRequire(import.meta.url);
const axeSource = readFileSync(require.resolve('axe-core/axe.min.js'), 'utf8');

/** Seconds each wrist is recorded for. */
const TRIAL_S = 22;
/**
 * The method's error class on a trial of the free wrist, deg: the RMSE of
 * the exported angles against the truth may not exceed it. The offline
 * method reads about 1 deg over a whole free-wrist recording
 * (docs/accuracy.md); a trial of TRIAL_S seconds has less to settle on.
 */
const METHOD_RMSE_DEG = 2.0;
/** What matching an exported sample to the truth's by host time may add, deg. */
const ALIGNMENT_DEG = 0.5;

/**
 * Drives the page as a person would, by keyboard alone or by mouse, and
 * counts what they press: Tab presses, other keys or clicks, and fields
 * typed in (a select picked from counts as two clicks by mouse).
 */
function walker(page, mode) {
  const counts = { tab: 0, keys: 0, clicks: 0, typed: 0 };
  const focused = () => page.evaluate(() => document.activeElement?.dataset?.testid ?? '');
  const isSelect = (id) => page.getByTestId(id).evaluate((el) => el.tagName === 'SELECT');
  const self = {
    counts,
    /** By keyboard: Tabs forward (or back with `back`) until `id` has the focus. */
    async tabTo(id, back = false) {
      for (let k = 0; k < 80; k += 1) {
        if ((await focused()) === id) return;
        await page.keyboard.press(back ? 'Shift+Tab' : 'Tab');
        counts.tab += 1;
      }
      throw new Error(`the keyboard never reaches ${id}`);
    },
    /** Activates a button or link. */
    async press(id, back = false) {
      if (mode === 'mouse') {
        await page.getByTestId(id).click();
        counts.clicks += 1;
        return;
      }
      await self.tabTo(id, back);
      await page.keyboard.press('Enter');
      counts.keys += 1;
    },
    /** Types into a field, or picks a select's option by its label's first letters. */
    async type(id, text, back = false) {
      if (mode === 'mouse') {
        if (await isSelect(id)) {
          const label = await page.getByTestId(id).evaluate((el, t) => [...el.options].find((o) => o.label.toLowerCase().startsWith(t.toLowerCase()))?.label, text);
          await page.getByTestId(id).selectOption({ label });
          counts.clicks += 2;
        } else {
          await page.getByTestId(id).fill(text);
          counts.clicks += 1;
          counts.typed += 1;
        }
        return;
      }
      await self.tabTo(id, back);
      await page.keyboard.type(text);
      counts.typed += 1;
    },
  };
  return self;
}

/** Seconds of the stream each wrist's motion lasts (a trial of TRIAL_S fits in it, after a still start). */
const MOTION_S = 26;

/**
 * One wrist's simulated free motion (a still start, then both planes), to
 * replay after `before` (the lines so far): each sensor's clock carries on
 * from where `before` left it, as the same sensors moved to the other
 * wrist would. Returns its lines ([offset ms, line]), each line -> its time
 * in this motion (s from its first hand sample), and the motion's truth.
 */
function wristMotion(seed, before) {
  const dir = join(work, `motion-${seed}`);
  jointlab('simulate', '--scenario', 'free-wrist', '--seed', String(seed), '--duration', String(MOTION_S), '-o', dir);
  const rows = readFileSync(join(dir, 'free-wrist.rec.csv'), 'utf8').split('\n')
    .filter((l) => l && !l.startsWith('#') && !l.startsWith('host_ms'))
    .map((row) => [parseFloat(row), row.slice(row.indexOf(',') + 1)]);
  const start = before.length ? before[before.length - 1][0] + 10 : 0;
  const lastStamp = {};
  for (const [, line] of before) {
    const [sensor, stamp] = line.split(',');
    lastStamp[sensor] = Number(stamp);
  }
  const firstStamp = {};
  const firstHand = rows.find(([, l]) => l.startsWith('11,'))[0];
  const lines = [];
  const times = new Map();
  for (const [host, payload] of rows) {
    const fields = payload.split(',');
    if (fields.length === 12 && lastStamp[fields[0]] !== undefined) {
      firstStamp[fields[0]] ??= Number(fields[1]);
      fields[1] = String(wrap16(Number(fields[1]) - firstStamp[fields[0]] + lastStamp[fields[0]] + 10));
    }
    const line = fields.join(',');
    lines.push([start + host - rows[0][0], `${line}\r\n`]);
    times.set(line, (host - firstHand) / 1000);
  }
  return { lines, times, truth: anglesOf(readFileSync(join(dir, 'free-wrist.truth.csv'), 'utf8')) };
}

/** (time s, flexion deg, deviation deg) rows of a CSV after its header line. */
function anglesOf(text) {
  return text.split('\n').filter((l) => /^[\d.]+,/.test(l)).map((l) => l.split(',').slice(0, 3).map(Number));
}

/** Extremes of (time, flexion, deviation) rows, named for the side (deviation positive = radial on a right hand). */
function rangeOf(rows, side) {
  const flexion = rows.map((r) => r[1]);
  const deviation = rows.map((r) => r[2]);
  const [towardsPlus, towardsMinus] = [Math.max(...deviation), -Math.min(...deviation)];
  return {
    flexion: Math.max(...flexion),
    extension: -Math.min(...flexion),
    radial_deviation: side === 'right' ? towardsPlus : towardsMinus,
    ulnar_deviation: side === 'right' ? towardsMinus : towardsPlus,
  };
}

/**
 * The exported angles against the truth, each sample matched to the truth's
 * at the same simulator time (`startS`: the trial's first hand sample):
 * the truth over the trial, and each plane's RMSE and largest error, deg.
 */
function againstTruth(truth, exported, startS) {
  const matched = [];
  let k = 0;
  for (const [t, flexion, deviation] of exported) {
    while (k + 1 < truth.length && truth[k + 1][0] <= t + startS) k += 1;
    matched.push([truth[k], flexion - truth[k][1], deviation - truth[k][2]]);
  }
  const rms = (e) => Math.sqrt(e.reduce((a, x) => a + x * x, 0) / e.length);
  const worst = (e) => Math.max(...e.map(Math.abs));
  const [flexion, deviation] = [matched.map((m) => m[1]), matched.map((m) => m[2])];
  return {
    truth: matched.map((m) => m[0]),
    rmse: { flexion: rms(flexion), deviation: rms(deviation) },
    worst: { flexion: worst(flexion), deviation: worst(deviation) },
  };
}

for (const mode of ['keyboard', 'mouse']) {
test(`a two-sided visit by ${mode}: the report matches the truth and the command line`, { timeout: 300000 }, async () => {
  // The left wrist's motion, then the right's: each trial starts still, as a therapist starts one.
  const motions = { left: wristMotion(3, []) };
  motions.right = wristMotion(4, motions.left.lines);
  const page = await pageWithFakeSerial(app.context, [...motions.left.lines, ...motions.right.lines]);
  await page.goto(app.server.url);
  const keys = walker(page, mode);
  const code = `CP-${mode.toUpperCase()}`;
  const started = Date.now();

  // Settings: the clinic's name and the clinician on the report.
  await keys.press('nav-settings');
  await keys.type('settings-clinic', 'Hand Therapy Clinic');
  await keys.type('settings-clinician', 'A. Therapist');
  await keys.press('settings-report-save');
  // A patient whose left wrist is the affected one.
  await keys.press('nav-patients', true);
  await keys.press('patient-new');
  await keys.type('patient-code', code);
  await keys.type('patient-side', 'l');
  await keys.press('patient-save');
  await page.getByTestId('patient-code-text').filter({ hasText: code }).first().waitFor();

  // Live: the dongle, the patient, then each wrist for TRIAL_S seconds.
  await keys.press('nav-live', true);
  await keys.press('connect');
  const connected = Date.now();
  await page.waitForSelector('[data-testid="sensor-status-12"][data-state="online"]', { timeout: 5000 });
  await keys.type('record-patient', code);
  assert.equal(await page.getByTestId('record-side').inputValue(), 'left', 'the side comes from the patient');
  for (const side of ['left', 'right']) {
    if (side === 'right') {
      await keys.type('record-side', 'r', true);
      // The straps moved to the right wrist: its motion has begun.
      await page.waitForTimeout(Math.max(0, motions.right.lines[0][0] + 500 - (Date.now() - connected)));
    }
    assert.equal(await page.getByTestId('record-side').inputValue(), side);
    await keys.press('record');
    await page.getByTestId('recording-banner').filter({ hasText: 'Recording' }).waitFor({ timeout: 5000 });
    // Focus moves to Stop once the bar shows it (the next frame): the next key press stops.
    await page.waitForFunction(() => document.activeElement?.dataset?.testid === 'stop', null, { timeout: 2000 })
      .catch(async () => assert.fail(`focus goes to Stop, not ${await page.evaluate(() => document.activeElement?.dataset?.testid)}`));
    await page.waitForTimeout(TRIAL_S * 1000);
    await keys.press('stop');
    await page.getByTestId('record-message').filter({ hasText: 'saved' }).waitFor({ timeout: 10000 });
  }

  // The trials: all exported at once, then the visit report.
  await keys.press('nav-trials', true);
  await keys.type('trials-patient', code);
  await page.locator('[data-testid^="trial-"][data-status="complete"]').nth(1).waitFor({ timeout: 10000 });
  const [bundle] = await Promise.all([page.waitForEvent('download'), keys.press('export-zip')]);
  await keys.press('visit-report-open');
  await page.getByTestId('visit-report').waitFor();
  const seconds = (Date.now() - started) / 1000;
  const walk = { mode, ...keys.counts, seconds: Math.round(seconds), recordingSeconds: 2 * TRIAL_S };
  mkdirSync(OUTPUT, { recursive: true });
  writeFileSync(join(OUTPUT, `visit-${mode}-walk.json`), JSON.stringify(walk, null, 2));
  console.log(`two-sided visit by ${mode}: ${JSON.stringify(walk)}`);
  assert.ok(seconds < 600, `the visit takes under 10 minutes: ${seconds} s`);

  assert.equal(await page.getByTestId('report-clinic').textContent(), 'Hand Therapy Clinic · A. Therapist');
  assert.equal(await page.getByTestId('visit-patient').textContent(), code);
  assert.equal(await page.getByTestId('visit-affected').textContent(), 'left');
  assert.equal(await page.getByTestId('progress-row').count(), 1, 'one visit');
  const cell = async (measure, which) => page.getByTestId(`visit-${measure}`).getByTestId(which).textContent();
  const shown = async (measure, side) => parseFloat(await cell(measure, `visit-${side}`));
  const flexion = { left: await shown('flexion', 'left'), right: await shown('flexion', 'right') };
  // Each side's plot, with its figures in words (the text equivalent) agreeing with the table.
  for (const side of ['left', 'right']) {
    const caption = page.getByTestId(`visit-plot-${side}`).getByTestId('visit-plot-text');
    await caption.filter({ hasText: 'flexion up to' }).waitFor({ timeout: 20000 });
    const text = await caption.textContent();
    assert.match(text, new RegExp(`^${side[0].toUpperCase()}${side.slice(1)} wrist: trial \\d+, flexion up to ${flexion[side].toFixed(1)}° and extension to ${(await shown('extension', side)).toFixed(1)}°$`), text);
    assert.equal(await page.getByTestId(`visit-plot-${side}`).locator('canvas[role="img"]').count(), 1);
  }
  // The page takes the difference of the full figures, the test of the shown ones: within a tenth.
  const difference = flexion.left - flexion.right;
  const shownDifference = await cell('flexion', 'visit-difference');
  assert.match(shownDifference, /^[+-]\d+\.\d°$/);
  assert.ok(Math.abs(parseFloat(shownDifference) - difference) <= 0.1 + 1e-9, `${shownDifference} against ${difference}`);

  // The exported files: each trial's window in the simulator's time, and `jointlab summary` on them.
  const folder = join(work, `bundle-${mode}`);
  mkdirSync(folder);
  execFileSync('unzip', ['-q', await bundle.path(), '-d', folder]);
  const recordings = join(folder, 'recordings');
  const raws = readdirSync(recordings).filter((f) => f.endsWith('.csv')).map((f) => join(recordings, f));
  const trials = {};
  for (const file of raws) {
    const text = readFileSync(file, 'utf8');
    const side = /^# side=(\w+)$/m.exec(text)?.[1];
    const { times: motionTimes, truth } = motions[side];
    const times = text.split('\n').filter((l) => /^[\d.]+,11,/.test(l)).map((l) => motionTimes.get(l.slice(l.indexOf(',') + 1).trimEnd())).filter((t) => t !== undefined);
    assert.ok(times.length > 100 * (TRIAL_S - 3), `${file}: its hand lines are the ${side} wrist's motion (${times.length})`);
    const processed = join(folder, 'processed', basename(file).replace(/\.csv$/, '_angles.csv'));
    trials[side] = againstTruth(truth, anglesOf(readFileSync(processed, 'utf8')), times[0]);
  }
  assert.deepEqual(Object.keys(trials).sort(), ['left', 'right'], 'one trial per side');
  const lines = jointlab('summary', recordings).trim().split('\n');
  const header = lines[0].split(',');
  const bySide = Object.fromEntries(lines.slice(1).map((l) => l.split(',')).map((c) => [c[header.indexOf('side')], c]));
  const report = [];
  const failures = [];
  for (const side of ['left', 'right']) {
    const { truth: during, rmse, worst } = trials[side];
    const expected = rangeOf(during, side);
    const repetitions = Number(bySide[side][header.indexOf('repetitions')]);
    if (!(repetitions >= 3)) failures.push(`${side}: ${repetitions} repetitions, not 3 or more`);
    for (const [measure, column, plane] of [['flexion', 'max_flexion_deg', 'flexion'], ['extension', 'max_extension_deg', 'flexion'], ['radial_deviation', 'max_radial_deg', 'deviation'], ['ulnar_deviation', 'max_ulnar_deg', 'deviation']]) {
      const figure = await shown(measure, side);
      const cli = Number(bySide[side][header.indexOf(column)]);
      const row = { side, measure, report: figure, summary: cli, truth: Number(expected[measure].toFixed(2)), rmse: Number(rmse[plane].toFixed(2)), worst: Number(worst[plane].toFixed(2)) };
      report.push(row);
      if (Math.abs(figure - cli) > 0.051) failures.push(`${measure} ${side}: report ${figure}, summary ${cli}`);
      if (rmse[plane] > METHOD_RMSE_DEG) failures.push(`${side} ${plane}: the method's RMSE ${rmse[plane]} deg`);
      // An extreme can be off the truth's by no more than the largest error of a sample.
      if (Math.abs(figure - expected[measure]) > worst[plane] + ALIGNMENT_DEG) failures.push(`${measure} ${side}: report ${figure}, truth ${expected[measure]}`);
    }
  }
  writeFileSync(join(OUTPUT, `visit-${mode}-against-truth.json`), JSON.stringify(report, null, 2));
  console.log(`visit report against the truth: ${JSON.stringify(report)}`);
  assert.deepEqual(failures, [], 'the report agrees with the command line and the truth');

  // axe-core on the report and on a trial view with its selection and markers.
  await page.evaluate(axeSource);
  const serious = async (where) => {
    const found = await page.evaluate(async () => (await window.axe.run(document, { resultTypes: ['violations'] })).violations.filter((v) => ['serious', 'critical'].includes(v.impact)).map((v) => `${v.id}: ${v.nodes.map((n) => n.target.join(' ')).slice(0, 3)}`));
    return found.map((v) => `${where}: ${v}`);
  };
  const violations = await serious('visit report');
  await page.emulateMedia({ media: 'print' });
  await screenshot(page, `visit-report-${mode}`);
  assert.ok(!(await page.getByTestId('visit-print').isVisible()), 'no buttons on paper');
  // On paper, A4 and US Letter with 10 mm margins: nothing wider than the page, at most three pages.
  for (const [format, widthMm] of [['A4', 210], ['Letter', 215.9]]) {
    const printable = Math.floor(((widthMm - 20) / 25.4) * 96);
    await page.setViewportSize({ width: printable, height: 900 });
    const right = await page.getByTestId('visit-report').evaluate((report) => Math.max(...[...report.querySelectorAll('*')].map((e) => e.getBoundingClientRect().right)));
    assert.ok(right <= printable + 1, `${format}: the report reaches ${right} px of ${printable}`);
    const pdf = await page.pdf({ format });
    const pages = (pdf.toString('latin1').match(/\/Type\s*\/Page[^s]/g) ?? []).length;
    assert.ok(pages >= 1 && pages <= 3, `${format}: ${pages} pages`);
  }
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.emulateMedia({ media: 'screen' });
  await page.getByTestId('visit-report-open').click(); // closes it
  await page.locator('[data-testid^="trial-"][data-status="complete"]').first().getByTestId('trial-open').click();
  await page.getByTestId('rom-table').waitFor({ timeout: 30000 });
  await page.getByTestId('selection-shown').waitFor();
  violations.push(...(await serious('trial view')));
  assert.deepEqual(violations, [], 'no serious or critical violation');
  await page.close();
});
}
