// A report of a sweep of one weight, a sweep of two and a screen, played by the real
// binary, in headless Chromium: it opens with no errors or requests, the sweep and screen
// charts render with what their data holds (one facet per measure, one cell per grid
// point, one dot per weight), and the tables show the ranking the command prints.
//
//   node analysis.test.mjs --teamtune BIN --fixture BIN --work DIR --artifacts DIR
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { after, before, test } from 'node:test';

import { freshDirectory, launch, openFile, parseArguments, run } from './lib.mjs';

const options = parseArguments();
const work = freshDirectory(path.join(options.work, 'analysis'));
fs.mkdirSync(options.artifacts, { recursive: true });
const database = path.join(work, 'analysis.db');
const report = path.join(work, 'analysis.html');
const common = ['--db', database, '--matches', '4', '--opponents', 'simple', '--half-seconds', '10', '--quiet'];

let browser;
let page;
let seen;

before(async () => {
  run(options.teamtune, ['sweep', '--run', 'curve', '--weight', 'ours_attack.possession=0:2.4:5', ...common]);
  run(options.teamtune, ['sweep', '--run', 'grid', '--weight', 'ours_attack.shot_chance=0:5:3',
                         '--weight', 'ours_attack.possession=0:2.4:4', ...common]);
  run(options.teamtune, ['screen', '--run', 'screen', '--situations', 'ours_midfield', '--trajectories', '2', ...common]);
  run(options.teamtune, ['report', '--db', database, '-o', report]);
  browser = await launch();
  ({ page, seen } = await openFile(browser, report, 'rendered'));
});

after(async () => {
  if (page) {
    for (const block of await page.$$('[id$="-sweep"], [id$="-screen"]')) {
      const id = await block.getAttribute('id');
      if (id && id.startsWith('run-')) await block.screenshot({ path: path.join(options.artifacts, 'analysis-' + id + '.png') });
    }
  }
  if (browser) await browser.close();
});

test('opens with no console errors, page errors or network requests', async () => {
  assert.equal(await page.evaluate(() => document.documentElement.dataset.rendered), 'yes');
  assert.deepEqual(await page.evaluate(() => window.teamtuneReport.errors), []);
  assert.deepEqual(seen.console, []);
  assert.deepEqual(seen.errors, []);
  assert.deepEqual(seen.requests, []);
});

test('the sweep and screen charts draw what their data holds', async () => {
  const runs = await page.evaluate(() => window.teamtuneReport.data.runs.map((r) => ({
    id: r.id, name: r.name, sweep: r.sweep, screen: r.screen,
  })));
  const byName = Object.fromEntries(runs.map((r) => [r.name, r]));
  const chart = (run, kind) => page.$eval(`#run-${run.id}-chart-${kind}`, (element) => ({
    rects: element.querySelectorAll('svg path, svg rect').length,
    texts: Array.from(element.querySelectorAll('svg text')).map((t) => t.textContent),
    symbols: element.querySelectorAll('svg .mark-symbol path').length,
    width: element.getBoundingClientRect().width,
  }));

  // one weight: a facet per measure, titled by it, each with one dot per point
  const curve = byName.curve;
  assert.equal(curve.sweep.points.length, 5);
  const c = await chart(curve, 'sweep');
  for (const measure of curve.sweep.measures) assert.ok(c.texts.includes(measure), measure + ' facet missing: ' + c.texts);
  assert.equal(c.symbols, 5 * curve.sweep.measures.length, 'one dot per point and measure');
  // the reference point's paired difference is exactly 0
  const reference = curve.sweep.points.find((p) => p.number === curve.sweep.reference);
  assert.equal(reference.differences.objective.mean, 0);

  // two weights: two heatmaps of 3 x 4 cells, the means printed in them
  const grid = byName.grid;
  assert.equal(grid.sweep.points.length, 12);
  const g = await chart(grid, 'sweep');
  // (d3-format writes a minus sign, U+2212)
  for (const p of grid.sweep.points) {
    const shown = p.measures.objective.mean.toFixed(2).replace('-', '\u2212');
    assert.ok(g.texts.includes(shown), 'objective ' + shown + ' not shown: ' + g.texts);
  }

  // the screen: one dot per weight, the table ranked as teamtune screen --results prints
  const screen = byName.screen;
  assert.equal(screen.screen.rows.length, 9);
  const s = await chart(screen, 'screen');
  assert.equal(s.symbols, 9);
  const printed = JSON.parse(run(options.teamtune, ['screen', '--db', database, '--run', 'screen', '--results', '--format', 'json']));
  const table = await page.$$eval(`#run-${screen.id}-screen table tbody tr`, (rows) => rows.map((r) => Array.from(r.cells).map((c) => c.textContent)));
  assert.equal(table.length, 9);
  table.forEach((cells, i) => {
    assert.equal(cells[1], printed[i].situation);
    assert.equal(cells[2], printed[i].goal);
    assert.equal(cells[3], printed[i].mu_star.toFixed(4));
  });
});
