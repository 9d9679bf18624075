// The clients of bench/serve_bench.mjs's polling part, in a process of their own so that
// the bench can run them at the lowest priority: they stand for browsers on other
// machines, and on this one should take from the tune only what it leaves.
//
//   node bench/serve_clients.mjs ORIGIN RUN CLIENTS     (forked, with an IPC channel)
//
// Each client does what a run page does (serve/web/live.js): the run's activity every
// 2 s, the page again when the run has a new trial (as a browser asks for it, gzip
// offered; its bytes received, not decoded: decoding is the browser's work, not the
// server's). Messages: 'mark' starts the CPU count; 'stop' ends the polling, and the
// process answers with its tally and exits.
import http from 'node:http';

const [origin, runName, count] = process.argv.slice(2);
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
const tally = { requests: 0, errors: [], pageBytes: 0, cpuSeconds: 0 };
let stop = false;
let marked = process.cpuUsage();

// a GET on a new connection as a browser sends it (it offers br and gzip); node:http, not
// fetch, which costs these clients twice the CPU
function browserGet(url, { keepBody = false } = {}) {
  return new Promise((resolve, reject) => {
    const request = http.get(url, { headers: { 'Accept-Encoding': 'gzip, deflate, br, zstd', Connection: 'close' } },
      (response) => {
        let bytes = 0;
        const chunks = [];
        response.on('data', (chunk) => {
          bytes += chunk.length;
          if (keepBody) chunks.push(chunk);
        });
        response.on('end', () => resolve({ status: response.statusCode, bytes, encoding: response.headers['content-encoding'],
                                           body: keepBody ? Buffer.concat(chunks).toString('utf8') : null }));
        response.on('error', reject);
      });
    request.on('error', reject);
  });
}

async function client() {
  await sleep(Math.random() * 2000);  // the pages were opened at different times
  let id = null;
  let trialsSeen = -1;
  while (!stop) {
    try {
      if (id === null) {
        const list = await (await fetch(origin + '/api/runs')).json();
        const polled = list.runs.find((r) => r.name === runName);
        if (polled) id = polled.id;
      } else {
        // a poll's answer is a few hundred bytes, never compressed (docs/SERVE.md)
        const response = await browserGet(origin + '/api/runs/' + id + '/activity', { keepBody: true });
        tally.requests += 1;
        if (response.status !== 200) tally.errors.push('activity: HTTP ' + response.status);
        if (response.encoding !== undefined) tally.errors.push('activity: Content-Encoding ' + response.encoding);
        const row = JSON.parse(response.body);
        if (row.trials !== trialsSeen) {
          trialsSeen = row.trials;
          const page = await browserGet(origin + '/runs/' + id);
          tally.requests += 1;
          tally.pageBytes += page.bytes;
          if (page.status !== 200) tally.errors.push('page: HTTP ' + page.status);
          if (page.encoding !== 'gzip') tally.errors.push('page: Content-Encoding ' + page.encoding);
        }
      }
    } catch (error) {
      tally.errors.push(String(error));
    }
    await sleep(2000);
  }
}

const running = Array.from({ length: Number(count) }, client);
process.on('message', async (message) => {
  if (message === 'mark') {
    marked = process.cpuUsage();
  } else if (message === 'stop') {
    const used = process.cpuUsage(marked);
    tally.cpuSeconds = (used.user + used.system) / 1e6;
    stop = true;
    await Promise.all(running);
    process.send(tally, () => process.exit(0));
  }
});
