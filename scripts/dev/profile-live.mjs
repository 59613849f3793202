// The live view under the performance test's load (four sensors at 100 Hz), profiled:
// main-thread busy, script, layout and style shares over 15 s (CDP
// Performance metrics), then the JS sampling profile's top self times.
// Needs a release build in dist/: `trunk build --release && node scripts/dev/profile-live.mjs`.
import { serveDist, launchBrowser, jointlab, replayOf, asSensorPairs, pageWithFakeSerial } from '../../tests/e2e/support.mjs';
import { mkdtempSync } from 'node:fs';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
const work = mkdtempSync(join(tmpdir(), 'prof-'));
jointlab('simulate', '--scenario', 'free-wrist', '--seed', '2', '--duration', '60', '-o', work);
const lines = asSensorPairs(replayOf(join(work, 'free-wrist.rec.csv')), 2, 2.5);
const server = await serveDist();
const context = await launchBrowser();
const page = await pageWithFakeSerial(context, lines);
await page.goto(server.url);
await page.getByTestId('connect').click();
await page.waitForTimeout(22000);
const cdp = await context.newCDPSession(page);
await cdp.send('Performance.enable');
const m0 = Object.fromEntries((await cdp.send('Performance.getMetrics')).metrics.map((x) => [x.name, x.value]));
const w0 = Date.now();
await page.waitForTimeout(15000);
const m1 = Object.fromEntries((await cdp.send('Performance.getMetrics')).metrics.map((x) => [x.name, x.value]));
const wall = (Date.now() - w0) / 1000;
console.log('busy %', (100 * (m1.TaskDuration - m0.TaskDuration) / wall).toFixed(2), 'script %', (100 * (m1.ScriptDuration - m0.ScriptDuration) / wall).toFixed(2), 'layout %', (100 * (m1.LayoutDuration - m0.LayoutDuration) / wall).toFixed(2), 'style %', (100 * (m1.RecalcStyleDuration - m0.RecalcStyleDuration) / wall).toFixed(2), 'layouts', m1.LayoutCount - m0.LayoutCount, 'styles', m1.RecalcStyleCount - m0.RecalcStyleCount);
await cdp.send('Profiler.enable');
await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
await cdp.send('Profiler.start');
await page.waitForTimeout(15000);
const { profile } = await cdp.send('Profiler.stop');
const byId = new Map(profile.nodes.map((n) => [n.id, n]));
const self = new Map();
const dt = profile.timeDeltas;
for (let i = 0; i < profile.samples.length; i++) {
  const n = byId.get(profile.samples[i]);
  const key = `${n.callFrame.functionName || '(anon)'} ${n.callFrame.url.split('/').pop()}:${n.callFrame.lineNumber}`;
  self.set(key, (self.get(key) || 0) + (dt[i] || 0) / 1000);
}
const total = [...self.entries()].filter(([k]) => !k.startsWith('(idle)') && !k.startsWith('(program)')).reduce((a, [, v]) => a + v, 0);
console.log('busy ms in 15 s:', total.toFixed(0));
for (const [k, v] of [...self.entries()].sort((a, b) => b[1] - a[1]).slice(0, 30)) console.log(v.toFixed(1).padStart(8), k);
await context.close();
await server.close();
