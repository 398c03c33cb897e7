in vec3 vWorld;
uniform sampler2D uShore;   // signed distance to the shore over the grid
uniform vec4 uGridRect;     // xMin, yMax, width, height (metres)
uniform int uLake;
uniform int uMarkWater;     // 1: alpha 0 where water is drawn (the water pass's own mask, for tests)          // 1: a lake's surface (its mesh is its extent): still water, no foam
out vec4 oColour;

float hash(vec2 p) { return fract(sin(dot(p, vec2(127.1, 311.7))) * 43758.5453); }
float noise(vec2 p) {
  vec2 i = floor(p), f = fract(p);
  vec2 u = f * f * (3.0 - 2.0 * f);
  return mix(mix(hash(i), hash(i + vec2(1, 0)), u.x), mix(hash(i + vec2(0, 1)), hash(i + vec2(1, 1)), u.x), u.y);
}

void main() {
  vec2 uv = vec2((vWorld.x - uGridRect.x) / uGridRect.z, (uGridRect.y - vWorld.y) / uGridRect.w);
  bool inside = all(greaterThanEqual(uv, vec2(0.0))) && all(lessThanEqual(uv, vec2(1.0)));
  float shore = inside ? texture(uShore, uv).r : -1e4; // beyond the grid: open sea
  if (uLake == 1) shore = -60.0;                       // shallow, fresh water
  else if (shore > 0.0) discard;                       // land (low ground is not sea)
  float depth = clamp(-shore / 500.0, 0.0, 1.0);
  vec3 shallow = vec3(0.05, 0.36, 0.42), deep = vec3(0.008, 0.06, 0.17);
  vec3 water = mix(shallow, deep, sqrt(depth));
  // Small waves: a perturbed normal for the sky's reflection and the sun's glint.
  vec2 w = vWorld.xy;
  vec3 n = uLake == 1 ? vec3(0.0, 0.0, 1.0)
                      : normalize(vec3((noise(w * 0.21) - 0.5) * 0.035 + (noise(w * 0.053) - 0.5) * 0.06,
                                       (noise(w * 0.19 + 7.0) - 0.5) * 0.035 + (noise(w * 0.047 + 3.0) - 0.5) * 0.06, 1.0));
  vec3 v = normalize(uCamera - vWorld);
  float fresnel = 0.02 + 0.98 * pow(1.0 - max(dot(n, v), 0.0), 5.0);
  vec3 r = reflect(-v, n);
  vec3 colour = mix(water, skyColour(vec3(r.xy, abs(r.z))), fresnel * 0.7);
  colour += uSunColour * pow(max(dot(r, uSunDir), 0.0), 300.0) * 1.5;
  // Foam along the shore.
  float band = uLake == 1 ? 0.0 : 1.0 - smoothstep(0.0, 16.0, -shore);
  float foam = band * smoothstep(0.35, 0.75, noise(w * 0.35) * 0.6 + noise(w * 1.3) * 0.4 + 0.25 * band);
  colour = mix(colour, vec3(0.92, 0.94, 0.93), foam * 0.85);
  oColour = vec4(toneMap(applyHaze(colour, vWorld)), uMarkWater == 1 ? 0.0 : 1.0);
}
