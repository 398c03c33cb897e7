// A footprint building (OSM's): its own triangles, in the local frame.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec4 aColour; // linear rgb, face kind (0 wall, 1 roof, 2 terrace)
layout(location = 3) in vec4 aWall;   // metres along the ring, below the eaves, above the walls' foot; storey m
uniform mat4 uViewProj;
out vec3 vNormal;
out vec3 vWorld;
out vec4 vColour;
out vec4 vWall;
out vec2 vSeen;
void main() {
  vNormal = aNormal;
  vWorld = aPosition;
  vColour = aColour;
  vWall = aWall;
  vSeen = vec2(sunSeen(aPosition), skySeen(aPosition));
  gl_Position = uViewProj * vec4(aPosition, 1.0);
}
