// The replay viewer in headless Chromium: it opens with no console errors and no
// requests, draws the pitch and the agreement timeline, plays (its clock advances),
// shows each player's situation and team action, and scrubbing shows the score of the
// record at that frame, to the end's final score. Two real matches: mrb (with its
// decision layer) against chaser, and chaser against idle long enough to score.
//
//   node replay.test.mjs --teamtune BIN --fixture BIN --work DIR --artifacts DIR
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { after, before, test } from 'node:test';

import { freshDirectory, launch, openFile, parseArguments, run } from './lib.mjs';

const options = parseArguments();
const work = freshDirectory(path.join(options.work, 'replay'));
fs.mkdirSync(options.artifacts, { recursive: true });
const record = path.join(work, 'record.json');
const fromMatch = path.join(work, 'match-replay.html');
const replay = path.join(work, 'replay.html');
const scoringRecord = path.join(work, 'scoring-record.json');
const scoringReplay = path.join(work, 'scoring-replay.html');

let browser;
let page;
let seen;
let recorded;

before(async () => {
  run(options.teamtune, ['match', '--seed', '2', '--left', 'mrb', '--right', 'chaser', '--half-seconds', '40',
    '--record', record, '--replay', fromMatch]);
  run(options.teamtune, ['replay', '--record', record, '-o', replay]);
  recorded = JSON.parse(fs.readFileSync(record, 'utf8'));
  run(options.teamtune, ['match', '--seed', '1', '--left', 'chaser', '--right', 'idle', '--half-seconds', '100',
    '--record', scoringRecord]);
  run(options.teamtune, ['replay', '--record', scoringRecord, '-o', scoringReplay]);
  browser = await launch({ width: 1500, height: 950 });
  ({ page, seen } = await openFile(browser, replay, 'ready', 30000));
});

after(async () => {
  if (browser) await browser.close();
});

function canvasInk(selector) {
  return page.$eval(selector, (canvas) => {
    const pixels = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
    const colours = new Set();
    for (let i = 0; i < pixels.length; i += 4 * 97) colours.add((pixels[i] << 16) | (pixels[i + 1] << 8) | pixels[i + 2]);
    return { width: canvas.width, height: canvas.height, colours: colours.size };
  });
}

test('opens with no console errors, page errors, dialogs or network requests', async () => {
  assert.deepEqual(seen.console, []);
  assert.deepEqual(seen.errors, []);
  assert.deepEqual(seen.dialogs, []);
  assert.deepEqual(seen.requests, []);
});

test('draws the pitch, the players and the agreement timeline', async () => {
  const pitch = await canvasInk('#pitch');
  assert.ok(pitch.width > 600 && pitch.height > 400, JSON.stringify(pitch));
  assert.ok(pitch.colours > 6, 'the pitch looks blank: ' + JSON.stringify(pitch));
  const timeline = await canvasInk('#timeline');
  assert.ok(timeline.colours >= 2, 'the timeline looks blank: ' + JSON.stringify(timeline));
  assert.equal(await page.textContent('#team-left'), 'mrb');
  assert.equal(await page.textContent('#team-right'), 'chaser');
  assert.equal(await page.$$eval('#players tbody tr[data-player]', (rows) => rows.length), 2 * recorded.players_per_team);
});

test('plays: the clock advances', async () => {
  await page.selectOption('#speed', '8');
  const before = await page.textContent('#clock');
  const frameBefore = await page.evaluate(() => window.teamtuneReplay.frame());
  await page.click('#play');
  await page.waitForTimeout(1500);
  assert.equal(await page.evaluate(() => window.teamtuneReplay.playing()), true);
  await page.screenshot({ path: path.join(options.artifacts, 'replay-playing.png') });
  await page.click('#play');
  const afterText = await page.textContent('#clock');
  const frameAfter = await page.evaluate(() => window.teamtuneReplay.frame());
  assert.ok(frameAfter > frameBefore + 25, `frame ${frameBefore} -> ${frameAfter}`);
  assert.notEqual(afterText, before);
  assert.ok(afterText > before, `clock ${before} -> ${afterText}`);
});

