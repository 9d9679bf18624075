// teamtune serve on a long run and under many clients (docs/PERFORMANCE.md, "Serve"):
//
//   data     a fixture database with a run of --trials trials of 16 matches (and a second
//            run of 200): each endpoint asked once (the first, which computes what the
//            server keeps), then --repeat times, one request at a time, each on a new
//            connection as a browser's poll is; the medians. Targets: the run
//            page's data (/api/runs/ID) <= 200 ms, the runs list (/api/runs) <= 50 ms.
//   polling  a real `teamtune tune` (--workers) plays the same --tune-trials trials with
//            the server up and no client, then with --clients clients that each do what a
//            run page does (ask for the run's activity every 2 s, fetch the page again when
//            a trial was added: bench/serve_clients.mjs, at nice --clients-nice, since
//            they stand for browsers on other machines); the two alternate --pairs
//            times. Its trials' wall time (the sum of their stored wall_seconds) is
//            compared per pair: the median
//            ratio polled / quiet, target <= 1.01, and every request must succeed.
//
//   node bench/serve_bench.mjs --teamtune build/release/app/teamtune \
//     --fixture build/release/tests/reports/report_fixture [--trials 10000] [--repeat 21] \
//     [--clients 50] [--clients-nice 19] [--pairs 3] [--tune-trials 20] [--workers 1] \
//     [--parts data,polling] [--work DIR]
//
// The server's own CPU time over each polled tune (from /proc) is printed beside it, and
// the clients' (serve_clients.mjs's): on a shared machine they say what the polling costs more
// steadily than the ratio does.
import { fork, spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

import { parseArguments, run } from '../tests/reports/browser/lib.mjs';
import { startServe } from '../tests/serve/browser/serve.mjs';

const options = Object.assign({
  trials: '10000', repeat: '21', clients: '50', pairs: '3', 'tune-trials': '20', workers: '1', parts: 'data,polling',
  'clients-nice': '19',
  work: path.join(os.tmpdir(), 'teamtune-serve-bench'),
}, parseArguments());
if (!options.teamtune || !options.fixture) {
  console.error('usage: node bench/serve_bench.mjs --teamtune BIN --fixture BIN [--trials N] [--repeat N] ' +
                '[--clients N] [--clients-nice N] [--pairs N] [--tune-trials N] [--workers N] [--parts data,polling] ' +
                '[--work DIR]');
  process.exit(2);
}
const parts = new Set(options.parts.split(','));
if ([...parts].some((part) => part !== 'data' && part !== 'polling')) {
  console.error(`--parts ${options.parts}: expected data, polling or both (data,polling)`);
  process.exit(2);
}
fs.mkdirSync(options.work, { recursive: true });

function median(values) {
  const sorted = [...values].sort((a, b) => a - b);
  const middle = Math.floor(sorted.length / 2);
  return sorted.length % 2 ? sorted[middle] : (sorted[middle - 1] + sorted[middle]) / 2;
}
const range = (values, digits = 1) => `${Math.min(...values).toFixed(digits)} … ${Math.max(...values).toFixed(digits)}`;
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
const load = [os.loadavg()[0]];

// user + system CPU seconds of a process so far
function cpuSeconds(pid) {
  const fields = fs.readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
  return (Number(fields[11]) + Number(fields[12])) / 100;  // USER_HZ: 100 on Linux
}

async function timedGet(url) {
  const started = performance.now();
  const response = await fetch(url, { headers: { Connection: 'close' } });
  const body = await response.arrayBuffer();
  if (response.status !== 200) throw new Error(url + ': HTTP ' + response.status);
  return { ms: performance.now() - started, bytes: body.byteLength };
}

// ---- data: the endpoints on a long run ----

if (parts.has('data')) {
  const trials = Number(options.trials);
  const database = path.join(options.work, `serve-${trials}.db`);
  if (!fs.existsSync(database)) {
    const started = performance.now();
    run(options.fixture, [database, '--trials', String(trials), '--second-trials', '200']);
    console.log(`fixture: ${trials} + 200 trials x 16 matches in ${((performance.now() - started) / 1000).toFixed(1)} s, ` +
                `${(fs.statSync(database).size / 1e6).toFixed(1)} MB`);
  }
  const { server, origin } = await startServe(options.teamtune, database);
  const runs = await (await fetch(origin + '/api/runs')).json();
  const long = runs.runs.find((r) => r.trials === trials);
  if (!long) throw new Error('no run of ' + trials + ' trials in ' + database);
  const endpoints = [
    ['runs list', '/api/runs', 50],
    ["a run page's data", '/api/runs/' + long.id, 200],
    ['a run page (its data inlined)', '/runs/' + long.id, null],
    ["a run's activity (what a page polls)", '/api/runs/' + long.id + '/activity', null],
    ['the runs page', '/', null],
  ];
  for (const [name, route, target] of endpoints) {
    // the first request of the server's life computes what it then keeps (docs/SERVE.md)
    const first = (await timedGet(origin + route)).ms;
    const times = [];
    let bytes = 0;
    for (let k = 0; k < Number(options.repeat); ++k) {
      const got = await timedGet(origin + route);
      times.push(got.ms);
      bytes = got.bytes;
    }
    console.log(`${name.padEnd(38)} ${route.padEnd(22)} median ${median(times).toFixed(1).padStart(7)} ms  ` +
                `(${range(times)})  first ${first.toFixed(0)} ms  ${(bytes / 1024).toFixed(0)} KiB` +
                (target ? `  target <= ${target} ms` : ''));
  }
  server.kill('SIGINT');
}
load.push(os.loadavg()[0]);

// ---- polling: a live tune's trial time with and without clients ----

const clients = Number(options.clients);
const RUN = 'polled';

const tuneArguments = (db) => ['tune', '--db', db, '--run', RUN, '--algorithm', 'LN_COBYLA', '--situations',
  'ours_attack', '--goals', 'shot_chance,possession', '--opponents', 'chaser', '--matches', '8', '--half-seconds', '20',
  '--workers', options.workers, '--max-evals', options['tune-trials'], '--validation-matches', '0', '--quiet'];

function trialSeconds(db) {
  const rows = JSON.parse(run(options.teamtune, ['trials', '--db', db, '--run', RUN, '--format', 'json']));
  return rows.reduce((sum, row) => sum + row.wall_seconds, 0);
}

async function playedSeconds(polled, index) {
  const db = path.join(options.work, `polled-${index}-${polled ? 'clients' : 'quiet'}.db`);
  for (const file of [db, db + '-wal', db + '-shm']) fs.rmSync(file, { force: true });
  // serve needs a trial database to start on: a one-match run of another name makes it
  run(options.teamtune, ['tune', '--db', db, '--run', 'warm-up', '--algorithm', 'LN_COBYLA', '--situations', 'ours_attack',
    '--goals', 'shot_chance', '--opponents', 'chaser', '--matches', '1', '--half-seconds', '1', '--workers', '1',
    '--max-evals', '1', '--validation-matches', '0', '--quiet']);
  const { server, origin } = await startServe(options.teamtune, db);
  let clientsDone = null;
  let clientsProcess = null;
  if (polled) {
    clientsProcess = fork(new URL('./serve_clients.mjs', import.meta.url), [origin, RUN, String(clients)]);
    os.setPriority(clientsProcess.pid, Number(options['clients-nice']));
    clientsDone = new Promise((resolve) => clientsProcess.once('message', resolve));
    await sleep(2500);
    clientsProcess.send('mark');
  }
  const serverCpu = cpuSeconds(server.pid);
  const started = performance.now();
  // spawned, not spawnSync: the clients go on polling while it plays
  const tuneDone = new Promise((resolve, reject) => {
    const child = spawn(options.teamtune, tuneArguments(db), { stdio: ['ignore', 'ignore', 'inherit'] });
    child.once('exit', (code) => (code === 0 ? resolve() : reject(new Error('teamtune tune exited with ' + code))));
  });
  await tuneDone;
  const wall = (performance.now() - started) / 1000;
  const cpu = cpuSeconds(server.pid) - serverCpu;
  let tally = { requests: 0, errors: [], pageBytes: 0, cpuSeconds: 0 };
  if (polled) {
    clientsProcess.send('stop');
    tally = await clientsDone;
  }
  server.kill('SIGINT');
  return { seconds: trialSeconds(db), requests: tally.requests, errors: tally.errors, cpu, clientCpu: tally.cpuSeconds,
           wall, pageBytes: tally.pageBytes };
}

const ratios = [];
let requests = 0;
const errors = [];
for (let pair = 0; parts.has('polling') && pair < Number(options.pairs); ++pair) {
  const quiet = await playedSeconds(false, pair);
  const polled = await playedSeconds(true, pair);
  ratios.push(polled.seconds / quiet.seconds);
  requests += polled.requests;
  errors.push(...polled.errors);
  console.log(`pair ${pair + 1}: trial time quiet ${quiet.seconds.toFixed(2)} s, with ${clients} clients ` +
              `${polled.seconds.toFixed(2)} s (ratio ${(polled.seconds / quiet.seconds).toFixed(4)}), ` +
              `${polled.requests} requests, ${polled.errors.length} errors; the server's CPU ${polled.cpu.toFixed(2)} s in ` +
              `${polled.wall.toFixed(1)} s (${(100 * polled.cpu / polled.wall).toFixed(1)} % of one core; ` +
              `${(100 * quiet.cpu / quiet.wall).toFixed(1)} % without clients); the clients' CPU ` +
              `${(100 * polled.clientCpu / polled.wall).toFixed(1)} % of one core, ` +
              `${(polled.pageBytes / 1e6).toFixed(1)} MB of pages received`);
}
load.push(os.loadavg()[0]);
if (ratios.length) console.log(`polling: median ratio ${median(ratios).toFixed(4)} (${range(ratios, 4)}) over ${ratios.length} pairs, ` +
            `${requests} requests, ${errors.length} errors  target <= 1.01, no errors`);
if (errors.length) console.log('errors: ' + [...new Set(errors)].slice(0, 5).join('; '));
console.log(`load average (1 min) ${load.map((l) => l.toFixed(1)).join(' -> ')} on ${os.cpus().length} cores`);
