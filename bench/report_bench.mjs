// The report on a long run (issue 7: 5 000 trials, written in <= 3 s, rendered in <= 2 s;
// docs/PERFORMANCE.md, "Reports"). Writes a fixture database of one run with --trials
// trials of 16 matches and its held-out validations (tests/reports/fixture_database.h),
// then times, --repeat times each:
//   write   `teamtune report --db F -o F.html`, the whole process (wall clock)
//   render  a fresh headless-Chromium page from navigation start until every chart is
//           drawn (window.teamtuneReport.renderMs), and the renderer main thread's CPU
//           time over the same span (Chrome's Performance.getMetrics ThreadTime)
// and prints the medians and the load average, which on a shared machine moves the wall
// clock figures more than anything in the page does.
//
//   node bench/report_bench.mjs --teamtune build/release/app/teamtune \
//     --fixture build/release/tests/reports/report_fixture [--trials 5000] [--repeat 7] [--work DIR]
//
// With --sweep N the database is instead a real N x N sweep played by the binary (16
// matches of 2 x 5 s per point against chaser and simple; made once in the work
// directory and kept), and the times are those of its report (issue target for 10 x 10:
// rendered in <= 2 s).
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

import { fileUrl, launch, parseArguments, run, watch } from '../tests/reports/browser/lib.mjs';

const options = Object.assign({ trials: '5000', repeat: '7', work: path.join(os.tmpdir(), 'teamtune-report-bench') }, parseArguments());
if (!options.teamtune || (!options.fixture && !options.sweep)) {
  console.error('usage: node bench/report_bench.mjs --teamtune BIN (--fixture BIN [--trials N] | --sweep N) [--repeat N] [--work DIR]');
  process.exit(2);
}
const trials = Number(options.trials);
const repeat = Number(options.repeat);
fs.mkdirSync(options.work, { recursive: true });
const sweep = options.sweep !== undefined ? Number(options.sweep) : 0;
const database = path.join(options.work, sweep ? `sweep-${sweep}x${sweep}.db` : `report-${trials}.db`);
const report = path.join(options.work, sweep ? `sweep-${sweep}x${sweep}.html` : `report-${trials}.html`);

function median(values) {
  const sorted = [...values].sort((a, b) => a - b);
  const middle = Math.floor(sorted.length / 2);
  return sorted.length % 2 ? sorted[middle] : (sorted[middle - 1] + sorted[middle]) / 2;
}
const range = (values) => `${Math.min(...values).toFixed(0)} … ${Math.max(...values).toFixed(0)}`;

let started = performance.now();
if (sweep) {
  // resumed, not replayed, when it is there already
  run(options.teamtune, ['sweep', '--db', database, '--run', 'grid', '--weight', `ours_attack.shot_chance=0:5:${sweep}`,
                         '--weight', `ours_attack.possession=0:2.4:${sweep}`, '--matches', '16', '--opponents', 'chaser,simple',
                         '--half-seconds', '5', '--quiet']);
  console.log(`sweep: ${sweep} x ${sweep} points x 16 matches ready in ${((performance.now() - started) / 1000).toFixed(1)} s, ` +
              `${(fs.statSync(database).size / 1e6).toFixed(1)} MB`);
} else {
  run(options.fixture, [database, '--trials', String(trials), '--second-trials', '0']);
  console.log(`fixture: ${trials} trials x 16 matches in ${((performance.now() - started) / 1000).toFixed(1)} s, ` +
              `${(fs.statSync(database).size / 1e6).toFixed(1)} MB`);
}

const load = [os.loadavg()[0]];
const write = [];
for (let k = 0; k < repeat; ++k) {
  started = performance.now();
  const result = spawnSync(options.teamtune, ['report', '--db', database, '-o', report], { encoding: 'utf8' });
  write.push(performance.now() - started);
  if (result.status !== 0) throw new Error('teamtune report failed: ' + result.stderr);
}
console.log(`report: ${(fs.statSync(report).size / 1024).toFixed(0)} KiB`);

const browser = await launch();
const render = [];
const thread = [];
for (let k = 0; k < repeat; ++k) {
  const page = await browser.context.newPage();
  const seen = watch(page, fileUrl(report));
  const cdp = await browser.context.newCDPSession(page);
  await cdp.send('Performance.enable', { timeDomain: 'threadTicks' });
  const threadTime = async () => (await cdp.send('Performance.getMetrics')).metrics.find((m) => m.name === 'ThreadTime').value;
  const before = await threadTime();
  await page.goto(fileUrl(report));
  await page.waitForFunction(() => document.documentElement.dataset.rendered !== undefined, null, { timeout: 60000 });
  const after = await threadTime();
  const state = await page.evaluate(() => ({ renderMs: window.teamtuneReport.renderMs, errors: window.teamtuneReport.errors }));
  if (state.errors.length || seen.console.length || seen.errors.length || seen.requests.length) {
    throw new Error('the page did not render cleanly: ' + JSON.stringify({ state, seen }));
  }
  render.push(state.renderMs);
  thread.push(1000 * (after - before));
  await page.close();
}
await browser.close();
load.push(os.loadavg()[0]);

console.log(`load average (1 min) ${load.map((l) => l.toFixed(1)).join(' -> ')} on ${os.cpus().length} cores`);
console.log(`write  teamtune report, whole process   median ${median(write).toFixed(0)} ms  (${range(write)})  target <= 3000 ms`);
console.log(`render navigation to last chart drawn   median ${median(render).toFixed(0)} ms  (${range(render)})  target <= 2000 ms`);
console.log(`       renderer main-thread CPU          median ${median(thread).toFixed(0)} ms  (${range(thread)})`);
