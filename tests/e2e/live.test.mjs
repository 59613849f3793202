// The Live page in a real browser: the demo, and a fake navigator.serial
// replaying a simulated recording at real speed.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { gunzipSync } from 'node:zlib';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
import { useServedApp, screenshot, jointlab, replayOf, asV2, pageWithFakeSerial, createPatient, chooseRecordPatient, openTrials, download } from './support.mjs';

const app = useServedApp();
const work = mkdtempSync(join(tmpdir(), 'jointlab-live-'));

test('the demo streams simulated sensors through the decoder', async () => {
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  await page.getByTestId('demo').click();
  for (const id of ['11', '12']) {
    await page.waitForSelector(`[data-testid="sensor-status-${id}"][data-state="online"]`, { timeout: 10000 });
  }
  // Until the motion shows the joint, no number: the reason is said instead.
  await page.waitForSelector('[data-testid="live-model"][data-model="identifying"]', { timeout: 15000 });
  assert.equal(await page.getByTestId('live-angle').textContent(), '…');
  assert.match(await page.getByTestId('live-angle').getAttribute('class'), /provisional/);
  assert.match(await page.getByTestId('live-model').textContent(), /move the wrist/);
  // The demo's free wrist turns about both axes: the two-axis model, a number, no caveat.
  await page.waitForSelector('[data-testid="live-model"][data-model="wrist"]', { timeout: 30000 });
  await page.waitForFunction(() => /^-?\d+\.\d°$/.test(document.querySelector('[data-testid="live-angle"]').textContent), null, { timeout: 5000 });
  assert.doesNotMatch(await page.getByTestId('live-angle').getAttribute('class'), /provisional/);
  assert.equal(await page.getByTestId('live-caveats').textContent(), '');
  // The garbage the simulated dongle prints at connect is counted, not fatal.
  assert.match(await page.getByTestId('malformed-count').textContent(), /skipped: [1-9]/);
  await page.waitForTimeout(4000);
  await screenshot(page, 'live-demo');
  await page.getByTestId('demo').click();
  await page.waitForSelector('[data-testid="sensor-status-11"][data-state="offline"]', { timeout: 5000 });
  await page.close();
});

test('a replayed dongle stream: states, angle agreeing with the command line, unplug and replug', async () => {
  jointlab('simulate', '--scenario', 'fixed-angle-60', '--seed', '4', '-o', work);
  const recording = join(work, 'fixed-angle-60.rec.csv');
  const offline = new Map(
    jointlab('angles', recording, '--method', 'best-streaming')
      .trim()
      .split('\n')
      .slice(1)
      .map((l) => l.split(',').map(Number))
      .map(([t, flexion]) => [t.toFixed(3), flexion]),
  );
  const page = await pageWithFakeSerial(app.context, replayOf(recording));
  await page.goto(app.server.url);
  await page.getByTestId('connect').click();
  await page.waitForSelector('[data-testid="sensor-status-11"][data-state="online"]', { timeout: 5000 });
  await page.waitForSelector('[data-testid="sensor-status-12"][data-state="online"]', { timeout: 5000 });
  const asked = await page.evaluate(() => window.__fakeSerial.requestOptions);
  assert.ok(asked.filters.some((f) => f.usbVendorId === 0x2341), 'filters name the Arduino vendor');
  assert.equal(await page.evaluate(() => window.__fakeSerial.baudRate), 115200);

  // The live view runs the best method's streaming form: at each checkpoint the live angle
  // equals the command line's at its time (clocks are fitted as the packets come, so not to the bit).
  // The live view shows no number while it identifies the joint (some 13 s here): the
  // checkpoints come 2, 5 and 8 s after it names the wrist model, in a 23 s trial.
  await page.waitForSelector('[data-testid="live-model"][data-model="wrist"]', { timeout: 20000 });
  for (const wait of [2000, 3000, 3000]) {
    await page.waitForTimeout(wait);
    const { text, time } = await page.evaluate(() => {
      const el = document.querySelector('[data-testid="live-angle"]');
      return { text: el.textContent, time: el.dataset.timeS };
    });
    const live = parseFloat(text);
    const expected = offline.get(time);
    assert.ok(expected !== undefined, `offline output has time ${time}`);
    assert.ok(Math.abs(live - expected) <= 1.0, `at ${time}s: live ${live} vs offline ${expected}`);
  }
  await screenshot(page, 'live-serial');

  await page.evaluate(() => window.__fakeSerial.unplug());
  await page.waitForSelector('[data-testid="sensor-status-11"][data-state="offline"]', { timeout: 5000 });
  assert.match(await page.getByTestId('connection-message').textContent(), /disconnected/i);

  await page.evaluate(() => window.__fakeSerial.replug());
  await page.waitForSelector('[data-testid="sensor-status-11"][data-state="online"]', { timeout: 5000 });
  assert.equal(await page.evaluate(() => window.__fakeSerial.opens), 2);
  await page.close();
});

