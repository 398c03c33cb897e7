// A road (OSM's): its own ribbon, kerbs and bridge decks, in the local frame.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec4 aRoad; // metres along, metres across (left +), half width, surface
uniform mat4 uViewProj;
out vec3 vNormal;
out vec3 vWorld;
out vec4 vRoad;
out vec2 vSeen;
void main() {
  vNormal = aNormal;
  vWorld = aPosition;
  vRoad = aRoad;
  vSeen = vec2(sunSeen(aPosition), skySeen(aPosition));
  gl_Position = uViewProj * vec4(aPosition, 1.0);
}
