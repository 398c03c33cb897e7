// GLSL ES 3.00 ports of the renderer's shaders (render/shaders/*.glsl): the
// same light model, sky and aerial perspective from the same tables
// (macchia.json "light"), so the page looks as `macchia render` does. Not
// here: the renderer's near ground detail, plant cast shadows and windows.

export const common = /* glsl */ `
precision highp float;
precision highp sampler3D;
uniform vec3 uSunDir;
uniform vec3 uSunColour;
uniform vec3 uCamera;
uniform sampler2D uSunSeen, uSkySeen, uShore;
uniform vec4 uGridMap;
uniform sampler2D uSkyView;
uniform sampler3D uAirIn, uAirT;
uniform vec2 uSkyGrid;
uniform vec3 uAirGrid;
uniform float uAirMaxDist;
uniform vec3 uSunScale;
uniform float uExposure;
uniform vec3 uSkyAmbient;
uniform float uSeaLevel;
uniform float uMask; // 1: white geometry (the page's skyline test)

vec2 gridUv(vec2 xy) {
  return vec2((xy.x - uGridMap.x) * uGridMap.z, (uGridMap.y - xy.y) * uGridMap.w);
}
float sunSeen(vec3 w) { return texture(uSunSeen, gridUv(w.xy)).r; }
float skySeen(vec3 w) { return texture(uSkySeen, gridUv(w.xy)).r; }
vec2 airUv(vec3 dir) {
  const float kPi = 3.14159265;
  float d = atan(dir.x, dir.y) - atan(uSunDir.x, uSunDir.y);
  float u = abs(mod(d + kPi, 2.0 * kPi) - kPi) / kPi;
  float e = asin(clamp(dir.z, -1.0, 1.0)) / (0.5 * kPi);
  return vec2(u, 0.5 + 0.5 * sign(e) * sqrt(abs(e)));
}
vec3 skyColour(vec3 dir) {
  vec2 uv = (airUv(normalize(dir)) * (uSkyGrid - 1.0) + 0.5) / uSkyGrid;
  return texture(uSkyView, uv).rgb * uSunScale;
}
void hazeTerms(vec3 world, out vec3 transmit, out vec3 inscatter) {
  vec3 d = world - uCamera;
  float dist = length(d);
  vec3 dir = d / max(dist, 1e-3);
  float w = sqrt(clamp(dist / uAirMaxDist, 0.0, 1.0));
  vec3 at = (vec3(airUv(dir), w) * (uAirGrid - 1.0) + 0.5) / uAirGrid;
  transmit = textureLod(uAirT, at, 0.0).rgb;
  inscatter = textureLod(uAirIn, at, 0.0).rgb * uSunScale;
}
vec3 applyHaze(vec3 c, vec3 world) {
  vec3 t, i;
  hazeTerms(world, t, i);
  return c * t + i;
}
vec3 toneMap(vec3 c) {
  c *= uExposure;
  return clamp((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
}
// The renderer writes to an sRGB framebuffer; a canvas takes the encoded value.
vec4 display(vec3 linear) {
  if (uMask > 0.5) return vec4(1.0);
  vec3 c = clamp(linear, 0.0, 1.0);
  return vec4(mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c)), 1.0);
}
`;

export const terrainVert = /* glsl */ `
varying vec3 vWorld;
varying vec3 vNormal;
varying vec2 vUv;
bool isPerspectiveMatrix(mat4 m) { return m[2][3] == -1.0; }
#include <logdepthbuf_pars_vertex>
void main() {
  vec4 w = modelMatrix * vec4(position, 1.0);
  vWorld = w.xyz;
  vNormal = normalize(mat3(modelMatrix) * normal);
  vUv = uv;
  gl_Position = projectionMatrix * viewMatrix * w;
  #include <logdepthbuf_vertex>
}`;

