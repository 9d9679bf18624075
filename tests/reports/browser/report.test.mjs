// The report in headless Chromium: it opens with no console errors and no requests, every
// chart renders, the best-so-far series plotted equals the one computed independently
// from the database, and a run named <script>alert(1)</script> shows as text.
//
//   node report.test.mjs --teamtune BIN --fixture BIN --work DIR --artifacts DIR
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { after, before, test } from 'node:test';

import { freshDirectory, launch, openFile, parseArguments, run } from './lib.mjs';

const options = parseArguments();
const work = freshDirectory(path.join(options.work, 'report'));
fs.mkdirSync(options.artifacts, { recursive: true });
const database = path.join(work, 'fixture.db');
const report = path.join(work, 'report.html');
const XSS = '<script>alert(1)</script>';

let browser;
let page;
let seen;

before(async () => {
  run(options.fixture, [database, '--trials', '120', '--second-trials', '60']);
  run(options.teamtune, ['report', '--db', database, '-o', report]);
  browser = await launch();
  ({ page, seen } = await openFile(browser, report, 'rendered'));
});

after(async () => {
  if (page) {
    await page.screenshot({ path: path.join(options.artifacts, 'report.png'), fullPage: true });
    // and each section on its own, small enough to look at
    for (const block of await page.$$('#compare, .block')) {
      const id = await block.getAttribute('id');
      await block.screenshot({ path: path.join(options.artifacts, 'report-' + id + '.png') });
    }
  }
  if (browser) await browser.close();
});

test('opens with no console errors, page errors, dialogs or network requests', async () => {
  assert.equal(await page.evaluate(() => document.documentElement.dataset.rendered), 'yes');
  assert.deepEqual(await page.evaluate(() => window.teamtuneReport.errors), []);
  assert.deepEqual(seen.console, []);
  assert.deepEqual(seen.errors, []);
  assert.deepEqual(seen.dialogs, []);
  assert.deepEqual(seen.requests, []);
});

test('every chart renders into a non-empty SVG or canvas', async () => {
  const charts = await page.$$eval('[data-chart]', (elements) => elements.map((element) => {
    const svg = element.querySelector('svg');
    const canvas = element.querySelector('canvas');
    let marks = 0;
    if (svg) marks = svg.querySelectorAll('path, rect, line, circle, text').length;
    let inked = 0;
    if (canvas && canvas.width > 0 && canvas.height > 0) {
      const pixels = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
      for (let i = 3; i < pixels.length; i += 4 * 7) if (pixels[i] > 0) ++inked;
    }
    const box = element.getBoundingClientRect();
    return { id: element.id, kind: element.dataset.chart, marks, inked, width: box.width, height: box.height };
  }));
  // two runs: the overlay, and per run convergence, heatmap, importance, match statistics;
  // the validation chart for the run that has validations
  assert.equal(charts.length, 1 + 2 * 4 + 1, JSON.stringify(charts.map((c) => c.id)));
  for (const kind of ['overlay', 'convergence', 'heatmap', 'importance', 'validation', 'match-stats']) {
    assert.ok(charts.some((c) => c.kind === kind), kind + ' chart missing');
  }
  for (const chart of charts) {
    assert.ok(chart.marks > 10 || chart.inked > 100, chart.id + ' is empty: ' + JSON.stringify(chart));
    assert.ok(chart.width > 200 && chart.height > 60, chart.id + ' has no size: ' + JSON.stringify(chart));
  }
});

// the data of every item of the marks of a type (not axes' or legends') in a view's scene graph, in drawing order, per mark
function markData(view, marktype) {
  const marks = [];
  (function walk(item) {
    if (!item) return;
    if (item.marktype === marktype && item.role === 'mark') marks.push({ role: item.role, name: item.name, data: item.items.map((i) => i.datum) });
    (item.items || []).forEach(walk);
  })(view.scenegraph().root);
  return marks;
}