test('a real robot hinge with the sensors strapped on anyhow: the live view settles on a hinge and says the sign is unknown', async (t) => {
  const real = join(import.meta.dirname, '../../../shared/data/real/openaxes-triangle-200.rec.csv.gz');
  if (!existsSync(real)) {
    t.skip('../shared/data/real is not here');
    return;
  }
  const recording = join(work, 'openaxes-triangle-200.rec.csv');
  writeFileSync(recording, gunzipSync(readFileSync(real)));
  const page = await pageWithFakeSerial(app.context, replayOf(recording));
  await page.goto(app.server.url);
  await page.getByTestId('connect').click();
  await page.waitForSelector('[data-testid="live-model"][data-model="hinge"]', { timeout: 30000 });
  assert.match(await page.getByTestId('live-model').textContent(), /Hinge model: flexion only/);
  const caveats = await page.getByTestId('live-caveats').textContent();
  assert.match(caveats, /sign unknown/i);
  assert.match(caveats, /deviation not measured/i);
  // Its axis lies along both sensors' z, where the contract's placement puts deviation.
  assert.match(caveats, /flexion or deviation: cannot tell/i);
  assert.equal(await page.getByTestId('live-flexion-name').textContent(), 'flexion or deviation: cannot tell');
  await screenshot(page, 'live-hinge');
  // "This is flexion", pressed while the robot holds the joint bent: the
  // sign is the user's now, the zero still unknown.
  await page.waitForFunction(() => Math.abs(parseFloat(document.querySelector('[data-testid="live-angle"]').textContent)) > 20, null, { timeout: 30000 });
  const before = parseFloat(await page.getByTestId('live-angle').textContent());
  await page.getByTestId('this-is-flexion').click();
  assert.match(await page.getByTestId('live-sign-message').textContent(), /^Flexion set/);
  await page.getByTestId('live-caveats').filter({ hasText: /zero unknown/i }).waitFor({ timeout: 2000 });
  assert.doesNotMatch(await page.getByTestId('live-caveats').textContent(), /sign unknown/i);
  assert.match(await page.getByTestId('live-caveats').textContent(), /flexion or deviation/i);
  const after = parseFloat(await page.getByTestId('live-angle').textContent());
  assert.ok(after > 0 && Math.abs(after - Math.abs(before)) < 15, `flexed: ${before} then ${after}`);
  await page.close();
});

