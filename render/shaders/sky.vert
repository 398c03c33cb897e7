// A full-screen triangle; the view direction from the inverse camera rotation.
uniform mat4 uInvViewProj;
out vec3 vDir;
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2) * 2.0 - 1.0;
  vec4 far = uInvViewProj * vec4(p, 0.5, 1.0);
  vDir = far.xyz / far.w - uCamera;
  gl_Position = vec4(p, 0.0, 1.0); // reversed depth: 0 is the far plane
}
