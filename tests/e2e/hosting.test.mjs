// The release build hosted under a site's sub-path (as a hospital server
// would put it beside other tools): every file it asks for is under that
// path, it runs the demo, and its service worker installs there.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { serveDist, launchBrowser, startDemo } from './support.mjs';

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