export const terrainFrag = /* glsl */ `
varying vec3 vWorld;
varying vec3 vNormal;
varying vec2 vUv;
uniform sampler2D map;
#include <logdepthbuf_pars_fragment>
void main() {
  #include <logdepthbuf_fragment>
  vec3 albedo = texture(map, vUv).rgb;
  float shore = texture(uShore, gridUv(vWorld.xy)).r;
  float wet = (1.0 - smoothstep(0.0, 14.0, shore)) * (1.0 - smoothstep(0.3, 2.5, vWorld.z - uSeaLevel));
  albedo *= mix(1.0, 0.62, wet);
  vec3 n = normalize(vNormal);
  float sun = max(dot(n, uSunDir), 0.0) * sunSeen(vWorld);
  vec3 colour = albedo * (uSunColour * sun + uSkyAmbient * (0.55 + 0.45 * n.z) * skySeen(vWorld));
  gl_FragColor = display(toneMap(applyHaze(colour, vWorld)));
}`;

// High cover (instanced): the renderer's wrapped Lambert for foliage.
export const plantVert = /* glsl */ `
varying vec3 vWorld;
varying vec3 vNormal;
varying vec2 vUv;
varying vec3 vColour;
bool isPerspectiveMatrix(mat4 m) { return m[2][3] == -1.0; }
#include <logdepthbuf_pars_vertex>
void main() {
  mat4 m = modelMatrix;
#ifdef USE_INSTANCING
  m = m * instanceMatrix;
#endif
  vec4 w = m * vec4(position, 1.0);
  vWorld = w.xyz;
  // Instances scale unevenly (a crown's width, a building's storeys): normals
  // take the inverse transpose.
  vNormal = normalize(transpose(inverse(mat3(m))) * normal);
  vUv = uv;
#ifdef USE_COLOR
  vColour = color.rgb;
#else
  vColour = vec3(1.0);
#endif
  gl_Position = projectionMatrix * viewMatrix * w;
  #include <logdepthbuf_vertex>
}`;

export const plantFrag = /* glsl */ `
varying vec3 vWorld;
varying vec3 vNormal;
varying vec2 vUv;
varying vec3 vColour;
uniform sampler2D map;
uniform float uLeaves, uTextured;
#include <logdepthbuf_pars_fragment>
void main() {
  #include <logdepthbuf_fragment>
  vec2 uv = uLeaves > 0.5 ? clamp(vUv, 0.004, 0.996) : vUv;
  vec4 t = uTextured > 0.5 ? texture(map, uv) : vec4(1.0);
  // The cut-out tested on the full-size card: mipmaps average a card's alpha
  // below the cut and a far crown would thin out to nothing.
  if (uLeaves > 0.5 && textureLod(map, uv, 0.0).a < 0.5) discard;
  vec3 n = normalize(vNormal);
  if (!gl_FrontFacing) n = -n;
  float sun = clamp((dot(n, uSunDir) + 0.35) / 1.35, 0.0, 1.0) + uLeaves * 0.2 * max(dot(-n, uSunDir), 0.0);
  vec3 albedo = vColour * t.rgb * 0.8;
  vec3 c = albedo * (uSunColour * sun * sunSeen(vWorld) + uSkyAmbient * (0.6 + 0.4 * n.z) * skySeen(vWorld));
  gl_FragColor = display(toneMap(applyHaze(c, vWorld)));
}`;

export const buildingFrag = /* glsl */ `
varying vec3 vWorld;
varying vec3 vNormal;
varying vec2 vUv;
varying vec3 vColour;
uniform vec3 uAlbedo;
#include <logdepthbuf_pars_fragment>
void main() {
  #include <logdepthbuf_fragment>
  vec3 n = normalize(vNormal);
  float sun = max(dot(n, uSunDir), 0.0);
  vec3 c = uAlbedo * (uSunColour * sun * sunSeen(vWorld) + uSkyAmbient * (0.55 + 0.45 * n.z) * skySeen(vWorld));
  gl_FragColor = display(toneMap(applyHaze(c, vWorld)));
}`;

export const grassVert = /* glsl */ `
varying vec3 vWorld;
varying vec3 vColour;
bool isPerspectiveMatrix(mat4 m) { return m[2][3] == -1.0; }
#include <logdepthbuf_pars_vertex>
void main() {
  vec4 w = modelMatrix * vec4(position, 1.0);
  vWorld = w.xyz;
  vColour = color.rgb;
  gl_Position = projectionMatrix * viewMatrix * w;
  gl_PointSize = clamp(600.0 / max(distance(w.xyz, uCamera), 1.0), 1.0, 4.0);
  #include <logdepthbuf_vertex>
}`;

