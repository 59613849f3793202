// The live view under the performance test's load (four sensors at 100 Hz),
// measured: the main thread's busy, script, layout and style shares over
// MEASURE_SECONDS (15 by default; CDP Performance metrics) for each build given,
// in turns, ROUNDS times (2 by default), each round with the harness's floor
// (the same replay read on an empty page). PROFILE=1 adds the JS sampling
// profile's top self times. Builds are dist folders (`trunk build --release`;
// another commit's with `--dist`):
//   node scripts/dev/profile-live.mjs [DIST...]      (default: dist)
import { serveDist, launchBrowser, jointlab, replayOf, asSensorPairs, pageWithFakeSerial, harnessFloor } from '../../tests/e2e/support.mjs';
import { mkdtempSync } from 'node:fs';
import { join } from 'node:path';
import { tmpdir } from 'node:os';

const SECONDS = Number(process.env.MEASURE_SECONDS ?? 15);
const ROUNDS = Number(process.env.ROUNDS ?? 2);
const builds = process.argv.slice(2).length ? process.argv.slice(2) : ['dist'];
const work = mkdtempSync(join(tmpdir(), 'prof-'));
jointlab('simulate', '--scenario', 'session-60min', '--seed', '2', '--duration', '120', '-o', work);
const lines = asSensorPairs(replayOf(join(work, 'session-60min.rec.csv')), 2, 2.5);
const context = await launchBrowser();

const metrics = async (cdp) => Object.fromEntries((await cdp.send('Performance.getMetrics')).metrics.map((x) => [x.name, x.value]));

async function measure(dist, server) {
  const page = await pageWithFakeSerial(context, lines);
  try {
    await page.goto(server.url);
    await page.getByTestId('connect').click();
    await page.waitForTimeout(22000); // the 20 s plot windows fill first
    const cdp = await context.newCDPSession(page);
    await cdp.send('Performance.enable');
    const [m0, w0] = [await metrics(cdp), Date.now()];
    await page.waitForTimeout(SECONDS * 1000);
    const [m1, wall] = [await metrics(cdp), (Date.now() - w0) / 1000];
    const share = (k) => ((100 * (m1[k] - m0[k])) / wall).toFixed(2);
    console.log(`${dist}: busy % ${share('TaskDuration')}, script % ${share('ScriptDuration')}, layout % ${share('LayoutDuration')}, style % ${share('RecalcStyleDuration')}, layouts ${m1.LayoutCount - m0.LayoutCount}`);
    if (process.env.PROFILE) await profile(cdp, page);
  } finally {
    await page.close();
  }
}

async function profile(cdp, page) {
  await cdp.send('Profiler.enable');
  await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
  await cdp.send('Profiler.start');
  await page.waitForTimeout(SECONDS * 1000);
  const { profile } = await cdp.send('Profiler.stop');
  const byId = new Map(profile.nodes.map((n) => [n.id, n]));
  const self = new Map();
  profile.samples.forEach((id, i) => {
    const n = byId.get(id);
    const key = `${n.callFrame.functionName || '(anon)'} ${n.callFrame.url.split('/').pop()}:${n.callFrame.lineNumber}`;
    self.set(key, (self.get(key) || 0) + (profile.timeDeltas[i] || 0) / 1000);
  });
  for (const [k, v] of [...self.entries()].sort((a, b) => b[1] - a[1]).slice(0, 30)) console.log(v.toFixed(1).padStart(8), k);
}

const servers = await Promise.all(builds.map((dist) => serveDist(dist)));
for (let round = 1; round <= ROUNDS; round += 1) {
  for (const [i, dist] of builds.entries()) await measure(dist, servers[i]);
  const floor = await harnessFloor(context, lines, SECONDS);
  console.log(`harness floor (no app): busy % ${floor.busy_percent.toFixed(2)}`);
}
// The servers' kept-alive connections can hold the browser's closing: not waited for.
await Promise.race([context.close(), new Promise((r) => setTimeout(r, 5000))]);
process.exit(0);