test("shows each player's tactical situation and team action on hover and in the panel", async () => {
  await page.evaluate(() => window.teamtuneReplay.seek(Math.floor(window.teamtuneReplay.frameCount / 2)));
  const frame = recorded.frames[await page.evaluate(() => window.teamtuneReplay.frame())];
  const n = recorded.players_per_team;
  const base = 9 + 4 * n;
  // left player #7 (index 6) has the decision layer: its names as the record gives them
  const p = 6;
  const situation = recorded.situations[frame[base + 2 * p]];
  const action = recorded.team_actions[String(frame[base + 2 * p + 1])];
  assert.ok(situation && action, 'the record has no decision for left #7');
  const row = await page.$$eval(`#players tr[data-player="${p}"] td`, (cells) => cells.map((c) => c.textContent));
  assert.deepEqual(row.slice(1), [situation, action]);
  const at = await page.evaluate((index) => window.teamtuneReplay.playerOnPage(index), p);
  await page.mouse.move(at.x, at.y);
  const tooltip = await page.textContent('#tooltip');
  assert.ok(tooltip.includes('mrb #7'), tooltip);
  assert.ok(tooltip.includes('situation: ' + situation), tooltip);
  assert.ok(tooltip.includes('team action: ' + action), tooltip);
  await page.screenshot({ path: path.join(options.artifacts, 'replay-hover.png') });
  await page.mouse.move(5, 5);
});

test("scrubbing to the end shows the record's final score", async () => {
  await page.focus('#scrub');
  await page.keyboard.press('End');
  const last = recorded.frames[recorded.frames.length - 1];
  assert.equal(await page.textContent('#score'), `${last[4]} : ${last[5]}`);
  assert.equal(await page.evaluate(() => window.teamtuneReplay.frame()), recorded.frames.length - 1);
  assert.equal(await page.textContent('#mode'), 'game over');
  await page.screenshot({ path: path.join(options.artifacts, 'replay.png'), fullPage: true });
});

test('scrubbing a match with goals shows the score at each frame and the final score at the end', async () => {
  const scoring = JSON.parse(fs.readFileSync(scoringRecord, 'utf8'));
  const final = `${scoring.result.score.left} : ${scoring.result.score.right}`;
  assert.notEqual(final, '0 : 0', 'the chaser should score against idle in 2 x 100 s');
  const { page: other, seen: otherSeen } = await openFile(browser, scoringReplay, 'ready', 30000);
  assert.equal(await other.textContent('#score'), '0 : 0');
  // the first goal: the frame before it and the frame of it
  const goal = scoring.frames.findIndex((f) => f[4] + f[5] > 0);
  for (const index of [goal - 1, goal]) {
    await other.evaluate((i) => window.teamtuneReplay.seek(i), index);
    assert.equal(await other.textContent('#score'), `${scoring.frames[index][4]} : ${scoring.frames[index][5]}`, 'frame ' + index);
  }
  // the scrub bar, dragged by the keyboard to its end
  await other.focus('#scrub');
  await other.keyboard.press('End');
  assert.equal(await other.evaluate(() => window.teamtuneReplay.frame()), scoring.frames.length - 1);
  assert.equal(await other.textContent('#score'), final);
  assert.equal(await other.textContent('#mode'), 'game over');
  await other.screenshot({ path: path.join(options.artifacts, 'replay-scoring.png'), fullPage: true });
  assert.deepEqual([otherSeen.console, otherSeen.errors, otherSeen.requests], [[], [], []]);
  await other.close();
});

test('the viewer written by teamtune match --replay opens cleanly too', async () => {
  const { page: other, seen: otherSeen } = await openFile(browser, fromMatch, 'ready', 30000);
  assert.equal(await other.evaluate(() => window.teamtuneReplay.frameCount), recorded.frames.length);
  assert.deepEqual([otherSeen.console, otherSeen.errors, otherSeen.requests], [[], [], []]);
  await other.close();
});
