// The dashboard in a real browser: Debian's chromium, headless, driven by puppeteer-core.
//
//   node dashboard_check.mjs --url URL --group gyro --channel 2 --expect ISOLATED
//        [--timeout-s 15] [--screenshot FILE] [--phase-file FILE] [--stale-within-s 4]
//        [--relive-timeout-s 10]
//
// Waits until the card of --group shows state --expect (and, for ISOLATED, its channel
// "sensor N" ISOLATED: N = --channel, channel_id N-1); then asks GET /api/status from the
// page's origin whether it says the same. With --phase-file, goes on with the feed's outage,
// written to that file for the script that runs the feed (tests/web/dashboard_in_chromium.sh):
//   "seen"   the state was seen: the script stops the feed (SIGSTOP) -> the page must show
//            stale within --stale-within-s;
//   "stale"  the script kills the feed and starts it again on the same port -> the page must
//            show disconnected within --stale-within-s, then be live again by itself;
//   "done"   finished.
// Every request to another host than the page's, every console error and page error is
// recorded. Prints one JSON object; exit 0 when all held, 1 otherwise, 2 on a usage error.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import puppeteer from 'puppeteer-core';

const CHROMIUM = '/usr/bin/chromium';
const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync', '--disable-dev-shm-usage'];

function usage(why) {
  process.stderr.write(`dashboard_check: ${why}\nusage: node dashboard_check.mjs --url URL --group ID ` +
    '[--channel N] [--expect STATE] [--timeout-s S] [--screenshot FILE] [--phase-file FILE] ' +
    '[--stale-within-s S] [--relive-timeout-s S]\n');
  process.exit(2);
}

const opts = { url: null, group: null, channel: null, expect: 'ISOLATED', timeoutS: 15, screenshot: null,
  phaseFile: null, staleWithinS: 4, reliveTimeoutS: 10 };
{
  const names = { '--url': 'url', '--group': 'group', '--channel': 'channel', '--expect': 'expect',
    '--timeout-s': 'timeoutS', '--screenshot': 'screenshot', '--phase-file': 'phaseFile',
    '--stale-within-s': 'staleWithinS', '--relive-timeout-s': 'reliveTimeoutS' };
  const argv = process.argv.slice(2);
  for (let i = 0; i < argv.length; i += 2) {
    const key = names[argv[i]];
    if (!key) usage(`unknown option ${argv[i]}`);
    if (i + 1 >= argv.length) usage(`${argv[i]} needs a value`);
    opts[key] = argv[i + 1];
  }
  if (!opts.url || !opts.group) usage('--url and --group are required');
  for (const k of ['timeoutS', 'staleWithinS', 'reliveTimeoutS']) {
    opts[k] = Number(opts[k]);
    if (!(opts[k] > 0)) usage(`bad ${k}`);
  }
  if (opts.channel !== null) {
    opts.channel = Number(opts.channel);
    if (!Number.isInteger(opts.channel) || opts.channel < 1) usage('--channel is a sensor number, 1..');
  }
}

const pageUrl = new URL(opts.url);
const pageHost = pageUrl.host;
const wallNs = () => (BigInt(Math.round((performance.timeOrigin + performance.now()) * 1000)) * 1000n).toString();
const result = { seen_ns: null, other_hosts: [], console_errors: [], status_agrees: false, screenshot: null };
let outage = false;  // between "stale" and back live: the page's own reconnect attempts fail, as they should
const reconnectErrors = [];
const failures = [];

function isOtherHost(u) {
  let url;
  try { url = new URL(u); } catch (e) { return true; }
  if (['data:', 'blob:', 'about:'].includes(url.protocol)) return false;
  return url.host !== pageHost;
}

function consoleError(text, where) {
  const own = !where || !isOtherHost(where);
  const reconnect = /WebSocket connection to '.*\/ws' failed|net::ERR_CONNECTION_REFUSED|net::ERR_CONNECTION_RESET/.test(text);
  if (outage && own && reconnect) reconnectErrors.push(text);
  else result.console_errors.push(where ? `${text} (${where})` : text);
}

