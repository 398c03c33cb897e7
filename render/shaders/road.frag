// Each surface its own texture, made here from the road's own coordinates
// (metres along and across): asphalt with a dashed centre line and edge lines
// on the wider roads, paving stones in courses, gravel, a dirt track with its
// wheel ruts. Far away (uDetail 0), the surface's plain colour.
in vec3 vNormal;
in vec3 vWorld;
in vec4 vRoad;
in vec2 vSeen;
uniform vec3 uSkyAmbient;
uniform float uDetail;
uniform vec3 uSurface[4]; // linear: asphalt, paving stones, gravel, dirt
out vec4 oColour;
float hash(vec2 p) { return fract(sin(dot(p, vec2(127.1, 311.7))) * 43758.5453); }
float noise(vec2 p) {
  vec2 i = floor(p), f = fract(p);
  f = f * f * (3.0 - 2.0 * f);
  return mix(mix(hash(i), hash(i + vec2(1, 0)), f.x), mix(hash(i + vec2(0, 1)), hash(i + vec2(1, 1)), f.x), f.y);
}
void main() {
  vec3 n = normalize(vNormal);
  int surface = int(vRoad.w + 0.5);
  vec3 albedo = uSurface[surface];
  float along = vRoad.x, across = vRoad.y, hw = vRoad.z;
  bool top = n.z > 0.5;
  if (uDetail > 0.5 && top) {
    vec2 uv = vec2(along, across);
    if (surface == 0) {
      albedo *= 0.85 + 0.3 * noise(uv * 3.0);
      bool wide = hw > 2.9;
      if (wide && abs(across) < 0.07 && fract(along / 9.0) < 0.45) albedo = vec3(0.75);
      if (wide && abs(abs(across) - (hw - 0.35)) < 0.06) albedo = vec3(0.75);
    } else if (surface == 1) {
      vec2 cell = vec2(along / 0.6 + 0.5 * floor(across / 0.3), across / 0.3);
      vec2 f = fract(cell);
      float joint = min(min(f.x, 1.0 - f.x) * 0.6, min(f.y, 1.0 - f.y) * 0.3);
      albedo *= (0.8 + 0.3 * hash(floor(cell))) * (joint < 0.012 ? 0.6 : 1.0);
    } else if (surface == 2) {
      albedo *= 0.75 + 0.45 * hash(floor(uv * 12.0));
    } else {
      float rut = smoothstep(0.15, 0.45, abs(abs(across) - 0.8));
      albedo *= (0.8 + 0.35 * noise(uv * 1.5)) * mix(0.85, 1.0, rut);
    }
  } else if (!top) {
    albedo = vec3(0.55, 0.53, 0.5); // kerbs and decks: concrete
  }
  float sun = max(dot(n, uSunDir), 0.0);
  float shade = plantShadow(vWorld, n);
  vec3 c = albedo * (uSunColour * sun * vSeen.x * shade +
                     uSkyAmbient * (0.55 + 0.45 * n.z) * vSeen.y);
  oColour = vec4(toneMap(applyHaze(c, vWorld)), 1.0);
}
