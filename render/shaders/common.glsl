// Shared by every shader (prepended by the renderer): sky and aerial perspective.
uniform vec3 uSunDir;      // towards the sun, local frame (z up)
uniform vec3 uSunColour;   // linear radiance of direct sun
uniform vec3 uCamera;      // local metres
uniform sampler2D uSunSeen; // DEM grid: the sun seen (1) or hidden by terrain (0)
uniform sampler2D uSkySeen; // DEM grid: the share of the sky the terrain leaves open
uniform vec4 uGridMap;      // the DEM grid: x min, y max, 1 / width, 1 / height (metres)
// The air (geo/atmosphere.hpp, geo::SkyTables): the sky's radiance by view
// direction, the aerial perspective by direction and distance, per unit of
// the sun's irradiance (uSunScale turns that into the light model's units).
uniform sampler2D uSkyView;
uniform sampler3D uAirIn, uAirT;
uniform vec2 uSkyGrid;
uniform vec3 uAirGrid;
uniform float uAirMaxDist;
uniform float uAirOn; // 0: no air between the camera and the surfaces
uniform vec3 uSunScale;

vec2 gridUv(vec2 xy) {
  return vec2((xy.x - uGridMap.x) * uGridMap.z, (uGridMap.y - xy.y) * uGridMap.w);
}
float sunSeen(vec3 world) { return texture(uSunSeen, gridUv(world.xy)).r; }

// The plants' cast shadows (render/shadow_cascades.hpp): two cascades of one
// depth map seen from the sun, the near one inside the far one. 1 lit, 0 shadowed.
uniform sampler2DArrayShadow uShadow;
uniform mat4 uShadowVP[2];
uniform vec2 uShadowFar;   // where each cascade ends, metres from the camera
uniform vec2 uShadowTexel; // a texel of each, in metres
uniform float uShadowOn;
float plantShadow(vec3 world, vec3 normal) {
  if (uShadowOn < 0.5) return 1.0;
  float d = distance(world, uCamera);
  if (d > uShadowFar.y) return 1.0;
  int c = d < uShadowFar.x ? 0 : 1;
  // Pushed off the surface by a texel and a half: no acne on sunlit ground.
  vec4 s = uShadowVP[c] * vec4(world + normal * (1.5 * uShadowTexel[c]), 1.0);
  vec3 p = vec3(s.xy * 0.5 + 0.5, s.z);
  // One bilinear compare (2 x 2 texels): software GL pays for every tap.
  float lit = texture(uShadow, vec4(p.xy, float(c), p.z));
  // The far cascade fades out over its last tenth.
  return mix(lit, 1.0, smoothstep(0.9 * uShadowFar.y, uShadowFar.y, d));
}
float skySeen(vec3 world) { return texture(uSkySeen, gridUv(world.xy)).r; }

// sRGB-encoded colour to linear light (IEC 61966-2-1; geo/colour_space.hpp on the CPU).
vec3 srgbToLinear(vec3 s) {
  return mix(s / 12.92, pow((s + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), s));
}

// A direction as the tables hold it: the azimuth from the sun's (the sky is
// symmetric about it), 0..1; the elevation, denser near the horizon.
vec2 airUv(vec3 dir) {
  const float PI = 3.14159265;
  float d = atan(dir.x, dir.y) - atan(uSunDir.x, uSunDir.y);
  float u = abs(mod(d + PI, 2.0 * PI) - PI) / PI;
  float e = asin(clamp(dir.z, -1.0, 1.0)) / (0.5 * PI);
  return vec2(u, 0.5 + 0.5 * sign(e) * sqrt(abs(e)));
}

vec3 skyColour(vec3 dir) {
  vec2 uv = (airUv(normalize(dir)) * (uSkyGrid - 1.0) + 0.5) / uSkyGrid;
  return texture(uSkyView, uv).rgb * uSunScale;
}

// Aerial perspective: what gets through of a surface's light and what the
// air adds between it and the camera.
// The air between the camera and `world`: what it lets through and what it
// scatters in. Small things (plants, grass) take it per vertex.
void hazeTerms(vec3 world, out vec3 transmit, out vec3 inscatter) {
  if (uAirOn < 0.5) {
    transmit = vec3(1.0);
    inscatter = vec3(0.0);
    return;
  }
  vec3 d = world - uCamera;
  float dist = length(d);
  vec3 dir = d / max(dist, 1e-3);
  float w = sqrt(clamp(dist / uAirMaxDist, 0.0, 1.0));
  vec3 at = (vec3(airUv(dir), w) * (uAirGrid - 1.0) + 0.5) / uAirGrid;
  transmit = textureLod(uAirT, at, 0.0).rgb;
  inscatter = textureLod(uAirIn, at, 0.0).rgb * uSunScale;
}
vec3 applyHaze(vec3 colour, vec3 world) {
  vec3 t, i;
  hazeTerms(world, t, i);
  return colour * t + i;
}

// Filmic tone curve (Narkowicz's ACES fit): keeps bright sand and sky from clipping.
uniform float uExposure; // texturing::exposureAt(the sun's elevation)
vec3 toneMap(vec3 c) {
  c *= uExposure;
  return clamp((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
}