test('the drawn convergence equals the trials and the best so far computed from the database with Python', async () => {
  const expected = JSON.parse(run('/usr/bin/python3', [path.join(path.dirname(new URL(import.meta.url).pathname), 'best_so_far.py'), database]));
  const drawn = await page.evaluate(`(() => {
    ${markData.toString()}
    const result = {};
    window.teamtuneReport.data.runs.forEach((r) => {
      const view = window.teamtuneReport.views['run-' + r.id + '-chart-convergence'];
      const line = markData(view, 'line');
      const points = markData(view, 'symbol');
      result[r.name] = {
        line: line.map((m) => m.data.map((d) => [d.number, d.best_objective])),
        points: points.map((m) => m.data.map((d) => [d.number, d.objective === undefined ? null : d.objective])),
      };
    });
    return result;
  })()`);
  assert.deepEqual(Object.keys(drawn).sort(), Object.keys(expected).sort());
  for (const name of Object.keys(expected)) {
    const want = expected[name];
    // one step line: read back at every trial number it is the running maximum
    assert.equal(drawn[name].line.length, 1, name);
    const steps = drawn[name].line[0];
    const readBack = want.number.map((n) => {
      let value = null;
      for (const [number, best] of steps) if (number <= n) value = best;
      return value;
    });
    assert.deepEqual(readBack, want.best, name);
    assert.equal(steps[steps.length - 1][0], want.number[want.number.length - 1], name + ': the line ends at the last trial');
    // the first symbol mark: one point per successful trial, at its objective
    const ok = want.number.map((n, i) => [n, want.objective[i]]).filter(([, objective]) => objective !== null);
    assert.deepEqual(drawn[name].points[0], ok, name);
    assert.ok(ok.length < want.number.length, name + ': the fixture has failed trials');
  }
});

test('a run named <script>alert(1)</script> is shown as text', async () => {
  const names = await page.$$eval('h2 .run-name', (elements) => elements.map((e) => e.textContent));
  assert.ok(names.includes(XSS), JSON.stringify(names));
  assert.ok(await page.title().then((title) => title.includes(XSS)));
  const navigation = await page.$$eval('nav.runs a', (links) => links.map((a) => a.textContent));
  assert.ok(navigation.includes(XSS));
  const compared = await page.$$eval('#compare tbody tr td:first-child', (cells) => cells.map((c) => c.textContent));
  assert.ok(compared.includes(XSS), JSON.stringify(compared));
  // only the page's own five script elements exist
  assert.equal(await page.$$eval('script', (scripts) => scripts.length), 5);
  // the overlay's tooltip on the run's first new best shows the name as text too
  const at = await page.evaluate((xss) => {
    const view = window.teamtuneReport.views['chart-overlay'];
    const found = [];
    (function walk(item, x, y) {
      if (!item) return;
      if (item.marktype === 'symbol' && item.role === 'mark') {
        item.items.forEach((point) => { if (point.datum.run.startsWith(xss)) found.push({ x: x + point.x, y: y + point.y }); });
      }
      (item.items || []).forEach((child) => walk(child, x + (child.marktype === undefined && child.x ? child.x : 0),
                                                       y + (child.marktype === undefined && child.y ? child.y : 0)));
    })(view.scenegraph().root, 0, 0);
    const box = document.querySelector('#chart-overlay svg').getBoundingClientRect();
    const [ox, oy] = view.origin();
    const padding = view.padding();
    return found.length ? { x: box.left + padding.left + ox + found[0].x, y: box.top + padding.top + oy + found[0].y } : null;
  }, XSS);
  assert.ok(at, 'no point of the run in the overlay');
  assert.equal(await page.evaluate(({ x, y }) => document.elementFromPoint(x, y).parentNode.getAttribute('class'), at),
    'mark-symbol role-mark layer_1_marks', 'no point drawn where the scene graph has it');
  await page.mouse.move(at.x, at.y);
  await page.waitForFunction(() => {
    const element = document.getElementById('vg-tooltip-element');
    return element && element.classList.contains('visible');
  }, null, { timeout: 5000 });
  const tooltip = await page.$eval('#vg-tooltip-element', (element) => element.textContent);
  assert.ok(tooltip.includes(XSS), 'the tooltip lacks the run name: ' + tooltip);
  assert.equal(await page.$$eval('#vg-tooltip-element script', (scripts) => scripts.length), 0);
  await page.mouse.move(1, 1);
  assert.deepEqual(seen.dialogs, []);
});

test('the top trials link to their weights', async () => {
  const link = page.locator('#run-1-top a.weights-link').first();
  const target = (await link.getAttribute('href')).slice(1);
  await link.click();
  assert.equal(await page.$eval('#' + target, (details) => details.open), true);
  const cells = await page.$$eval('#' + target + ' table.weights tbody tr', (rows) => rows.length);
  assert.equal(cells, 11);
  const download = await page.locator('#run-1-top a.download').first().getAttribute('href');
  const weights = JSON.parse(decodeURIComponent(download.slice(download.indexOf(',') + 1)));
  assert.equal(weights.format, 'teamtune-weights');
  assert.equal(Object.keys(weights.weights).length, 11);
  await page.evaluate(() => window.scrollTo(0, 0));
});
