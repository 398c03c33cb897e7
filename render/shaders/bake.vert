// Bakes a model's side view into its impostor texture (orthographic).
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec3 aColour;
uniform vec2 uSize; // width, height of the model
out vec3 vColour;
out vec3 vNormal;
void main() {
  vColour = aColour;
  vNormal = aNormal;
  gl_Position = vec4(aPosition.x / (0.5 * uSize.x), aPosition.z / uSize.y * 2.0 - 1.0, 0.5 + aPosition.y / (4.0 * uSize.x), 1.0);
}
