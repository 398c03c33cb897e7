// The tileset's page: three.js and 3d-tiles-renderer stream the tiles in view;
// shaders.js lights them as `macchia render` does. URL parameters:
//   x, y, z, heading, pitch, fov  a camera in the scene's local frame (metres,
//                                 z above sea level; degrees, fov horizontal)
//   path=NAME                     play a baked camera path (macchia.json paths)
//   mask=1                        white geometry on a black sky (skyline tests)
//   ui=0                          no panel
//   aa=0                          no multisampling (software WebGL: 4x fewer fragments)
// window.macchia reports {ready, settled, frames, tilesLoaded, errors}.
import * as THREE from 'three';
import { TilesRenderer } from '3d-tiles-renderer';
import * as S from './shaders.js';

const state = (window.macchia = { ready: false, settled: false, frames: 0, errors: [] });
window.addEventListener('error', (e) => state.errors.push(String(e.message)));
const params = new URLSearchParams(location.search);
const meta = await (await fetch('macchia.json')).json();
const frame = meta.frame, light = meta.light;

// The page's world: east, north, up at the local origin (≈ the local frame).
const W = frame.world;
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const O = W.origin_ecef, E = W.east, N = W.north, U = W.up;
const ecefToWorld = new THREE.Matrix4().set(
  E[0], E[1], E[2], -dot(E, O),
  N[0], N[1], N[2], -dot(N, O),
  U[0], U[1], U[2], -dot(U, O),
  0, 0, 0, 1);

// A local point's ECEF place and axes, from the frame's grid of samples.
function onGlobe(x, y, z) {
  const g = frame.grid, s = frame.samples, P = frame.points;
  const fi = ((x - g.x_min_m) / g.width_m) * (s - 1), fj = ((g.y_max_m - y) / g.height_m) * (s - 1);
  const i = Math.min(Math.max(Math.floor(fi), 0), s - 2), j = Math.min(Math.max(Math.floor(fj), 0), s - 2);
  const u = fi - i, v = fj - j;
  const at = (k) => {
    const a = P[j * s + i][k], b = P[j * s + i + 1][k], c = P[(j + 1) * s + i][k], d = P[(j + 1) * s + i + 1][k];
    return (1 - v) * ((1 - u) * a + u * b) + v * ((1 - u) * c + u * d);
  };
  const up = new THREE.Vector3(at(3), at(4), at(5)).normalize();
  const east = new THREE.Vector3(at(6), at(7), at(8)).normalize();
  const north = new THREE.Vector3().crossVectors(up, east).normalize();
  const p = new THREE.Vector3(at(0), at(1), at(2)).addScaledVector(up, z);
  return { p, up, east, north };
}

// A plain depth buffer (near 1 m): a logarithmic one writes gl_FragDepth, which
// turns off early depth tests, and a software renderer then shades every layer.
const renderer = new THREE.WebGLRenderer({ antialias: params.get('aa') !== '0', preserveDrawingBuffer: true });
if (!renderer.capabilities.isWebGL2) throw new Error('WebGL2 is required');
renderer.setPixelRatio(1);
renderer.setSize(window.innerWidth, window.innerHeight);
renderer.toneMapping = THREE.NoToneMapping;
renderer.outputColorSpace = THREE.LinearSRGBColorSpace; // the shaders encode sRGB themselves
document.body.appendChild(renderer.domElement);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(60, window.innerWidth / window.innerHeight, 1, 300000);
camera.up.set(0, 0, 1);

// The light's tables and grids.
const half = async (file) => new Uint16Array(await (await fetch(file)).arrayBuffer());
const grid = async (file) => {
  const t = new THREE.DataTexture(await half(file), light.grids.width, light.grids.height, THREE.RedFormat, THREE.HalfFloatType);
  t.minFilter = t.magFilter = THREE.LinearFilter;
  t.wrapS = t.wrapT = THREE.ClampToEdgeWrapping;
  t.flipY = false;
  t.needsUpdate = true;
  return t;
};
const [sunSeen, skySeen, shore] = await Promise.all([grid(light.grids.sun_seen), grid(light.grids.sky_seen), grid(light.grids.shore)]);
const airTables = await Promise.all(light.air.map(async (a) => {
  const d = await half(a.file);
  const [su, sv] = a.sky, [au, av, aw] = a.air;
  const skyN = su * sv * 4, airN = au * av * aw * 4;
  const sky = new THREE.DataTexture(d.subarray(0, skyN), su, sv, THREE.RGBAFormat, THREE.HalfFloatType);
  const mk3 = (o) => {
    const t = new THREE.Data3DTexture(d.subarray(o, o + airN), au, av, aw);
    t.format = THREE.RGBAFormat;
    t.type = THREE.HalfFloatType;
    return t;
  };
  const tex = [sky, mk3(skyN), mk3(skyN + airN)];
  for (const t of tex) {
    t.minFilter = t.magFilter = THREE.LinearFilter;
    t.wrapS = t.wrapT = t.wrapR = THREE.ClampToEdgeWrapping;
    t.unpackAlignment = 1;
    t.needsUpdate = true;
  }
  return { altitude: a.altitude_m, sky: tex[0], airIn: tex[1], airT: tex[2], su, sv, au, av, aw, max: a.max_distance_m };
}));

