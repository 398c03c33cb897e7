// Instanced high-cover meshes: a species' model at one LOD.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec3 aColour;
layout(location = 3) in vec4 aInstance;   // x, y, scale, rotation (radians)
layout(location = 4) in vec2 aFadeWide;   // dithered fade (negative: the complement), width
layout(location = 5) in vec3 aUvMaterial; // texture u, v; material (0 plain, 1 bark, 2 leaves)
uniform mat4 uViewProj;
uniform float uModelHeight; // the model's height at scale 1
uniform float uLayerBase;   // the species' bark layer in the plant textures (its leaves next)
out vec3 vNormal;
out vec3 vColour;
out vec2 vSeen; // the sun (the terrain's and the plants' shadows) and the sky, per vertex
out float vFade;
out vec2 vUv;
out vec3 vAirT, vAirIn; // the air to the camera, per vertex (a plant is small)
flat out float vLayer;
flat out float vLeaves;
void main() {
  float c = cos(aInstance.w), s = sin(aInstance.w);
  mat2 r = mat2(c, s, -s, c);
  vec3 local = vec3(r * aPosition.xy * aFadeWide.y, aPosition.z) * aInstance.z;
  vec3 world = vec3(aInstance.xy, groundAt(aInstance.xy) - 0.1 * aInstance.z) + local +
               windSway(aPosition, aInstance.xy, uModelHeight, aUvMaterial.z) * aInstance.z;
  vNormal = normalize(vec3(r * aNormal.xy / aFadeWide.y, aNormal.z));
  vColour = srgbToLinear(aColour); // sRGB vertex colours
  // The plants' shadows per vertex too: a leaf card is a few centimetres to
  // a few decimetres, and a thicket's cards cover the frame several deep.
  vSeen = vec2(sunSeen(world) * plantShadow(world, vNormal), skySeen(world));
  hazeTerms(world, vAirT, vAirIn);
  vFade = aFadeWide.x;
  vUv = aUvMaterial.xy;
  vLayer = aUvMaterial.z < 0.5 ? 0.0 : uLayerBase + aUvMaterial.z - 1.0;
  vLeaves = aUvMaterial.z > 1.5 ? 1.0 : 0.0;
  gl_Position = uViewProj * vec4(world, 1.0);
}
