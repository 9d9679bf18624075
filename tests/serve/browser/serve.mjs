// What the serve browser tests (and bench/serve_bench.mjs) share: a real `teamtune serve`
// on a free loopback port, and a record of what a page logs and asks for.
import { spawn } from 'node:child_process';
import readline from 'node:readline';

// `teamtune serve --db DATABASE --port 0`; resolves once it listens, to the process and
// its origin (http://127.0.0.1:PORT)
export async function startServe(teamtune, database) {
  const server = spawn(teamtune, ['serve', '--db', database, '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
  const line = await new Promise((resolve, reject) => {
    readline.createInterface({ input: server.stdout }).once('line', resolve);
    server.once('exit', (code) => reject(new Error('teamtune serve exited with ' + code)));
  });
  return { server, origin: line.match(/(http:\/\/127\.0\.0\.1:\d+)\//)[1] };
}

// The page's console errors and warnings, uncaught errors and every request's address.
export function recordPage(page) {
  const seen = { console: [], errors: [], requests: [] };
  page.on('console', (message) => {
    if (message.type() === 'error' || message.type() === 'warning') seen.console.push(message.type() + ': ' + message.text());
  });
  page.on('pageerror', (error) => seen.errors.push(String(error)));
  page.on('request', (request) => seen.requests.push(request.url()));
  return seen;
}