test('the peak hold keeps the extremes the rig reached, lets go on Reset, and the readout fills the screen', async () => {
  jointlab('simulate', '--scenario', 'pan-tilt-250ms', '--seed', '1', '-o', work);
  const truth = readFileSync(join(work, 'pan-tilt-250ms.truth.csv'), 'utf8').trim().split('\n').slice(1).map((l) => Number(l.split(',')[1]));
  const [lowest, highest] = [Math.min(...truth), Math.max(...truth)];
  const page = await pageWithFakeSerial(app.context, replayOf(join(work, 'pan-tilt-250ms.rec.csv')));
  await page.goto(app.server.url);
  await page.getByTestId('connect').click();
  const peaks = page.getByTestId('live-peaks');
  // The whole replay (26 s): the rig sweeps 90 to -30 deg again and again.
  await page.waitForSelector('[data-testid="live-angle"][data-state="lost"]', { timeout: 45000 });
  const held = { flexion: Number(await peaks.getAttribute('data-max-flexion-deg')), extension: Number(await peaks.getAttribute('data-max-extension-deg')) };
  assert.ok(Math.abs(held.flexion - highest) < 4, `held flexion ${held.flexion} against the rig's ${highest}`);
  assert.ok(Math.abs(held.extension + lowest) < 4, `held extension ${held.extension} against the rig's ${-lowest}`);
  assert.match(await peaks.textContent(), /^Peak hold: flexion \d+\.\d°, extension \d+\.\d°/);
  await page.getByTestId('peaks-reset').click();
  await peaks.filter({ hasText: 'no angle yet' }).waitFor({ timeout: 2000 });
  await page.getByTestId('live-fullscreen').click();
  await page.waitForFunction(() => document.fullscreenElement?.dataset.testid === 'live-readout', null, { timeout: 2000 });
  // Headless Chromium's full-screen viewport is not the page's: the click is dispatched.
  await page.getByTestId('live-fullscreen').dispatchEvent('click');
  await page.waitForFunction(() => document.fullscreenElement === null, null, { timeout: 2000 });
  await page.close();
});

test("a sensor's low battery and its IMU fault are said in words on its card, and the fault's word goes when it ends", async () => {
  jointlab('simulate', '--scenario', 'fixed-angle-30', '--seed', '8', '-o', join(work, 'v2'));
  // The hand (11) at 15 %, its IMU not answering from 3 s to 4 s; the forearm fine.
  const lines = asV2(replayOf(join(work, 'v2', 'fixed-angle-30.rec.csv')), (sensor, ms) => ({
    battery: sensor === '11' ? 15 : 90,
    flags: sensor === '11' && ms >= 3000 && ms < 4000 ? 1 : 0,
  }));
  const page = await pageWithFakeSerial(app.context, lines);
  await page.goto(app.server.url);
  await page.getByTestId('connect').click();
  await page.waitForSelector('[data-testid="sensor-status-12"][data-state="online"]', { timeout: 5000 });
  const hand = page.getByTestId('sensor-warnings-11');
  await hand.filter({ hasText: 'Battery low (15 %)' }).waitFor({ timeout: 5000 });
  assert.ok(!(await page.getByTestId('sensor-warnings-12').isVisible()), 'nothing to say of the forearm');
  await hand.filter({ hasText: 'Motion sensor not answering: its samples are left out of the angle' }).waitFor({ timeout: 6000 });
  await screenshot(page, 'live-sensor-warnings');
  // Two seconds after the last flagged packet the fault is no longer said; the battery still is.
  await page.waitForFunction(() => !/not answering/.test(document.querySelector('[data-testid="sensor-warnings-11"]').textContent), null, { timeout: 6000 });
  assert.match(await hand.textContent(), /Battery low \(15 %\)/);
  assert.equal(await page.getByTestId('malformed-count').textContent(), 'Malformed lines skipped: 1', 'the v2 lines are read (the garbage at connect aside)');
  await page.close();
});

