in vec3 vColour;
in vec3 vNormal;
in vec2 vUv;
flat in float vLayer;
flat in float vLeaves;
uniform sampler2DArray uPlantTextures;
out vec4 oColour;
void main() {
  vec2 uv = vLeaves > 0.5 ? clamp(vUv, 0.004, 0.996) : vUv;
  vec4 t = texture(uPlantTextures, vec3(uv, vLayer));
  if (vLeaves > 0.5 && leafCoverage(t.a, uPlantTextures, uv) < 0.5) discard;
  vec3 n = normalize(vNormal);
  float shade = 0.55 + 0.45 * clamp(0.4 * n.z - 0.6 * n.y + 0.5, 0.0, 1.0); // lit from above and the front
  oColour = vec4(srgbToLinear(vColour) * t.rgb * shade, 1.0);
}
