// The terrain seen from straight above: its height into a float texture, so
// cover sits exactly on the drawn mesh (not on the DEM it simplifies).
layout(location = 0) in vec3 aPosition;
uniform vec4 uRect; // xMin, yMax, width, height (metres)
out float vHeight;
void main() {
  vHeight = aPosition.z;
  vec2 uv = vec2((aPosition.x - uRect.x) / uRect.z, (aPosition.y - (uRect.y - uRect.w)) / uRect.w);
  gl_Position = vec4(uv * 2.0 - 1.0, 0.5, 1.0);
}