test('a trial recorded from v2 lines keeps their status columns, and its IMU-error samples are left out and said in words', async () => {
  jointlab('simulate', '--scenario', 'fixed-angle-30', '--seed', '9', '-o', join(work, 'v2-trial'));
  const lines = asV2(replayOf(join(work, 'v2-trial', 'fixed-angle-30.rec.csv')), (sensor, ms) => ({
    battery: sensor === '11' ? 42 : 255,
    flags: sensor === '11' && ms >= 5000 && ms < 5500 ? 1 : 0,
  }));
  const page = await pageWithFakeSerial(app.context, lines);
  await page.goto(app.server.url);
  await createPatient(page, 'V2-TRIAL');
  await chooseRecordPatient(page, 'V2-TRIAL');
  await page.getByTestId('connect').click();
  await page.waitForSelector('[data-testid="sensor-status-12"][data-state="online"]', { timeout: 5000 });
  await page.getByTestId('record').click();
  // Past the fault (the replay's 5.0 to 5.5 s) and a little more.
  await page.waitForFunction(() => Number(document.querySelector('[data-testid="record-samples"]').dataset.samples) > 1500, null, { timeout: 20000 });
  await page.getByTestId('stop').click();
  await page.getByTestId('record-message').filter({ hasText: 'saved' }).waitFor({ timeout: 10000 });
  await openTrials(page, 'V2-TRIAL');
  const row = page.locator('[data-testid^="trial-"][data-status="complete"]').first();
  const { text } = await download(page, row.getByTestId('export-csv'));
  const lines2 = text.split('\n');
  assert.ok(lines2.includes('host_ms,sensor,timestamp,ax,ay,az,gx,gy,gz,mx,my,mz,seq,battery_pct,flags'), 'the long header');
  const hand = lines2.filter((l) => /^[\d.]+,11,/.test(l)).map((l) => l.split(','));
  const forearm = lines2.filter((l) => /^[\d.]+,12,/.test(l)).map((l) => l.split(','));
  assert.ok(hand.length > 500 && hand.every((f) => f.length === 15 && f[13] === '42'), 'the hand: battery 42 %');
  assert.ok(forearm.every((f) => f.length === 15 && f[13] === ''), 'the forearm: battery unknown');
  const flagged = hand.filter((f) => f[14] === '1').length;
  assert.ok(flagged >= 45 && flagged <= 55, `the flagged packets kept: ${flagged}`);
  // The same file through the command line: the flagged samples are not angles.
  const path = join(work, 'v2-trial', 'exported.csv');
  writeFileSync(path, text);
  const angleRows = jointlab('angles', path).trim().split('\n').length - 1;
  assert.equal(angleRows, hand.length - flagged);
  await row.getByTestId('trial-open').click();
  const flags = page.getByTestId('quality-flags');
  await flags.filter({ hasText: 'motion sensor failing' }).waitFor({ timeout: 20000 });
  assert.match(await flags.textContent(), new RegExp(`the hand sensor reported its motion sensor failing from 0:0\\d to 0:0\\d \\(${flagged} samples, values frozen\\): those samples were left out of the angles`));
  await page.close();
});

test("the project's dongle's counter line shows under the sensors, not as malformed", async () => {
  const lines = [
    [0, '11,100,0,0,16384,0,0,0,0,0,0\r\n'],
    [10, '12,100,0,0,16384,0,0,0,0,0,0\r\n'],
    [20, 'dongle,received=41,corrupted=2,dropped=3\r\n'],
  ];
  const page = await pageWithFakeSerial(app.context, lines);
  await page.goto(app.server.url);
  await page.getByTestId('connect').click();
  const report = page.getByTestId('dongle-report');
  await report.waitFor({ state: 'visible', timeout: 5000 });
  assert.equal(await report.textContent(), 'Receiver: 41 packets received, 2 corrupted, 3 dropped on the radio link');
  assert.match(await page.getByTestId('malformed-count').textContent(), /skipped: 0$/);
  await page.close();
});

