// The plants into the sun's depth map: depth only, leaf cards cut out.
in vec2 vUv;
flat in float vLayer;
uniform sampler2DArray uPlantTextures;
void main() {
  vec2 uv = clamp(vUv, 0.004, 0.996);
  if (vLayer >= 0.0 &&
      leafCoverage(texture(uPlantTextures, vec3(uv, vLayer)).a, uPlantTextures, uv) < 0.5)
    discard;
}
