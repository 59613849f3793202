// The release build renders its shell and navigates, in a real browser.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { useServedApp, screenshot } from './support.mjs';

const app = useServedApp();

test('the shell renders with its title and navigation', async () => {
  const page = await app.context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(app.server.url);
  await page.getByTestId('app-title').waitFor();
  assert.equal(await page.getByTestId('app-title').textContent(), 'JointLab');
  for (const slug of ['patients', 'live', 'trials', 'settings', 'about']) {
    assert.ok(await page.getByTestId(`nav-${slug}`).isVisible(), `nav-${slug} visible`);
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('navigation switches pages and About shows the build', async () => {
  const page = await app.context.newPage();
  await page.goto(app.server.url);
  await page.getByTestId('page-live').waitFor();

  await page.getByTestId('nav-patients').click();
  await page.getByTestId('page-patients').waitFor();
  assert.equal(await page.getByTestId('page-live').count(), 0);
  assert.equal(await page.getByTestId('nav-patients').getAttribute('aria-current'), 'page');

  await page.getByTestId('nav-about').click();
  const version = await page.getByTestId('about-version').textContent();
  assert.match(version, /^\d+\.\d+\.\d+$/);
  const commit = await page.getByTestId('about-commit').textContent();
  assert.ok(commit.length > 0);
  await screenshot(page, 'shell-about');
  await page.close();
});
