// What the live view's long tasks are: four (or eight) sensors at 100 Hz (the
// performance test's load) for SECONDS (default 60) under a Chrome trace; every
// main-thread task over 50 ms is printed with its wall time, its thread CPU
// time (a task that ran 80 ms but used 5 ms of CPU was the machine pausing the
// browser, not the page working) and its longest parts.
// Needs a release build in dist/: `trunk build --release && node scripts/dev/long-tasks.mjs [SECONDS] [SENSORS]`.
//
// FLOOR=1: the same replay through the same fake port, but read by a
// five-line JavaScript loop on an empty page, with JointLab not running:
// the long tasks the test harness and the browser make on their own.
// (Seen here while the replay was written into an init script, whose source
// stayed in the page's heap: 1 to 6 a minute in slow spells, 50 to 150 ms,
// garbage collections marking it. With the replay off the heap, the
// longest used 3.7 ms of CPU.)
//
// GC=1: also the garbage collections' pauses by kind (count, total,
// longest). REPLAY_S: how many seconds of the session the replay holds
// (default SECONDS + 40).
import { serveDist, serveEmptyPage, readPortInPage, launchBrowser, jointlab, replayOf, asSensorPairs, pageWithFakeSerial, recordLongTasks } from '../../tests/e2e/support.mjs';
import { mkdtempSync } from 'node:fs';
import { join } from 'node:path';
import { tmpdir } from 'node:os';

const SECONDS = Number(process.argv[2] ?? 60);
/** 4 or 8: the simulated pair 11, 12 repeated as 21, 22 (and 31, 32, 41, 42). */
const SENSORS = Number(process.argv[3] ?? 4);
const work = mkdtempSync(join(tmpdir(), 'long-tasks-'));
jointlab('simulate', '--scenario', 'session-60min', '--seed', '2', '--duration', String(Number(process.env.REPLAY_S ?? SECONDS + 40)), '-o', work);
const lines = asSensorPairs(replayOf(join(work, 'session-60min.rec.csv')), SENSORS / 2, 2.5);
const server = process.env.FLOOR ? await serveEmptyPage() : await serveDist();
const context = await launchBrowser();
const page = await pageWithFakeSerial(context, lines, recordLongTasks);
await page.goto(server.url);
if (process.env.FLOOR) {
  await readPortInPage(page);
} else {
  await page.getByTestId('connect').click();
}
await page.waitForTimeout(22000);
const cdp = await context.newCDPSession(page);
const events = [];
cdp.on('Tracing.dataCollected', ({ value }) => events.push(...value));
const done = new Promise((resolve) => cdp.once('Tracing.tracingComplete', resolve));
await cdp.send('Tracing.start', {
  // Top-level tasks only: light enough not to cause the pauses it looks for.
  categories: process.env.DETAIL || process.env.GC ? 'toplevel,devtools.timeline,disabled-by-default-devtools.timeline,v8' : 'toplevel',
});
const apiBefore = await page.evaluate(() => window.__longTasks.length);
await page.waitForTimeout(SECONDS * 1000);
const api = await page.evaluate((n) => window.__longTasks.slice(n), apiBefore);
await cdp.send('Tracing.end');
await done;
// The page's main thread: of the renderer main threads, the busiest.
const mains = events.filter((e) => e.name === 'thread_name' && e.args?.name === 'CrRendererMain');
const onThread = (m) => events.filter((e) => e.pid === m.pid && e.tid === m.tid && e.ph === 'X');
const onMain = mains.map(onThread).sort((a, b) => b.length - a.length)[0] ?? [];
console.log(`Long Tasks API: ${api.length} over 50 ms (${api.map((d) => d.toFixed(0)).join(', ')} ms)`);
const isTask = (e) => e.name === 'RunTask' || e.name === 'ThreadControllerImpl::RunTask';
const tasks = onMain.filter((e) => isTask(e) && (e.dur > 50000 || (e.tdur ?? 0) > 30000));
console.log(`trace: ${tasks.length} tasks over 50 ms wall or 30 ms CPU in ${SECONDS} s`);
const cpuLongest = Math.max(0, ...onMain.filter(isTask).map((e) => e.tdur ?? 0)) / 1000;
console.log(`longest task CPU time: ${cpuLongest.toFixed(1)} ms`);
// Top-level tasks only (a RunTask inside another is part of it).
const top = [];
for (const e of onMain.filter(isTask).sort((a, b) => a.ts - b.ts)) {
  const last = top[top.length - 1];
  if (!last || e.ts >= last.ts + last.dur) top.push(e);
}
const cpuMs = top.reduce((a, e) => a + (e.tdur ?? 0), 0) / 1000;
const wallMs = top.reduce((a, e) => a + e.dur, 0) / 1000;
console.log(`main thread: ${(cpuMs / (SECONDS * 10)).toFixed(2)} % CPU, ${(wallMs / (SECONDS * 10)).toFixed(2)} % wall in tasks`);
// Each task appears twice (RunTask and its ThreadControllerImpl::RunTask): keep the outer.
for (const t of tasks.filter((t, k) => k === 0 || tasks[k - 1].ts + tasks[k - 1].dur < t.ts)) {
  const parts = onMain
    .filter((e) => e !== t && !isTask(e) && e.ts >= t.ts && e.ts + e.dur <= t.ts + t.dur)
    .sort((a, b) => b.dur - a.dur)
    .slice(0, 6)
    .map((e) => {
      const d = e.args?.data;
      const where = d?.functionName || d?.url ? ` [${d.functionName ?? ''} ${(d.url ?? '').split('/').pop()}:${d.lineNumber ?? ''}]` : '';
      return `${e.name}${where} ${(e.dur / 1000).toFixed(1)} ms (cpu ${((e.tdur ?? 0) / 1000).toFixed(1)})`;
    });
  console.log(`${(t.dur / 1000).toFixed(1)} ms wall, ${((t.tdur ?? 0) / 1000).toFixed(1)} ms cpu: ${parts.join('; ')}`);
}
if (process.env.GC) {
  const pauses = {};
  for (const e of onMain.filter((e) => ['MajorGC', 'MinorGC', 'V8.GCFinalizeMCReduceMemory'].includes(e.name))) {
    const p = (pauses[e.name] ??= { count: 0, total_ms: 0, longest_ms: 0 });
    p.count += 1;
    p.total_ms += e.dur / 1000;
    p.longest_ms = Math.max(p.longest_ms, e.dur / 1000);
  }
  for (const [name, p] of Object.entries(pauses)) console.log(`${name}: ${p.count}, ${p.total_ms.toFixed(1)} ms in all, longest ${p.longest_ms.toFixed(1)} ms`);
}
if (process.env.FLOOR) console.log('floor page read', await page.evaluate(() => window.__bytes), 'bytes');
await context.close();
await server.close();
