// A building into the sun's depth map: placed as building.vert places it.
layout(location = 0) in vec3 aPosition;
layout(location = 3) in vec4 aPlace; // x, y, base, eaves (metres)
layout(location = 4) in vec4 aSize;  // width, depth, heading (radians), ridge over the eaves
uniform mat4 uViewProj;
uniform float uRoof;
void main() {
  float c = cos(aSize.z), s = sin(aSize.z);
  float up = uRoof > 0.5 ? aSize.w : aPlace.w - aPlace.z;
  vec3 p = aPosition * vec3(aSize.x, aSize.y, max(up, 0.01));
  vec3 world = vec3(aPlace.xy + vec2(c * p.x - s * p.y, s * p.x + c * p.y),
                    (uRoof > 0.5 ? aPlace.w : aPlace.z) + p.z);
  gl_Position = uViewProj * vec4(world, 1.0);
}