const g = frame.grid;
const uniforms = {
  uSunDir: { value: new THREE.Vector3(...light.sun_dir) },
  uSunColour: { value: new THREE.Vector3(...light.sun_colour) },
  uSkyAmbient: { value: new THREE.Vector3(...light.sky_ambient) },
  uSunScale: { value: new THREE.Vector3(...light.sun_scale) },
  uExposure: { value: light.exposure },
  uCamera: { value: new THREE.Vector3() },
  uSunSeen: { value: sunSeen }, uSkySeen: { value: skySeen }, uShore: { value: shore },
  uGridMap: { value: new THREE.Vector4(g.x_min_m, g.y_max_m, 1 / g.width_m, 1 / g.height_m) },
  uSkyView: { value: null }, uAirIn: { value: null }, uAirT: { value: null },
  uSkyGrid: { value: new THREE.Vector2() }, uAirGrid: { value: new THREE.Vector3() },
  uAirMaxDist: { value: 1 },
  uSeaLevel: { value: frame.sea_level_m },
  uMask: { value: params.get('mask') === '1' ? 1 : 0 },
  uInvViewProj: { value: new THREE.Matrix4() },
};
// The air at the camera's height: the nearest table of the ladder.
function airFor(altitude) {
  let best = airTables[0];
  for (const t of airTables)
    if (Math.abs(Math.log(Math.max(altitude, 1) / t.altitude)) < Math.abs(Math.log(Math.max(altitude, 1) / best.altitude))) best = t;
  uniforms.uSkyView.value = best.sky;
  uniforms.uAirIn.value = best.airIn;
  uniforms.uAirT.value = best.airT;
  uniforms.uSkyGrid.value.set(best.su, best.sv);
  uniforms.uAirGrid.value.set(best.au, best.av, best.aw);
  uniforms.uAirMaxDist.value = best.max;
}

const material = (vert, frag, extra = {}, opts = {}) =>
  new THREE.ShaderMaterial({
    uniforms: { ...uniforms, ...extra },
    vertexShader: S.common + vert,
    fragmentShader: S.common + frag,
    ...opts,
  });
const terrainMaterials = new Map(), plantMaterials = new Map();
function terrainMaterial(map) {
  if (!terrainMaterials.has(map)) terrainMaterials.set(map, material(S.terrainVert, S.terrainFrag, { map: { value: map } }));
  return terrainMaterials.get(map);
}
// Materials by their glTF names (tiles/tile_content.cpp): terrain, sea, lake,
// "<species> bark|leaves", walls_N, tiled_roofs, grass. The tileset's water is
// for other clients: the page draws its own sea (below) and shades the lakes.
let lakeMaterial = null;
function relight(obj) {
  obj.traverse((o) => {
    if (!o.isMesh && !o.isPoints) return;
    const m = o.material, name = m.name || '';
    if (name === 'sea') {
      o.visible = false;
    } else if (name === 'lake') {
      if (!lakeMaterial) lakeMaterial = material(S.seaVert, S.seaFrag, { uLake: { value: 1 } }, { side: THREE.DoubleSide });
      o.material = lakeMaterial;
    } else if (o.isPoints) {
      o.material = material(S.grassVert, S.grassFrag, {}, { vertexColors: true });
    } else if (name === 'terrain') {
      o.material = terrainMaterial(m.map);
    } else if (name.startsWith('walls_') || name === 'tiled_roofs') {
      const c = m.color;
      o.material = material(S.plantVert, S.buildingFrag, { uAlbedo: { value: new THREE.Vector3(c.r, c.g, c.b) } });
    } else {
      const key = m.uuid;
      if (!plantMaterials.has(key)) {
        const leaves = name.endsWith(' leaves');
        plantMaterials.set(key, material(S.plantVert, S.plantFrag, {
          map: { value: m.map }, uLeaves: { value: leaves ? 1 : 0 }, uTextured: { value: m.map ? 1 : 0 },
        }, { vertexColors: !!o.geometry.attributes.color, side: leaves ? THREE.DoubleSide : THREE.FrontSide }));
      }
      o.material = plantMaterials.get(key);
    }
    o.frustumCulled = !o.isInstancedMesh;
  });
}

