// A building: the unit box (or, with uRoof, the unit hip roof) placed, turned
// and scaled per instance.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 3) in vec4 aPlace; // x, y, base, eaves (metres)
layout(location = 4) in vec4 aSize;  // width, depth, heading (radians), ridge over the eaves
layout(location = 5) in vec4 aLook;  // wall colour (linear), storeys (+0.01 x storey height dm)
uniform mat4 uViewProj;
uniform float uRoof;
out vec3 vNormal;
out vec3 vWorld;
out vec3 vLocal; // metres: along the width, along the depth, above the base
out vec3 vLocalNormal;
out vec3 vWall;
out float vStoreys, vStoreyM, vWallTop;
out vec2 vSeen;
void main() {
  float c = cos(aSize.z), s = sin(aSize.z);
  float up = uRoof > 0.5 ? aSize.w : aPlace.w - aPlace.z;
  vec3 scale = vec3(aSize.x, aSize.y, max(up, 0.01));
  vec3 p = aPosition * scale;
  vec3 n = normalize(aNormal / scale);
  vec3 world = vec3(aPlace.xy + vec2(c * p.x - s * p.y, s * p.x + c * p.y),
                    (uRoof > 0.5 ? aPlace.w : aPlace.z) + p.z);
  vNormal = vec3(c * n.x - s * n.y, s * n.x + c * n.y, n.z);
  vWorld = world;
  vLocal = p;
  vLocalNormal = aNormal;
  vWall = aLook.rgb;
  vStoreys = floor(aLook.w);
  vStoreyM = fract(aLook.w) * 100.0 / 10.0;
  vWallTop = aPlace.w - aPlace.z;
  vSeen = vec2(sunSeen(world), skySeen(world));
  gl_Position = uViewProj * vec4(world, 1.0);
}
