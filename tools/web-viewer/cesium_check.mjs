// Opens a tileset alone in CesiumJS, a generic 3D Tiles client (no globe, no
// imagery, no network: served from this machine only), in Debian's headless
// Chromium, with the camera straight down over a point, waits until every
// tile in view has loaded, and writes OUT/cesium.png and OUT/cesium.json
// ({loaded, failed, errors, seconds}). Exits non-zero, saying why, when no
// WebGL context comes up, Cesium reports an error or the tiles never load.
//   node cesium_check.mjs TILESET_DIR OUT_DIR LON LAT HEIGHT_M FOV_DEG WIDTH HEIGHT
import { writeFile, mkdir } from 'node:fs/promises';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchChromium, serve } from './chromium.mjs';

const [dir, out, lon, lat, heightM, fovDeg, width = '400', height = '400'] = process.argv.slice(2);
const cesium = join(dirname(fileURLToPath(import.meta.url)), 'node_modules/cesium/Build/Cesium');
const page = `<!doctype html><html><head><meta charset="utf-8">
<script src="/cesium/Cesium.js"></script>
<link rel="stylesheet" href="/cesium/Widgets/widgets.css">
<style>html,body,#c{margin:0;width:100%;height:100%;overflow:hidden;background:#000}</style></head>
<body><div id="c"></div><div id="credits" style="display:none"></div><script>
window.check = { loaded: 0, failed: 0, errors: [], done: false };
window.addEventListener('error', (e) => check.errors.push(String(e.message)));
(async () => {
  try {
    const viewer = new Cesium.Viewer('c', {
      baseLayer: false, geocoder: false, homeButton: false, sceneModePicker: false, baseLayerPicker: false,
      navigationHelpButton: false, animation: false, timeline: false, fullscreenButton: false,
      infoBox: false, selectionIndicator: false, skyBox: false, skyAtmosphere: false, scene3DOnly: true,
      creditContainer: document.getElementById('credits'),
      contextOptions: { webgl: { preserveDrawingBuffer: true } },
    });
    viewer.scene.globe.show = false; // the tileset alone
    viewer.scene.backgroundColor = Cesium.Color.BLACK;
    viewer.scene.fog.enabled = false;
    viewer.camera.frustum.fov = Cesium.Math.toRadians(${Number(fovDeg)});
    viewer.camera.setView({
      destination: Cesium.Cartesian3.fromDegrees(${Number(lon)}, ${Number(lat)}, ${Number(heightM)}),
      orientation: { heading: 0, pitch: -Cesium.Math.PI_OVER_TWO, roll: 0 },
    });
    // Finer than Cesium's default (16 px): the view refines a few levels down.
    const tileset = await Cesium.Cesium3DTileset.fromUrl('/tileset/tileset.json', { maximumScreenSpaceError: ${Number(process.env.CESIUM_SSE || 2)} });
    tileset.tileFailed.addEventListener((e) => { check.failed++; check.errors.push(String(e.message || e.url)); });
    tileset.tileLoad.addEventListener(() => check.loaded++);
    viewer.scene.primitives.add(tileset);
    // Done once the view has been drawn a while and nothing is left to load.
    let frames = 0, quiet = 0;
    viewer.scene.postRender.addEventListener(() => {
      ++frames;
      quiet = tileset.tilesLoaded && frames > 10 ? quiet + 1 : 0;
      if (quiet > 5) check.done = true;
    });
  } catch (e) {
    check.errors.push(String(e && e.stack || e));
    check.done = true;
  }
})();
</script></body></html>`;
const { server, missing, origin } = await serve((path) =>
  path === '/check.html' ? { html: page }
  : path.startsWith('/cesium/') ? join(cesium, path.slice('/cesium/'.length))
  : path.startsWith('/tileset/') ? join(dir, path.slice('/tileset/'.length))
  : null);
const browser = await launchChromium(out, width, height);
let failure = null;
try {
  await mkdir(out, { recursive: true });
  const t0 = Date.now();
  const tab = await browser.newPage();
  const logs = [];
  tab.on('console', (m) => logs.push(m.text()));
  tab.on('pageerror', (e) => logs.push('pageerror: ' + e.message));
  await tab.goto(`${origin}/check.html`);
  try {
    await tab.waitForFunction(() => window.check && window.check.done, { timeout: 300000, polling: 250 });
  } catch {
    throw new Error('the tiles never loaded: ' + JSON.stringify(await tab.evaluate(() => window.check)) + ' ' + logs.slice(-5).join(' | '));
  }
  // A few more frames, so that the last tiles loaded are drawn.
  await tab.evaluate(() => new Promise((ok) => { let n = 0; const f = () => (++n > 5 ? ok() : requestAnimationFrame(f)); requestAnimationFrame(f); }));
  const check = await tab.evaluate(() => window.check);
  await tab.screenshot({ path: join(out, 'cesium.png') });
  await writeFile(join(out, 'cesium.json'), JSON.stringify({ ...check, seconds: (Date.now() - t0) / 1000, missing, logs: logs.slice(-20) }));
  if (check.errors.length) throw new Error('Cesium reported: ' + check.errors.slice(0, 3).join('; '));
} catch (e) {
  failure = e;
}
await browser.close();
server.close();
if (failure) {
  console.error('cesium_check: ' + failure.message);
  process.exit(1);
}
console.log(JSON.stringify({ ok: true, out }));