// The tiles, placed in the page's world.
const tiles = new TilesRenderer(new URL('tileset.json', location.href).href);
tiles.errorTarget = Number(params.get('error') || 12);
tiles.group.matrixAutoUpdate = false;
tiles.group.matrix.copy(ecefToWorld);
tiles.group.matrixWorldNeedsUpdate = true;
tiles.setCamera(camera);
tiles.setResolutionFromRenderer(camera, renderer);
tiles.addEventListener('load-model', (e) => relight(e.scene));
tiles.addEventListener('load-error', (e) => state.errors.push(String(e.error || e.url)));
scene.add(tiles.group);

// The sea: a fan of quads at sea level out to the horizon, on the globe.
{
  const rings = [], n = 48, R = 6371000;
  const cx = g.x_min_m + g.width_m / 2, cy = g.y_max_m - g.height_m / 2;
  const radii = [0, 250, 500, 1000, 2000, 3000, 4000, 6000, 8000, 12000, 20000, 35000, 60000, 120000];
  const pos = [];
  for (const r of radii)
    for (let k = 0; k < n; ++k) {
      const a = (2 * Math.PI * k) / n, x = cx + r * Math.cos(a), y = cy + r * Math.sin(a);
      const inside = x >= g.x_min_m && x <= g.x_min_m + g.width_m && y <= g.y_max_m && y >= g.y_max_m - g.height_m;
      let p;
      if (inside) p = onGlobe(x, y, frame.sea_level_m).p.applyMatrix4(ecefToWorld);
      else p = new THREE.Vector3(x, y, frame.sea_level_m - (x * x + y * y) / (2 * R)); // the Earth's curve
      pos.push(p.x, p.y, p.z);
    }
  const idx = [];
  for (let i = 0; i + 1 < radii.length; ++i)
    for (let k = 0; k < n; ++k) {
      const a = i * n + k, b = i * n + ((k + 1) % n), c = a + n, d = b + n;
      idx.push(a, c, b, b, c, d);
    }
  // Finer inside the grid: the coast is where the sea meets the terrain.
  const geo = new THREE.BufferGeometry();
  geo.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
  geo.setAttribute('normal', new THREE.Float32BufferAttribute(new Float32Array(pos.length).map((_, i) => (i % 3 === 2 ? 1 : 0)), 3));
  geo.setAttribute('uv', new THREE.Float32BufferAttribute(new Float32Array((pos.length / 3) * 2), 2));
  geo.setIndex(idx);
  const sea = new THREE.Mesh(geo, material(S.seaVert, S.seaFrag, { uLake: { value: 0 } }, { side: THREE.DoubleSide }));
  sea.frustumCulled = false;
  scene.add(sea);
}
// The sky, drawn where nothing else is.
{
  const geo = new THREE.BufferGeometry();
  geo.setAttribute('position', new THREE.Float32BufferAttribute(new Float32Array(9), 3));
  const sky = new THREE.Mesh(geo, material(S.skyVert, S.skyFrag, {}, { depthWrite: false, depthTest: false }));
  sky.frustumCulled = false;
  sky.renderOrder = -1;
  scene.add(sky);
}

// The camera from a local pose.
function setPose([x, y, z, heading, pitch, fov]) {
  const at = onGlobe(x, y, z);
  const h = THREE.MathUtils.degToRad(heading), p = THREE.MathUtils.degToRad(pitch);
  const level = at.east.clone().multiplyScalar(Math.sin(h)).addScaledVector(at.north, Math.cos(h));
  const fwd = level.clone().multiplyScalar(Math.cos(p)).addScaledVector(at.up, Math.sin(p));
  const up = at.up.clone().multiplyScalar(Math.cos(p)).addScaledVector(level, -Math.sin(p));
  const rot = new THREE.Matrix3().setFromMatrix4(ecefToWorld);
  camera.position.copy(at.p.applyMatrix4(ecefToWorld));
  camera.up.copy(up.applyMatrix3(rot).normalize());
  camera.lookAt(camera.position.clone().add(fwd.applyMatrix3(rot)));
  const aspect = window.innerWidth / window.innerHeight;
  camera.fov = THREE.MathUtils.radToDeg(2 * Math.atan(Math.tan(THREE.MathUtils.degToRad(fov) / 2) / aspect));
  camera.aspect = aspect;
  camera.updateProjectionMatrix();
  camera.updateMatrixWorld();
  state.pose = [x, y, z, heading, pitch, fov];
}
const num = (k, d) => (params.has(k) ? Number(params.get(k)) : d);
const c0 = meta.camera;
setPose([num('x', c0[0]), num('y', c0[1]), num('z', c0[2]), num('heading', c0[3]), num('pitch', c0[4]), num('fov', c0[5])]);