test('without Web Serial the app says which browsers have it, and the demo still works', async () => {
  const page = await app.context.newPage();
  await page.addInitScript(() => {
    Object.defineProperty(Navigator.prototype, 'serial', { get: () => undefined, configurable: true });
  });
  await page.goto(app.server.url);
  await page.getByTestId('connect').click();
  await page.waitForFunction(() => /Chrome/.test(document.querySelector('[data-testid="connection-message"]').textContent));
  assert.match(await page.getByTestId('connection-message').textContent(), /Edge/);
  await page.getByTestId('demo').click();
  await page.waitForSelector('[data-testid="sensor-status-11"][data-state="online"]', { timeout: 10000 });
  await page.close();
});

test('a cancelled picker and a busy port each get a plain message, and nothing freezes', async () => {
  const cancelled = await pageWithFakeSerial(app.context, [], null, { requestError: 'NotFoundError' });
  await cancelled.goto(app.server.url);
  await cancelled.getByTestId('connect').click();
  await cancelled.waitForFunction(() => /No port was chosen/.test(document.querySelector('[data-testid="connection-message"]').textContent));
  await cancelled.getByTestId('demo').click();
  await cancelled.waitForSelector('[data-testid="sensor-status-11"][data-state="online"]', { timeout: 10000 });
  await cancelled.close();

  const busy = await pageWithFakeSerial(app.context, [], null, { openError: 'InvalidStateError' });
  await busy.goto(app.server.url);
  await busy.getByTestId('connect').click();
  await busy.waitForFunction(() => /could not be opened/.test(document.querySelector('[data-testid="connection-message"]').textContent));
  assert.match(await busy.getByTestId('connection-message').textContent(), /in use by another program or tab, or permission was refused/);
  await busy.close();
});

test('a silent port disconnects cleanly, and a reload reopens the granted port at the baud rate it last opened at', async () => {
  jointlab('simulate', '--scenario', 'fixed-angle-60', '--seed', '4', '-o', work);
  // Three seconds of lines, then silence: the reader waits on a port that says nothing.
  const replay = replayOf(join(work, 'fixed-angle-60.rec.csv')).filter(([offset]) => offset < 3000);
  const page = await pageWithFakeSerial(app.context, replay);
  await page.goto(app.server.url);
  await page.getByTestId('nav-settings').click();
  await page.getByTestId('baud').selectOption('500000');
  await page.getByTestId('nav-live').click();
  await page.getByTestId('connect').click();
  await page.waitForSelector('[data-testid="sensor-status-11"][data-state="online"]', { timeout: 5000 });
  assert.equal(await page.evaluate(() => window.__fakeSerial.baudRate), 500000);
  await page.waitForSelector('[data-testid="sensor-status-11"][data-state="stale"]', { timeout: 10000 });
  await page.getByTestId('disconnect').click();
  await page.getByTestId('connection-message').filter({ hasText: 'Disconnected from the receiver' }).waitFor({ timeout: 5000 });
  assert.equal(await page.evaluate(() => window.__fakeSerial.closes), 1, 'the port closed');

  // A reload: the granted port reopens by itself, at the rate chosen before.
  await page.reload();
  await page.getByTestId('connection-message').filter({ hasText: 'Connected to the receiver' }).waitFor({ timeout: 5000 });
  assert.equal(await page.evaluate(() => window.__fakeSerial.baudRate), 500000);
  await page.getByTestId('nav-settings').click();
  assert.equal(await page.getByTestId('baud').inputValue(), '500000');
  // The rate is the port's: another receiver's 115200 chosen since does
  // not change what this one (USB 2341:0043) reopens at.
  await page.getByTestId('baud').selectOption('115200');
  await page.getByTestId('nav-live').click();
  await page.reload();
  await page.getByTestId('connection-message').filter({ hasText: 'Connected to the receiver' }).waitFor({ timeout: 5000 });
  assert.equal(await page.evaluate(() => window.__fakeSerial.baudRate), 500000);
  assert.equal(await page.evaluate(() => localStorage.getItem('jointlab.baud.2341:0043')), '500000');
  await page.close();
});
