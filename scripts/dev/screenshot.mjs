// The README's picture: the Live page after 25 s of the demo, written to
// docs/live.png. Needs a release build in dist/:
//   trunk build --release && node scripts/dev/screenshot.mjs
import { serveDist, launchBrowser, startDemo, ROOT } from '../../tests/e2e/support.mjs';
import { join } from 'node:path';

const server = await serveDist();
const context = await launchBrowser();
const page = await context.newPage();
await page.setViewportSize({ width: 1280, height: 900 });
await page.goto(server.url);
await startDemo(page);
await page.waitForTimeout(25000);
await page.getByTestId('page-live').screenshot({ path: join(ROOT, 'docs', 'live.png') });
await Promise.race([context.close(), new Promise((r) => setTimeout(r, 5000))]);
process.exit(0);