const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'fdi-dashboard-chromium-'));
let browser = null;
const t0 = Date.now();
try {
  browser = await puppeteer.launch({
    executablePath: CHROMIUM, headless: false, args: CHROMIUM_ARGS, userDataDir,
    defaultViewport: { width: 1280, height: 800 }, timeout: 30000,
  });
  const page = await browser.newPage();
  page.on('request', (req) => { if (isOtherHost(req.url())) result.other_hosts.push(req.url()); });
  page.on('console', (msg) => {
    if (msg.type() === 'error') consoleError(msg.text(), msg.location() && msg.location().url);
  });
  page.on('pageerror', (err) => result.console_errors.push(`pageerror: ${err && err.message ? err.message : err}`));
  const cdp = await page.createCDPSession();  // WebSockets are no 'request' events
  await cdp.send('Network.enable');
  cdp.on('Network.webSocketCreated', (e) => { if (isOtherHost(e.url)) result.other_hosts.push(e.url); });

  await page.goto(opts.url, { waitUntil: 'load', timeout: opts.timeoutS * 1000 });

  const leftMs = () => Math.max(1, opts.timeoutS * 1000 - (Date.now() - t0));
  try {
    await page.waitForFunction((group, channel, expect) => {
      const card = [...document.querySelectorAll('[data-group]')].find((e) => e.dataset.group === group);
      if (!card || card.dataset.state !== expect || card.dataset.stale === 'true') return false;
      if (channel === null) return true;
      const ch = card.querySelector(`[data-channel="${channel - 1}"]`);
      if (!ch) return false;
      if (expect !== 'ISOLATED') return true;
      return ch.dataset.state === 'CHANNEL_ISOLATED' && ch.textContent.includes(`sensor ${channel} ISOLATED`);
    }, { polling: 'mutation', timeout: leftMs() }, opts.group, opts.channel, opts.expect);
    result.seen_ns = wallNs();
  } catch (e) {
    const card = await page.evaluate((group) => {
      const c = [...document.querySelectorAll('[data-group]')].find((e) => e.dataset.group === group);
      return c ? `${c.dataset.state}: ${[...c.querySelectorAll('[data-channel]')].map((x) => x.textContent).join(', ')}` : 'no card';
    }, opts.group).catch(() => '?');
    failures.push(`group ${opts.group} not seen ${opts.expect}${opts.channel ? ` with sensor ${opts.channel}` : ''} ` +
      `within ${opts.timeoutS} s (last: ${card})`);
  }

  if (result.seen_ns) {
    // the page and /api/status (from the page's origin) say the same
    const agree = await page.evaluate(async (group, channel, expect) => {
      const res = await fetch('/api/status', { cache: 'no-store' });
      const s = await res.json();
      const g = (s.groups || []).find((x) => x.group_id === group);
      const card = [...document.querySelectorAll('[data-group]')].find((e) => e.dataset.group === group);
      if (!g || !g.health || !card) return { ok: false, why: 'group missing' };
      const domIsolated = [...card.querySelectorAll('[data-state="CHANNEL_ISOLATED"]')].map((e) => Number(e.dataset.channel)).sort();
      const apiIsolated = (g.health.isolated_channels || []).map(Number).sort();
      const sameIsolated = JSON.stringify(domIsolated) === JSON.stringify(apiIsolated);
      const channelOk = channel === null || expect !== 'ISOLATED' || apiIsolated.includes(channel - 1);
      const ok = res.ok && g.health.state === expect && card.dataset.state === g.health.state && sameIsolated && channelOk;
      return { ok, why: `status ${g.health.state} ${JSON.stringify(apiIsolated)}, page ${card.dataset.state} ${JSON.stringify(domIsolated)}` };
    }, opts.group, opts.channel, opts.expect).catch((e) => ({ ok: false, why: String(e) }));
    result.status_agrees = agree.ok;
    if (!agree.ok) failures.push(`/api/status disagrees: ${agree.why}`);
    if (opts.screenshot) {
      await page.screenshot({ path: opts.screenshot, type: 'png' });
      result.screenshot = opts.screenshot;
    }
  }

  if (result.seen_ns && opts.phaseFile) {
    const connState = () => page.$eval('#conn', (e) => ({ conn: e.dataset.conn, n: Number(e.dataset.connections) }));
    const waitConn = (states, timeoutMs, minConnections) => page.waitForFunction((st, minN) => {
      const e = document.getElementById('conn');
      if (!e || !st.includes(e.dataset.conn) || Number(e.dataset.connections) < minN) return false;
      if (e.dataset.conn !== 'live') return true;
      return [...document.querySelectorAll('[data-group]')].some((c) => c.dataset.stale === 'false');
    }, { polling: 'mutation', timeout: timeoutMs }, states, minConnections);
    const before = await connState();

    fs.writeFileSync(opts.phaseFile, 'seen\n');  // -> the feed is stopped
    let t = Date.now();
    try {
      await waitConn(['stale', 'disconnected'], opts.staleWithinS * 1000, 0);
      result.stale_after_ms = Date.now() - t;
      result.stale_text = await page.$eval('#conn', (e) => e.textContent);
      result.card_stale = await page.evaluate((group) => {
        const c = [...document.querySelectorAll('[data-group]')].find((e) => e.dataset.group === group);
        return c ? c.dataset.stale === 'true' && /STALE/.test(c.textContent) : false;
      }, opts.group);
      if (!result.card_stale) failures.push('the stale page did not grey/label the group card STALE');
    } catch (e) {
      failures.push(`the page did not show stale within ${opts.staleWithinS} s of the feed stopping`);
    }

    outage = true;
    fs.writeFileSync(opts.phaseFile, 'stale\n');  // -> the feed is killed and started again
    t = Date.now();
    try {
      await waitConn(['disconnected'], opts.staleWithinS * 1000, 0);
      result.disconnected_after_ms = Date.now() - t;
    } catch (e) {
      failures.push(`the page did not show disconnected within ${opts.staleWithinS} s of the feed being killed`);
    }
    t = Date.now();
    try {
      await waitConn(['live'], opts.reliveTimeoutS * 1000, before.n + 1);
      result.reconnected_after_ms = Date.now() - t;
    } catch (e) {
      const now = await connState().catch(() => ({}));
      failures.push(`the page was not live again within ${opts.reliveTimeoutS} s (${JSON.stringify(now)})`);
    }
    outage = false;
    result.connections = (await connState().catch(() => ({ n: null }))).n;
    fs.writeFileSync(opts.phaseFile, 'done\n');
  }
} catch (e) {
  failures.push(`browser: ${e && e.message ? e.message : e}`);
} finally {
  if (browser) await browser.close().catch(() => {});
  fs.rmSync(userDataDir, { recursive: true, force: true });
}

if (result.other_hosts.length) failures.push(`requests to other hosts: ${result.other_hosts.join(' ')}`);
if (result.console_errors.length) failures.push(`console errors: ${result.console_errors.length}`);
if (reconnectErrors.length) result.reconnect_errors = reconnectErrors.length;  // expected, while the feed is down
result.elapsed_ms = Date.now() - t0;
result.ok = failures.length === 0;
if (failures.length) result.failures = failures;
process.stdout.write(`${JSON.stringify(result)}\n`);
process.exit(result.ok ? 0 : 1);
