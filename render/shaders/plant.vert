// Instanced high-cover meshes: a species' model at one LOD.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec3 aColour;
layout(location = 3) in vec4 aInstance; // x, y, scale, rotation (radians)
layout(location = 4) in vec2 aFadeWide; // dithered fade (negative: the complement), width
uniform mat4 uViewProj;
out vec3 vNormal;
out vec3 vColour;
out vec3 vWorld;
out vec2 vSeen; // the terrain's sun and sky at the plant: per vertex, not per fragment
out float vFade;
void main() {
  float c = cos(aInstance.w), s = sin(aInstance.w);
  mat2 r = mat2(c, s, -s, c);
  vec3 local = vec3(r * aPosition.xy * aFadeWide.y, aPosition.z) * aInstance.z;
  vec3 world = vec3(aInstance.xy, groundAt(aInstance.xy) - 0.1 * aInstance.z) + local;
  vNormal = normalize(vec3(r * aNormal.xy / aFadeWide.y, aNormal.z));
  vColour = aColour;
  vWorld = world;
  vSeen = vec2(sunSeen(world), skySeen(world));
  vFade = aFadeWide.x;
  gl_Position = uViewProj * vec4(world, 1.0);
}
