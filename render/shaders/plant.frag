in vec3 vNormal;
in vec3 vColour;
in vec3 vWorld;
in vec2 vSeen;
in float vFade;
uniform vec3 uSkyAmbient;
out vec4 oColour;
void main() {
  if (!ditherKeep(vFade)) discard;
  vec3 n = normalize(vNormal);
  // Foliage scatters light: a wrapped Lambert term.
  float sun = clamp((dot(n, uSunDir) + 0.35) / 1.35, 0.0, 1.0);
  vec3 albedo = srgbToLinear(vColour) * 0.8; // sRGB vertex colours; leaves absorb most light
  float shade = plantShadow(vWorld, n);
  vec3 c = albedo * (uSunColour * sun * vSeen.x * shade + uSkyAmbient * (0.6 + 0.4 * n.z) * vSeen.y);
  oColour = vec4(toneMap(applyHaze(c, vWorld)), 1.0);
}
