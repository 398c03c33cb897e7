// Bakes a model's side view into its impostor texture (orthographic).
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec3 aColour;
layout(location = 5) in vec3 aUvMaterial;
uniform vec2 uSize; // width, height of the model
uniform float uLayerBase;
out vec3 vColour;
out vec3 vNormal;
out vec2 vUv;
flat out float vLayer;
flat out float vLeaves;
void main() {
  vColour = aColour;
  vNormal = aNormal;
  vUv = aUvMaterial.xy;
  vLayer = aUvMaterial.z < 0.5 ? 0.0 : uLayerBase + aUvMaterial.z - 1.0;
  vLeaves = aUvMaterial.z > 1.5 ? 1.0 : 0.0;
  gl_Position = vec4(aPosition.x / (0.5 * uSize.x), aPosition.z / uSize.y * 2.0 - 1.0, 0.5 + aPosition.y / (4.0 * uSize.x), 1.0);
}
