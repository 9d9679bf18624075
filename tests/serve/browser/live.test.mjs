// teamtune serve in headless Chromium, against a real `teamtune tune` writing its trials:
// the runs page lists the run; the run's page shows new trials within seconds without a
// reload; a trial page lists its matches; no console errors, and every request goes to
// the server on loopback.
//
//   node live.test.mjs --teamtune BIN --work DIR --artifacts DIR
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { after, before, test } from 'node:test';

import { freshDirectory, launch, parseArguments, run } from '../../reports/browser/lib.mjs';
import { recordPage, startServe } from './serve.mjs';

const options = parseArguments();
const work = freshDirectory(path.join(options.work, 'live'));
fs.mkdirSync(options.artifacts, { recursive: true });
const database = path.join(work, 'live.db');
const RUN = 'live-run';

let tune;
let serve;
let origin;
let browser;
let page;
let seen;

function trialsStored() {
  try {
    const rows = JSON.parse(run(options.teamtune, ['runs', '--db', database, '--format', 'json']));
    return rows.length ? rows[0].trials : 0;
  } catch {
    return 0;  // the database is not there yet
  }
}

async function until(condition, what, timeoutMs) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    if (await condition()) return;
    if (Date.now() > end) throw new Error('timed out waiting for ' + what);
    await new Promise((resolve) => setTimeout(resolve, 200));
  }
}

before(async () => {
  // a run slow enough to watch: one worker, 8 short matches per trial, some 2 s each trial
  tune = spawn(options.teamtune, ['tune', '--db', database, '--run', RUN, '--algorithm', 'LN_COBYLA',
    '--situations', 'ours_attack', '--goals', 'shot_chance,possession', '--opponents', 'chaser',
    '--matches', '8', '--half-seconds', '20', '--workers', '1', '--max-evals', '200', '--validation-matches', '0',
    '--quiet'], { stdio: 'ignore' });
  await until(() => trialsStored() >= 1, 'the first trial', 60000);
  ({ server: serve, origin } = await startServe(options.teamtune, database));
  browser = await launch();
  page = await browser.context.newPage();
  seen = recordPage(page);
});

after(async () => {
  if (page) await page.screenshot({ path: path.join(options.artifacts, 'serve-trial.png') });
  if (browser) await browser.close();
  for (const child of [tune, serve]) if (child && child.exitCode === null) child.kill('SIGINT');
});

test('the runs page lists the run while it runs', async () => {
  await page.goto(origin + '/');
  await page.waitForFunction((name) => Array.from(document.querySelectorAll('#runs-body tr td a'))
    .some((a) => a.textContent === name), RUN, { timeout: 10000 });
  const state = await page.$eval('#runs-body tr td.state', (td) => td.textContent);
  assert.equal(state, 'running');
  await page.screenshot({ path: path.join(options.artifacts, 'serve-runs.png') });
});

test('the run page shows a new trial within seconds, without a reload', async () => {
  const id = await page.$eval('#runs-body tr', (tr) => tr.dataset.run);
  await page.goto(origin + '/runs/' + id);
  await page.waitForFunction(() => document.documentElement.dataset.rendered === 'yes', null, { timeout: 60000 });
  const shown = () => page.evaluate(() => JSON.parse(document.getElementById('report-data').textContent)
    .runs[0].convergence.number.length);
  const before = await shown();
  const navigations = [];
  page.on('framenavigated', (frame) => navigations.push(frame.url()));
  // the tune writes a trial every couple of seconds; the page polls every 2 s
  const start = Date.now();
  await page.waitForFunction((count) => window.teamtuneLive.updates >= 1 &&
    JSON.parse(document.getElementById('report-data').textContent).runs[0].convergence.number.length > count,
  before, { timeout: 20000 });
  const seconds = (Date.now() - start) / 1000;
  assert.ok(seconds < 20, 'a new trial took ' + seconds + ' s to appear');
  assert.deepEqual(navigations, [], 'the page was reloaded');
  // the charts were drawn again from the new data, without errors
  await page.waitForFunction(() => document.documentElement.dataset.rendered !== undefined);
  assert.deepEqual(await page.evaluate(() => window.teamtuneReport.errors), []);
  const after = await shown();
  assert.ok(after > before, 'trials shown: ' + before + ' then ' + after);
  assert.ok(after <= trialsStored(), 'the page shows more trials than the database holds');
  const status = await page.$eval('#live', (p) => p.textContent);
  assert.match(status, /^running · \d+ trials · [\d.]+ matches\/s/);
  await page.screenshot({ path: path.join(options.artifacts, 'serve-run.png') });
});

test('a trial page lists its matches', async () => {
  const trial = JSON.parse(run(options.teamtune, ['trials', '--db', database, '--run', RUN, '--format', 'json']))[0];
  await page.goto(origin + '/trials/' + trial.id);
  const rows = await page.$$eval('main table:first-of-type tbody tr', (trs) => trs.length);
  assert.equal(rows, 8);
});

test('no console errors or page errors, and no request leaves the server', () => {
  assert.deepEqual(seen.console, []);
  assert.deepEqual(seen.errors, []);
  const elsewhere = seen.requests.filter((url) => !url.startsWith(origin + '/'));
  assert.deepEqual(elsewhere, []);
});
