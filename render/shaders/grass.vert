// One instance per grass billboard: an axial quad turned towards the camera
// about the vertical, expanded here from the instance's point.
layout(location = 0) in vec2 aCorner;   // unit quad: x 0..1, y 0..1
layout(location = 1) in vec4 aInstance; // x, y, scale (0..1), texture layer
uniform mat4 uViewProj;
uniform vec2 uHeightRange[16];          // per layer: min, max height
uniform float uDistance, uFade;         // D and the fade band
out vec2 vUv;
flat out float vLayer;
out float vFade;
out vec3 vWorld;
out vec2 vSeen; // the terrain's sun and sky at the plant: per vertex, not per fragment
out vec3 vAirT, vAirIn; // the air to the camera, per vertex
void main() {
  vec2 p = aInstance.xy;
  int layer = int(aInstance.w);
  vec2 hr = uHeightRange[layer];
  float h = mix(hr.x, hr.y, aInstance.z);
  vec2 toCam = uCamera.xy - p;
  float d = length(toCam);
  vec2 side = vec2(-toCam.y, toCam.x) / max(d, 1e-3);
  vec3 base = vec3(p, groundAt(p) - 0.05);
  vec3 world = base + vec3(side * (aCorner.x - 0.5) * h * 0.9, aCorner.y * h);
  vUv = vec2(aCorner.x, 1.0 - aCorner.y);
  vLayer = aInstance.w;
  vFade = clamp((uDistance - length(world - uCamera)) / uFade, 0.0, 1.0);
  vWorld = world;
  vSeen = vec2(sunSeen(world) * plantShadow(world, vec3(0.0, 0.0, 1.0)), skySeen(world));
  hazeTerms(world, vAirT, vAirIn);
  gl_Position = uViewProj * vec4(world, 1.0);
}
