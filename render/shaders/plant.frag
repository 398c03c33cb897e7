in vec3 vNormal;
in vec3 vColour;
in vec2 vSeen;
in float vFade;
in vec2 vUv;
in vec3 vAirT, vAirIn;
flat in float vLayer;
flat in float vLeaves;
uniform vec3 uSkyAmbient;
uniform sampler2DArray uPlantTextures; // layer 0 white; per species bark, leaves
out vec4 oColour;
void main() {
  if (!ditherKeep(vFade)) discard;
  // Leaf cards stay inside their card (no wrap-around bleeding); bark repeats.
  vec2 uv = vLeaves > 0.5 ? clamp(vUv, 0.004, 0.996) : vUv;
  vec4 t = texture(uPlantTextures, vec3(uv, vLayer));
  float alpha = 1.0;
  if (vLeaves > 0.5) {
    t.a = leafCoverage(t.a, uPlantTextures, uv);
    // Alpha to coverage with the cut-out's edge sharpened to about a pixel:
    // leaves stay crisp near and thin out smoothly far away.
    alpha = (t.a - 0.5) / max(fwidth(t.a), 1e-4) + 0.5;
    if (alpha <= 0.0) discard;
  }
  vec3 n = normalize(vNormal);
  // Foliage scatters light: a wrapped Lambert term, and leaves let some
  // through from behind.
  float sun = clamp((dot(n, uSunDir) + 0.35) / 1.35, 0.0, 1.0) +
              vLeaves * 0.2 * max(dot(-n, uSunDir), 0.0);
  vec3 albedo = vColour * t.rgb * 0.8; // leaves absorb most light
  vec3 c = albedo * (uSunColour * sun * vSeen.x + uSkyAmbient * (0.6 + 0.4 * n.z) * vSeen.y);
  oColour = vec4(toneMap(c * vAirT + vAirIn), clamp(alpha, 0.0, 1.0));
}
