// A plant's mesh into the sun's depth map: placed as plant.vert places it,
// nothing else (no lighting inputs to fetch).
layout(location = 0) in vec3 aPosition;
layout(location = 3) in vec4 aInstance;   // x, y, scale, rotation (radians)
layout(location = 4) in vec2 aFadeWide;   // the width against the height
layout(location = 5) in vec3 aUvMaterial; // texture u, v; material
uniform mat4 uViewProj;
uniform float uModelHeight;
uniform float uLayerBase;
out vec2 vUv;
flat out float vLayer;
void main() {
  float c = cos(aInstance.w), s = sin(aInstance.w);
  vec3 local = vec3(mat2(c, s, -s, c) * aPosition.xy * aFadeWide.y, aPosition.z) * aInstance.z;
  vec3 world = vec3(aInstance.xy, groundAt(aInstance.xy) - 0.1 * aInstance.z) + local +
               windSway(aPosition, aInstance.xy, uModelHeight, aUvMaterial.z) * aInstance.z;
  vUv = aUvMaterial.xy;
  vLayer = aUvMaterial.z > 1.5 ? uLayerBase + 1.0 : -1.0;
  gl_Position = uViewProj * vec4(world, 1.0);
}
