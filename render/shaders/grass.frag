in vec2 vUv;
flat in float vLayer;
in float vFade;
in vec2 vSeen;
in vec3 vAirT, vAirIn;
uniform sampler2DArray uGrass;
uniform vec3 uSkyAmbient;
out vec4 oColour;
void main() {
  vec4 t = texture(uGrass, vec3(vUv, vLayer));
  if (t.a < 0.5 || !ditherKeep(vFade)) discard;
  // Blades catch the sun from above and the sky all round; darker at the base.
  float light = 0.55 + 0.45 * max(uSunDir.z, 0.0);
  vec3 c = t.rgb * (uSunColour * light * 0.8 * vSeen.x + uSkyAmbient * vSeen.y) *
           mix(0.6, 1.0, 1.0 - vUv.y);
  oColour = vec4(toneMap(c * vAirT + vAirIn), 1.0);
}
