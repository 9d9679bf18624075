// Watching a stored match in headless Chromium against a real `teamtune serve`: the
// trial page's "watch" link opens the match's page, the server plays the match again,
// and its replay viewer opens with the server's verdict (the stored score and state hash)
// and plays to the stored final score. No console errors; every request goes to the
// server on loopback.
//
//   node watch.test.mjs --teamtune BIN --work DIR --artifacts DIR
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { after, before, test } from 'node:test';

import { freshDirectory, launch, parseArguments, run } from '../../reports/browser/lib.mjs';
import { recordPage, startServe } from './serve.mjs';

const options = parseArguments();
const work = freshDirectory(path.join(options.work, 'watch'));
fs.mkdirSync(options.artifacts, { recursive: true });
const database = path.join(work, 'watch.db');

let serve;
let origin;
let browser;
let page;
let trial;
let seen;

before(async () => {
  // two matches long enough to score against a team that stands still
  run(options.teamtune, ['tune', '--db', database, '--run', 'watch-run', '--algorithm', 'LN_COBYLA',
    '--situations', 'ours_attack', '--goals', 'shot_chance,possession', '--opponents', 'idle',
    '--matches', '2', '--half-seconds', '100', '--workers', '1', '--max-evals', '1', '--validation-matches', '0',
    '--quiet']);
  ({ server: serve, origin } = await startServe(options.teamtune, database));
  // the trial as the server's API gives it: its matches with seed, side, score and hash
  trial = await (await fetch(origin + '/api/trials/1')).json();
  browser = await launch({ width: 1500, height: 950 });
  page = await browser.context.newPage();
  seen = recordPage(page);
});

after(async () => {
  if (browser) await browser.close();
  if (serve && serve.exitCode === null) serve.kill('SIGINT');
});

test("a trial page's watch link plays the match again and opens its replay at the stored score", async () => {
  // the match with the most goals, so that playing to the end has a score to reach
  const matches = trial.matches;
  let position = 1;
  for (let i = 1; i < matches.length; ++i) {
    const goals = (m) => m.goals_for + m.goals_against;
    if (goals(matches[i]) > goals(matches[position - 1])) position = i + 1;
  }
  const stored = matches[position - 1];
  assert.ok(stored.goals_for + stored.goals_against > 0, 'no stored match has a goal: ' + JSON.stringify(matches));

  await page.goto(origin + '/trials/' + trial.id);
  await Promise.all([
    page.waitForURL(origin + '/trials/' + trial.id + '/matches/' + position, { timeout: 10000 }),
    page.click(`main table:first-of-type tbody tr:nth-child(${position}) a.watch`),
  ]);
  // the watch page follows the replay, then opens the viewer
  await page.waitForURL(origin + '/trials/' + trial.id + '/matches/' + position + '/replay', { timeout: 60000 });
  await page.waitForFunction(() => window.teamtuneReplay !== undefined, null, { timeout: 10000 });
  const banner = await page.$eval('#banner', (div) => ({ text: div.textContent, warns: div.classList.contains('differs') }));
  assert.equal(banner.warns, false, banner.text);
  assert.match(banner.text, new RegExp('the same score \\(' + stored.goals_for + ':' + stored.goals_against +
    ' for the tuned team\\) and state hash ' + stored.state_hash + ' as stored'));

  // the viewer plays the match to its end, where the score is the stored one
  const tunedLeft = stored.side === 'left';
  const expected = tunedLeft ? stored.goals_for + ' : ' + stored.goals_against : stored.goals_against + ' : ' + stored.goals_for;
  assert.equal(await page.$eval('#score', (div) => div.textContent), '0 : 0');
  await page.selectOption('#speed', '16');
  await page.click('#play');
  await page.waitForFunction(() => window.teamtuneReplay.frame() === window.teamtuneReplay.frameCount - 1, null,
    { timeout: 90000 });
  await page.screenshot({ path: path.join(options.artifacts, 'serve-watch.png') });
  assert.equal(await page.$eval('#score', (div) => div.textContent), expected);
});

test('the API of a replay: its state, and refusals of matches that are not stored', async () => {
  const base = origin + '/api/trials/' + trial.id + '/matches/';
  const done = await (await fetch(base + '1/replay')).json();
  assert.ok(['queued', 'running', 'done'].includes(done.state), JSON.stringify(done));
  const missing = await fetch(base + (trial.matches.length + 1) + '/replay');
  assert.equal(missing.status, 404);
  assert.match((await missing.json()).error, /has 2 stored matches, no match 3/);
});

test('no console errors or page errors, and no request leaves the server', () => {
  assert.deepEqual(seen.console, []);
  assert.deepEqual(seen.errors, []);
  const elsewhere = seen.requests.filter((url) => !url.startsWith(origin + '/'));
  assert.deepEqual(elsewhere, []);
});
