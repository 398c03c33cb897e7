in vec3 vColour;
in vec3 vNormal;
out vec4 oColour;
void main() {
  vec3 n = normalize(vNormal);
  float shade = 0.55 + 0.45 * clamp(0.4 * n.z - 0.6 * n.y + 0.5, 0.0, 1.0); // lit from above and the front
  oColour = vec4(srgbToLinear(vColour) * shade, 1.0);
}
