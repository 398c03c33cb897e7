layout(location = 0) in vec2 aPosition; // local metres
uniform mat4 uViewProj;
uniform float uSeaLevel;
out vec3 vWorld;
void main() {
  vWorld = vec3(aPosition, uSeaLevel);
  gl_Position = uViewProj * vec4(vWorld, 1.0);
}