export const grassFrag = /* glsl */ `
varying vec3 vWorld;
varying vec3 vColour;
#include <logdepthbuf_pars_fragment>
void main() {
  #include <logdepthbuf_fragment>
  vec3 c = vColour * 0.8 * (uSunColour * 0.75 * sunSeen(vWorld) + uSkyAmbient * skySeen(vWorld));
  gl_FragColor = display(toneMap(applyHaze(c, vWorld)));
}`;

// The sea: render/shaders/sea.frag.
export const seaVert = terrainVert;
export const seaFrag = /* glsl */ `
varying vec3 vWorld;
varying vec3 vNormal;
varying vec2 vUv;
#include <logdepthbuf_pars_fragment>
float hash(vec2 p) { return fract(sin(dot(p, vec2(127.1, 311.7))) * 43758.5453); }
float noise(vec2 p) {
  vec2 i = floor(p), f = fract(p);
  vec2 u = f * f * (3.0 - 2.0 * f);
  return mix(mix(hash(i), hash(i + vec2(1, 0)), u.x), mix(hash(i + vec2(0, 1)), hash(i + vec2(1, 1)), u.x), u.y);
}
uniform int uLake; // 1: a lake's surface (its mesh is its extent): still water, no foam
void main() {
  #include <logdepthbuf_fragment>
  vec2 uv = gridUv(vWorld.xy);
  bool inside = all(greaterThanEqual(uv, vec2(0.0))) && all(lessThanEqual(uv, vec2(1.0)));
  float shore = inside ? texture(uShore, uv).r : -1e4;
  if (uLake == 1) shore = -60.0;
  else if (shore > 0.0) discard;
  float depth = clamp(-shore / 500.0, 0.0, 1.0);
  vec3 shallow = vec3(0.05, 0.36, 0.42), deep = vec3(0.008, 0.06, 0.17);
  vec3 water = mix(shallow, deep, sqrt(depth));
  vec2 w = vWorld.xy;
  vec3 n = uLake == 1 ? vec3(0.0, 0.0, 1.0)
                      : normalize(vec3((noise(w * 0.21) - 0.5) * 0.035 + (noise(w * 0.053) - 0.5) * 0.06,
                                       (noise(w * 0.19 + 7.0) - 0.5) * 0.035 + (noise(w * 0.047 + 3.0) - 0.5) * 0.06, 1.0));
  vec3 v = normalize(uCamera - vWorld);
  float fresnel = 0.02 + 0.98 * pow(1.0 - max(dot(n, v), 0.0), 5.0);
  vec3 r = reflect(-v, n);
  vec3 colour = mix(water, skyColour(vec3(r.xy, abs(r.z))), fresnel * 0.7);
  colour += uSunColour * pow(max(dot(r, uSunDir), 0.0), 300.0) * 1.5;
  float band = uLake == 1 ? 0.0 : 1.0 - smoothstep(0.0, 16.0, -shore);
  float foam = band * smoothstep(0.35, 0.75, noise(w * 0.35) * 0.6 + noise(w * 1.3) * 0.4 + 0.25 * band);
  colour = mix(colour, vec3(0.92, 0.94, 0.93), foam * 0.85);
  gl_FragColor = display(toneMap(applyHaze(colour, vWorld)));
}`;

// The sky: a full-screen triangle at the far plane, the view ray per pixel.
export const skyVert = /* glsl */ `
uniform mat4 uInvViewProj;
varying vec3 vDir;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
  vec4 far = uInvViewProj * vec4(p, 0.5, 1.0);
  vDir = far.xyz / far.w - uCamera;
  gl_Position = vec4(p, 1.0, 1.0);
}`;
export const skyFrag = /* glsl */ `
varying vec3 vDir;
void main() {
  vec3 d = normalize(vDir);
  vec3 c = skyColour(d);
  float s = max(dot(d, uSunDir), 0.0);
  c += uSunColour * smoothstep(0.9997, 0.99985, s) * 4.0;
  if (uMask > 0.5) { gl_FragColor = vec4(0.0, 0.0, 0.0, 1.0); return; }
  gl_FragColor = display(toneMap(c));
}`;
