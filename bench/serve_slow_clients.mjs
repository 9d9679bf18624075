// teamtune serve under clients that trickle their requests (docs/PERFORMANCE.md, "Serve:
// slow clients"): --tricklers clients each send a request a byte every 100 ms, and open
// a new connection whenever the server drops theirs, for --seconds; meanwhile --pollers
// ordinary clients each ask for a live run's page (/runs/1, while a real `teamtune tune`
// adds trials to it) once a second, each on a new connection as a browser's poll is.
// Target: every ordinary request answered within 1 s. Printed: the ordinary requests'
// latencies (median, max, how many over 1 s or not answered within 5 s) and how long the
// server kept each trickling connection.
//
//   node bench/serve_slow_clients.mjs --teamtune build/release/app/teamtune \
//     [--seconds 30] [--tricklers 16] [--pollers 2] [--work DIR]
//
// A benchmark, not a test: it always exits 0 once it has measured, and says whether the
// target was met.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import http from 'node:http';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';

import { parseArguments } from '../tests/reports/browser/lib.mjs';
import { startServe } from '../tests/serve/browser/serve.mjs';

const options = Object.assign({
  seconds: '30', tricklers: '16', pollers: '2', work: path.join(os.tmpdir(), 'teamtune-slow-clients-bench'),
}, parseArguments());
if (!options.teamtune) {
  console.error('usage: node bench/serve_slow_clients.mjs --teamtune BIN [--seconds N] [--tricklers N] [--pollers N] ' +
                '[--work DIR]');
  process.exit(2);
}
const seconds = Number(options.seconds);
fs.rmSync(options.work, { recursive: true, force: true });
fs.mkdirSync(options.work, { recursive: true });
const database = path.join(options.work, 'live.db');
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
const median = (values) => {
  if (values.length === 0) return NaN;
  const sorted = [...values].sort((a, b) => a - b);
  const middle = Math.floor(sorted.length / 2);
  return sorted.length % 2 ? sorted[middle] : (sorted[middle - 1] + sorted[middle]) / 2;
};

// the live run: its first trial is stored before the server starts, more come while it serves
const tune = spawn(options.teamtune, ['tune', '--db', database, '--run', 'live', '--matches', '2', '--half-seconds', '5',
                                      '--opponents', 'chaser', '--max-evals', '100000', '--validation-matches', '0',
                                      '--workers', '1', '--quiet'], { stdio: 'ignore' });
for (let i = 0; i < 600; ++i) {
  const trials = spawnSync(options.teamtune, ['trials', '--db', database, '--run', 'live', '--format', 'csv'],
                           { encoding: 'utf8' });
  if (trials.status === 0 && trials.stdout.trim().split('\n').length >= 2) break;
  await sleep(100);
}
const { server, origin } = await startServe(options.teamtune, database);
const port = Number(new URL(origin).port);
let running = true;

// a trickling client: a request a byte every 100 ms, on a new connection whenever the
// server closes its own; the time the server kept each connection
const kept = [];
async function trickle() {
  const request = 'GET /runs/1 HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ' + 'a'.repeat(4000) + '\r\n\r\n';
  while (running) {
    const start = performance.now();
    await new Promise((resolve) => {
      const socket = net.connect(port, '127.0.0.1');
      let sent = 0;
      let timer = null;
      const done = () => {
        clearInterval(timer);
        socket.destroy();
        resolve();
      };
      socket.on('connect', () => {
        timer = setInterval(() => {
          if (!running || sent >= request.length) return done();
          socket.write(request[sent++]);
        }, 100);
      });
      socket.on('data', done);
      socket.on('close', done);
      socket.on('error', done);
    });
    if (running) kept.push((performance.now() - start) / 1000);
  }
}

// an ordinary client: the run page once a second, each on a new connection
const latencies = [];
let unanswered = 0;
function get(url) {
  return new Promise((resolve) => {
    const start = performance.now();
    const request = http.get(url, { agent: false, timeout: 5000 }, (response) => {
      response.resume();
      response.on('end', () => resolve(response.statusCode === 200 ? performance.now() - start : null));
    });
    request.on('timeout', () => request.destroy(new Error('timeout')));
    request.on('error', () => resolve(null));
  });
}
async function poll() {
  while (running) {
    const next = performance.now() + 1000;
    const ms = await get(origin + '/runs/1');
    if (ms === null) ++unanswered; else latencies.push(ms);
    await sleep(Math.max(0, next - performance.now()));
  }
}

const clients = [];
for (let i = 0; i < Number(options.tricklers); ++i) clients.push(trickle());
await sleep(500);  // every trickler connected before the first poll
for (let i = 0; i < Number(options.pollers); ++i) clients.push(poll());
await sleep(seconds * 1000);
running = false;
await Promise.all(clients);
server.kill('SIGTERM');
tune.kill('SIGTERM');

const over = latencies.filter((ms) => ms > 1000).length;
const fmt = (value, digits = 1) => Number.isFinite(value) ? value.toFixed(digits) : 'n/a';
console.log(`${options.tricklers} trickling clients, ${options.pollers} clients polling ${origin}/runs/1 once a second, ` +
            `${seconds} s (load average ${os.loadavg()[0].toFixed(1)})`);
console.log(`  ordinary requests: ${latencies.length + unanswered}, answered ${latencies.length}, ` +
            `not within 5 s ${unanswered}, over 1 s ${over}`);
console.log(`  latency: median ${fmt(median(latencies))} ms, max ${fmt(Math.max(...latencies))} ms`);
console.log(`  trickling connections closed by the server: ${kept.length}, kept median ${fmt(median(kept), 2)} s, ` +
            `max ${fmt(Math.max(...kept), 2)} s`);
console.log(`  target (every ordinary request answered within 1 s): ${unanswered === 0 && over === 0 ? 'met' : 'NOT met'}`);