// Fly and walk: drag to look, keys to move; walking keeps 1.7 m over the tiles.
const keys = new Set();
let mode = 'fly', yaw = 0, look = 0, dragging = false, player = null;
const panel = document.getElementById('panel');
if (params.get('ui') === '0') panel.classList.add('hidden');
window.addEventListener('keydown', (e) => {
  keys.add(e.code);
  if (e.code === 'KeyF') mode = 'fly';
  if (e.code === 'KeyG') mode = 'walk';
  document.getElementById('mode').textContent = mode;
});
window.addEventListener('keyup', (e) => keys.delete(e.code));
renderer.domElement.addEventListener('pointerdown', () => (dragging = true));
window.addEventListener('pointerup', () => (dragging = false));
window.addEventListener('pointermove', (e) => {
  if (!dragging) return;
  yaw -= e.movementX * 0.003;
  look -= e.movementY * 0.003;
});
const ray = new THREE.Raycaster();
function move(dt) {
  if (yaw || look) {
    const f = new THREE.Vector3();
    camera.getWorldDirection(f);
    f.applyAxisAngle(new THREE.Vector3(0, 0, 1), yaw);
    const side = new THREE.Vector3().crossVectors(f, new THREE.Vector3(0, 0, 1)).normalize();
    f.applyAxisAngle(side, look);
    camera.up.set(0, 0, 1);
    camera.lookAt(camera.position.clone().add(f));
    yaw = look = 0;
  }
  const speed = (keys.has('ShiftLeft') ? 10 : 1) * (mode === 'walk' ? 1.4 : 40);
  const f = new THREE.Vector3();
  camera.getWorldDirection(f);
  if (mode === 'walk') f.z = 0;
  f.normalize();
  const side = new THREE.Vector3().crossVectors(f, new THREE.Vector3(0, 0, 1)).normalize();
  const d = new THREE.Vector3();
  if (keys.has('KeyW')) d.add(f);
  if (keys.has('KeyS')) d.sub(f);
  if (keys.has('KeyD')) d.add(side);
  if (keys.has('KeyA')) d.sub(side);
  if (keys.has('KeyE') && mode === 'fly') d.z += 1;
  if (keys.has('KeyQ') && mode === 'fly') d.z -= 1;
  if (d.lengthSq() === 0) return;
  camera.position.addScaledVector(d.normalize(), speed * dt);
  if (mode === 'walk') {
    ray.set(camera.position.clone().add(new THREE.Vector3(0, 0, 500)), new THREE.Vector3(0, 0, -1));
    const hit = ray.intersectObject(tiles.group, true)[0];
    if (hit) camera.position.z = hit.point.z + 1.7;
  }
  camera.updateMatrixWorld();
}

// The path player: a baked `macchia walk` path, one pose per frame at its fps.
const select = document.getElementById('paths');
for (const p of meta.paths) select.add(new Option(`${p.name} (${p.poses.length} frames)`, p.name));
function play(name) {
  const p = meta.paths.find((q) => q.name === name);
  if (p) player = { path: p, t0: performance.now() };
}
document.getElementById('play').addEventListener('click', () => play(select.value));
if (params.has('path')) play(params.get('path'));

let last = performance.now(), quiet = 0;
function frameLoop(now) {
  const dt = Math.min(0.1, (now - last) / 1000);
  last = now;
  if (player) {
    const k = Math.floor(((now - player.t0) / 1000) * player.path.fps);
    if (k >= player.path.poses.length) player = null;
    else setPose(player.path.poses[k]);
  } else move(dt);
  camera.updateMatrixWorld();
  tiles.update();
  uniforms.uCamera.value.copy(camera.position);
  const h = camera.position.z;
  airFor(h);
  uniforms.uInvViewProj.value.multiplyMatrices(camera.matrixWorld, camera.projectionMatrixInverse);
  renderer.render(scene, camera);
  state.frames++;
  // Settled: nothing downloading or parsing for a few frames in a row.
  const st = tiles.stats || {};
  window.tilesStats = st;
  const busy = (st.queued || 0) + (st.downloading || 0) + (st.parsing || 0) + (st.loaded > 0 ? 0 : 1);
  quiet = busy === 0 && state.frames > 2 ? quiet + 1 : 0;
  state.settled = quiet > 2;
  state.tilesLoaded = tiles.stats ? tiles.stats.loaded ?? null : null;
  document.getElementById('status').textContent = state.settled ? '' : 'loading…';
  // A still view (ui=0, no path) stops drawing once settled: a screenshot
  // then takes the last frame instead of waiting for a software renderer's next.
  if (state.settled && params.get('ui') === '0' && !player) return;
  requestAnimationFrame(frameLoop);
}
window.addEventListener('resize', () => {
  renderer.setSize(window.innerWidth, window.innerHeight);
  tiles.setResolutionFromRenderer(camera, renderer);
  if (state.pose) setPose(state.pose);
});
state.ready = true;
requestAnimationFrame(frameLoop);
