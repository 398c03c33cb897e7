in vec2 vUv;
in vec2 vSeen;
in float vFade;
in vec3 vAirT, vAirIn;
uniform sampler2DArray uImpostors;
uniform float uLayer;
uniform vec3 uSkyAmbient;
out vec4 oColour;
void main() {
  vec4 t = texture(uImpostors, vec3(vUv, uLayer));
  if (t.a < 0.5 || !ditherKeep(vFade)) discard;
  vec3 c = t.rgb * (uSunColour * (0.35 + 0.5 * max(uSunDir.z, 0.0)) * vSeen.x +
                    uSkyAmbient * vSeen.y);
  oColour = vec4(toneMap(c * vAirT + vAirIn), 1.0);
}
