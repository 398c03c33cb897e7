// Shared by every shader (prepended by the renderer): sky and aerial perspective.
uniform vec3 uSunDir;      // towards the sun, local frame (z up)
uniform vec3 uSunColour;   // linear radiance of direct sun
uniform vec3 uCamera;      // local metres
uniform float uHazeDensity; // per metre
uniform sampler2D uSunSeen; // DEM grid: the sun seen (1) or hidden by terrain (0)
uniform sampler2D uSkySeen; // DEM grid: the share of the sky the terrain leaves open
uniform vec4 uGridMap;      // the DEM grid: x min, y max, 1 / width, 1 / height (metres)
uniform float uSkyLevel;    // the sky's brightness for this sun (1 when high; texturing::lightAt)

vec2 gridUv(vec2 xy) {
  return vec2((xy.x - uGridMap.x) * uGridMap.z, (uGridMap.y - xy.y) * uGridMap.w);
}
float sunSeen(vec3 world) { return texture(uSunSeen, gridUv(world.xy)).r; }
float skySeen(vec3 world) { return texture(uSkySeen, gridUv(world.xy)).r; }

// sRGB-encoded colour to linear light (IEC 61966-2-1; geo/colour_space.hpp on the CPU).
vec3 srgbToLinear(vec3 s) {
  return mix(s / 12.92, pow((s + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), s));
}

vec3 skyColour(vec3 dir) {
  float e = clamp(dir.z, -0.2, 1.0);
  vec3 horizon = vec3(0.70, 0.78, 0.86);
  vec3 zenith = vec3(0.16, 0.34, 0.66);
  vec3 c = mix(horizon, zenith, pow(max(e, 0.0), 0.55)) * uSkyLevel;
  float s = max(dot(normalize(dir), uSunDir), 0.0);
  c += uSunColour * (0.08 * pow(s, 8.0) + 0.25 * pow(s, 64.0));
  return c;
}

// The haze towards a point: exponential height fog (scale height 1.2 km),
// integrated along the ray, in the colour of the horizon sky.
vec3 applyHaze(vec3 colour, vec3 world) {
  vec3 d = world - uCamera;
  float dist = length(d);
  const float H = 1200.0;
  float h0 = max(uCamera.z, 0.0), h1 = max(world.z, 0.0);
  float dh = h1 - h0;
  float column = abs(dh) > 1.0 ? H * (exp(-h0 / H) - exp(-h1 / H)) / dh : exp(-h0 / H);
  float f = 1.0 - exp(-dist * uHazeDensity * column);
  vec3 dir = d / max(dist, 1e-3);
  vec3 haze = skyColour(vec3(dir.xy, 0.02)) * vec3(0.86, 0.92, 1.0); // a bluish summer haze
  return mix(colour, haze, f);
}

// Filmic tone curve (Narkowicz's ACES fit): keeps bright sand and sky from clipping.
vec3 toneMap(vec3 c) {
  c *= 0.72;
  return clamp((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
}
