// The lowest LOD of high cover: an axial billboard of the model's picture.
layout(location = 0) in vec2 aCorner;
layout(location = 3) in vec4 aInstance; // x, y, scale, rotation
layout(location = 4) in vec2 aFadeWide; // dithered fade, width against height
uniform mat4 uViewProj;
uniform vec2 uSize;  // model width (2 x radius) and height at scale 1
uniform float uLayer;
out vec2 vUv;
out vec3 vWorld;
out vec2 vSeen; // the terrain's sun and sky at the plant: per vertex, not per fragment
out float vFade;
out vec3 vAirT, vAirIn; // the air to the camera, per vertex
void main() {
  vec2 p = aInstance.xy;
  vec2 toCam = uCamera.xy - p;
  vec2 side = vec2(-toCam.y, toCam.x) / max(length(toCam), 1e-3);
  vec3 world = vec3(p, groundAt(p) - 0.1 * aInstance.z) +
               vec3(side * (aCorner.x - 0.5) * uSize.x * aFadeWide.y * aInstance.z, aCorner.y * uSize.y * aInstance.z);
  vUv = vec2(aCorner.x, 1.0 - aCorner.y);
  vWorld = world;
  vSeen = vec2(sunSeen(world), skySeen(world));
  hazeTerms(world, vAirT, vAirIn);
  vFade = aFadeWide.x;
  gl_Position = uViewProj * vec4(world, 1.0);
}
