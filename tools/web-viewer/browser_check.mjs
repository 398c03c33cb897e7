// Opens a tileset's page in Debian's headless Chromium, served from this
// machine only (127.0.0.1, a port the system picks), waits until the tiles in
// view have loaded, and writes OUT/page.png, OUT/mask.png (white geometry on
// black: the skyline) and OUT/requests.json (every path the page asked for,
// in order). Exits non-zero, saying why, when no WebGL2 context comes up, the
// page reports an error or the tiles never settle.
//   node browser_check.mjs TILESET_DIR OUT_DIR "x=..&y=..&z=..&heading=..&pitch=..&fov=.." WIDTH HEIGHT
import { writeFile, mkdir } from 'node:fs/promises';
import { join } from 'node:path';
import { chromiumFlags, launchChromium, serve } from './chromium.mjs';

const [dir, out, query, width = '640', height = '360'] = process.argv.slice(2);
const { server, requests, missing, origin } = await serve((path) => join(dir, path));
const url = `${origin}/index.html`;
const flags = chromiumFlags(width, height);
const browser = await launchChromium(out, width, height);
let failure = null;
async function shoot(extra, file, timeoutMs) {
  const page = await browser.newPage();
  const logs = [];
  page.on('console', (m) => logs.push(m.text()));
  page.on('pageerror', (e) => logs.push('pageerror: ' + e.message));
  await page.goto(`${url}?${query}&ui=0${extra}`);
  const gl2 = await page.evaluate(() => !!document.createElement('canvas').getContext('webgl2'));
  if (!gl2) throw new Error('no WebGL2 context in Chromium (flags: ' + flags.join(' ') + ')');
  try {
    await page.waitForFunction(() => window.macchia && window.macchia.settled, { timeout: Number(process.env.BROWSER_CHECK_TIMEOUT_S || timeoutMs / 1000) * 1000, polling: 250 });
  } catch (e) {
    await page.screenshot({ path: join(out, 'unsettled-' + file) });
    const st = await page.evaluate(() => JSON.stringify({ m: window.macchia, s: window.tilesStats }));
    throw new Error('the tiles never settled (' + st + '): ' + (logs.filter((l) => /ERROR|rror:/.test(l)).slice(0, 3).join(' | ') || logs.slice(-5).join(' | ')));
  }
  const state = await page.evaluate(() => window.macchia);
  if (state.errors.length)
    throw new Error('the page reported: ' + state.errors.slice(0, 3).join('; ') + (missing.length ? ' (not found: ' + missing.slice(0, 5).join(' ') + ')' : ''));
  await page.screenshot({ path: join(out, file) });
  await page.close();
  return { state, logs };
}
try {
  await mkdir(out, { recursive: true });
  const t0 = Date.now();
  const page = await shoot('', 'page.png', 480000);
  const firstLoad = requests.slice();
  const seconds = (Date.now() - t0) / 1000;
  await shoot('&mask=1', 'mask.png', 480000);
  await writeFile(join(out, 'requests.json'), JSON.stringify({ flags, seconds, frames: page.state.frames, requests: firstLoad }));
} catch (e) {
  failure = e;
}
await browser.close();
server.close();
if (failure) {
  console.error('browser_check: ' + failure.message);
  if (process.env.BROWSER_CHECK_DEBUG) console.error(requests.slice(0, 60).join(' '));
  process.exit(1);
}
console.log(JSON.stringify({ ok: true, out }));
