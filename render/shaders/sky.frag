in vec3 vDir;
out vec4 oColour;
void main() {
  vec3 d = normalize(vDir);
  vec3 c = skyColour(d);
  float s = max(dot(d, uSunDir), 0.0);
  c += uSunColour * smoothstep(0.9997, 0.99985, s) * 4.0; // the sun's disc
  oColour = vec4(toneMap(c), 1.0);
}
