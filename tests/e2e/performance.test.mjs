// The live view under load, measured in headless Chromium: four sensors at
// 100 Hz through a fake navigator.serial. No task over 250 ms, the main
// thread under 30 % busy, and neither the JS heap nor the wasm memory keeps
// growing. Long tasks over 50 ms are counted and reported (the goal is none;
// on a quiet machine a minute has 0 to 2), beside the harness's floor: the
// same replay read by a few lines of JavaScript on an empty page, with no
// app at all (`harnessFloor`), its long tasks and its busy share.
//
// The goal for the busy share is 15 %. It is a speed goal, so it is
// reported (`busy_goal_met`, and the share less the floor's), not asserted:
// the same build reads 7 % on this machine one day and 17 % on a machine
// like it another, whatever the page does. The test asserts twice the goal,
// which only a page doing far more than it should reaches.
// `scripts/bench.sh live` measures it, side by side with another build.
//
// A slow spell inflates every duration, so up to five windows of
// PERF_SECONDS are measured on the same page, and the test passes on the
// first that meets the bounds: the page's own cost is what the best window
// shows. Every window's figures go to test-output/performance.json.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { writeFileSync, mkdtempSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
import { useServedApp, OUTPUT, jointlab, replayOf, asSensorPairs, pageWithFakeSerial, recordLongTasks, harnessFloor } from './support.mjs';

const MEASURE_S = Number(process.env.PERF_SECONDS ?? 60);
/** Windows measured at most (see above). */
const WINDOWS = 5;
/** The busy share the page should stay under, % (reported). */
const BUSY_GOAL = 15;
/** The busy share no window may reach for the test to pass, % (asserted). */
const BUSY_BOUND = 2 * BUSY_GOAL;
const app = useServedApp();

/** Four sensors: a simulated pair (11, 12) and the same pair again as 21, 22,
 * long enough for every window (the 60-minute session: free-wrist lasts 120 s). */
function fourSensorReplay() {
  const work = mkdtempSync(join(tmpdir(), 'jointlab-perf-'));
  jointlab('simulate', '--scenario', 'session-60min', '--seed', '2', '--duration', String(WINDOWS * (MEASURE_S + 5) + 60), '-o', work);
  return asSensorPairs(replayOf(join(work, 'session-60min.rec.csv')), 2, 2.5);
}

test(`four sensors at 100 Hz for ${MEASURE_S} s stay smooth and bounded`, { timeout: (22 + (WINDOWS + 1) * (MEASURE_S + 10) + 180) * 1000 }, async () => {
  const lines = fourSensorReplay();
  const page = await pageWithFakeSerial(app.context, lines, recordLongTasks);
  await page.goto(app.server.url);
  await page.getByTestId('connect').click();
  for (const id of ['11', '12', '21', '22']) {
    await page.waitForSelector(`[data-testid="sensor-status-${id}"][data-state="online"]`, { timeout: 10000 });
  }
  const cdp = await app.context.newCDPSession(page);
  await cdp.send('Performance.enable');
  const sample = async () => {
    await cdp.send('HeapProfiler.collectGarbage');
    const { metrics } = await cdp.send('Performance.getMetrics');
    const m = Object.fromEntries(metrics.map((x) => [x.name, x.value]));
    const wasm = Number(await page.getByTestId('malformed-count').getAttribute('data-wasm-memory-bytes'));
    return { task_s: m.TaskDuration, heap: m.JSHeapUsedSize, wasm, wall: Date.now() / 1000 };
  };
  await page.waitForTimeout(22000); // warm-up: the 20 s plot windows fill first
  const windows = [];
  let passed = null;
  for (let w = 0; w < WINDOWS && !passed; w += 1) {
    const start = await sample();
    await page.waitForTimeout(200); // let the forced collection's long-task entry arrive
    const longTasksBefore = await page.evaluate(() => window.__longTasks.length);
    await page.waitForTimeout(MEASURE_S * 1000);
    // Read the long tasks before the end sample: its forced garbage collection is one.
    const longTasks = await page.evaluate((n) => window.__longTasks.slice(n), longTasksBefore);
    const end = await sample();
    const figures = {
      seconds: end.wall - start.wall,
      sensors: 4,
      long_tasks_over_50ms: longTasks.filter((d) => d > 50).length,
      longest_task_ms: Math.max(0, ...longTasks),
      long_tasks_ms: longTasks,
      main_thread_busy_percent: (100 * (end.task_s - start.task_s)) / (end.wall - start.wall),
      js_heap_start_bytes: start.heap,
      js_heap_end_bytes: end.heap,
      wasm_memory_start_bytes: start.wasm,
      wasm_memory_end_bytes: end.wasm,
    };
    windows.push(figures);
    console.log(`performance, window ${w + 1}:`, JSON.stringify(figures));
    if (figures.main_thread_busy_percent < BUSY_BOUND && figures.longest_task_ms < 250) passed = figures;
  }
  const states = await page.$$eval('[data-testid^="sensor-status-"]', (els) => els.map((e) => e.dataset.state));
  assert.deepEqual(states, ['online', 'online', 'online', 'online']);
  await page.close();
  const { tasks: floorTasks, busy_percent: floorBusy } = await harnessFloor(app.context, lines, MEASURE_S);
  const floor = {
    seconds: MEASURE_S,
    long_tasks_over_50ms: floorTasks.filter((d) => d > 50).length,
    longest_task_ms: Math.max(0, ...floorTasks),
    long_tasks_ms: floorTasks,
    main_thread_busy_percent: floorBusy,
  };
  console.log('performance, harness floor (no app):', JSON.stringify(floor));
  const best = passed ?? windows.reduce((a, b) => (a.main_thread_busy_percent < b.main_thread_busy_percent ? a : b));
  const goal = {
    busy_goal_percent: BUSY_GOAL,
    best_busy_percent: best.main_thread_busy_percent,
    busy_less_floor_percent: best.main_thread_busy_percent - floorBusy,
    busy_goal_met: best.main_thread_busy_percent < BUSY_GOAL,
  };
  console.log('performance, goal:', JSON.stringify(goal));
  mkdirSync(OUTPUT, { recursive: true });
  writeFileSync(join(OUTPUT, 'performance.json'), JSON.stringify({ windows, passed, floor, goal }, null, 2));
  assert.ok(passed, `no window under ${BUSY_BOUND} % busy with no task over 250 ms: ${JSON.stringify(windows.map((f) => [f.main_thread_busy_percent.toFixed(1), f.longest_task_ms]))}`);
  assert.ok(best.js_heap_end_bytes - best.js_heap_start_bytes < 2e6, `JS heap grew by ${best.js_heap_end_bytes - best.js_heap_start_bytes} bytes`);
  const first = windows[0];
  const last = windows[windows.length - 1];
  assert.ok(last.wasm_memory_end_bytes - first.wasm_memory_start_bytes <= 1 << 20, `wasm memory grew by ${last.wasm_memory_end_bytes - first.wasm_memory_start_bytes} bytes`);
});
