// The first visit, measured: each build's wasm size (raw and gzip -9) and
// the time from navigation to the app's first render (the navigation bar
// drawn by the wasm) in headless Chromium with the CPU slowed 4 times
// (CDP Emulation.setCPUThrottlingRate), a fresh browser profile each time
// (nothing cached). Builds are dist folders (`trunk build --release`;
// another commit's with `--dist`), measured in turns, ROUNDS times (5 by
// default), and the median of each printed:
//   node scripts/dev/first-load.mjs [DIST...]      (default: dist)
import { serveDist, launchBrowser } from '../../tests/e2e/support.mjs';
import { readFileSync, readdirSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { gzipSync } from 'node:zlib';

const ROUNDS = Number(process.env.ROUNDS ?? 5);
const SLOWDOWN = Number(process.env.CPU_SLOWDOWN ?? 4);
const builds = (process.argv.slice(2).length ? process.argv.slice(2) : ['dist']).map((d) => resolve(d));

// The app's own wasm: the file module (jointlab-files_bg.wasm) loads on
// the first workbook, zip, backup or compressed import, not on the first visit. Older builds had only the one.
function wasmSize(dist) {
  const files = readdirSync(dist);
  const name = files.includes('jointlab-app_bg.wasm') ? 'jointlab-app_bg.wasm' : files.find((f) => f.endsWith('.wasm'));
  const bytes = readFileSync(join(dist, name));
  return { raw: bytes.length, gzip: gzipSync(bytes, { level: 9 }).length };
}

async function firstRenderMs(server) {
  const context = await launchBrowser();
  try {
    const page = await context.newPage();
    const cdp = await context.newCDPSession(page);
    await cdp.send('Emulation.setCPUThrottlingRate', { rate: SLOWDOWN });
    await page.goto(server.url, { waitUntil: 'commit' });
    await page.getByTestId('nav-live').waitFor({ timeout: 120000 });
    // From the navigation's start, on the page's own clock.
    return await page.evaluate(() => performance.now());
  } finally {
    await context.close();
  }
}

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const servers = await Promise.all(builds.map((dist) => serveDist(dist)));
const times = builds.map(() => []);
for (let round = 1; round <= ROUNDS; round += 1) {
  for (const [k, server] of servers.entries()) times[k].push(await firstRenderMs(server));
}
for (const [k, dist] of builds.entries()) {
  const { raw, gzip } = wasmSize(dist);
  const runs = times[k].map((t) => t.toFixed(0)).join(', ');
  console.log(`${dist}: wasm ${raw} bytes raw, ${gzip} gzip -9; first render at ${SLOWDOWN}x CPU slowdown ${median(times[k]).toFixed(0)} ms median (${runs})`);
}
await Promise.all(servers.map((s) => s.close()));
