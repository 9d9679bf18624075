// Shared by the browser tests and bench/report_bench.mjs: command-line arguments, a
// headless Chromium (Debian's /usr/bin/chromium driven by playwright-core from the
// repository's node_modules) with a fresh profile, and a watch on everything a page
// must not do: console errors or warnings, uncaught errors, dialogs, network requests.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import { createRequire } from 'node:module';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const repository = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
const { chromium } = createRequire(path.join(repository, 'package.json'))('playwright-core');

export const CHROMIUM = '/usr/bin/chromium';
// without the background-networking flags Chromium's own connections are refused on a closed network
export const CHROMIUM_FLAGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];

// --name value pairs
export function parseArguments(argv = process.argv.slice(2)) {
  const options = {};
  for (let i = 0; i + 1 < argv.length; i += 2) {
    if (!argv[i].startsWith('--')) throw new Error('unexpected argument ' + argv[i]);
    options[argv[i].slice(2)] = argv[i + 1];
  }
  return options;
}

export function run(command, args) {
  return execFileSync(command, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
}

export async function launch({ width = 1400, height = 1000 } = {}) {
  if (!fs.existsSync(CHROMIUM)) {
    throw new Error(CHROMIUM + ' not found: ./dev.sh test installs Debian chromium (or skip these tests: ctest -LE browser)');
  }
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'teamtune-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM, headless: true, args: CHROMIUM_FLAGS, viewport: { width, height },
  });
  return {
    context,
    async close() {
      await context.close();
      fs.rmSync(profile, { recursive: true, force: true });
    },
  };
}

// Records what a page must not do; `page.url()` itself (the file) is the only request allowed.
export function watch(page, pageUrl) {
  const seen = { console: [], errors: [], dialogs: [], requests: [] };
  page.on('console', (message) => {
    if (message.type() === 'error' || message.type() === 'warning') seen.console.push(message.type() + ': ' + message.text());
  });
  page.on('pageerror', (error) => seen.errors.push(String(error)));
  page.on('dialog', async (dialog) => {
    seen.dialogs.push(dialog.type() + ': ' + dialog.message());
    await dialog.dismiss();
  });
  page.on('request', (request) => {
    if (request.url() !== pageUrl) seen.requests.push(request.method() + ' ' + request.url());
  });
  return seen;
}

export function fileUrl(file) {
  return 'file://' + path.resolve(file);
}

// A new page of `browser` on `file`, watched from its first request, once the page has
// set the data attribute `flag` of <html> (the report's `rendered`, the viewer's `ready`).
export async function openFile(browser, file, flag, timeout = 60000) {
  const page = await browser.context.newPage();
  const seen = watch(page, fileUrl(file));
  await page.goto(fileUrl(file));
  await page.waitForFunction((name) => document.documentElement.dataset[name] !== undefined, flag, { timeout });
  return { page, seen };
}

export function freshDirectory(directory) {
  fs.rmSync(directory, { recursive: true, force: true });
  fs.mkdirSync(directory, { recursive: true });
  return directory;
}
