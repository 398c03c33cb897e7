in vec3 vNormal;
in vec3 vWorld;
in vec3 vLocal;
in vec3 vLocalNormal;
in vec3 vWall;
in float vStoreys, vStoreyM, vWallTop;
in vec2 vSeen;
uniform vec3 uSkyAmbient;
uniform float uRoof;    // the hip roof mesh
uniform float uDetail;  // near: windows and roof tiles
uniform vec3 uRoofTop;  // the box's top: a terrace, or (far, no roof mesh) the tiles' colour
uniform vec3 uTiles;
uniform sampler2D uColourMap; // sRGB: the image's colours over the DEM grid
out vec4 oColour;
void main() {
  vec3 n = normalize(vNormal);
  vec3 albedo = vWall;
  if (uRoof > 0.5) {
    albedo = uTiles;
    // Rows of curved tiles: a darker groove every 0.35 m down the slope.
    if (uDetail > 0.5) albedo *= 0.82 + 0.18 * smoothstep(0.0, 0.25, fract(vLocal.z * 4.0));
  } else if (vLocalNormal.z > 0.5) {
    // A flat terrace takes half its colour from the image there (roofs are
    // most of what a satellite sees of a town); tiles keep theirs.
    albedo = uRoofTop == uTiles ? uTiles : mix(uRoofTop, texture(uColourMap, gridUv(vWorld.xy)).rgb, 0.5);
  } else if (vLocalNormal.z < -0.5) {
    albedo = vWall * 0.5;
  } else if (uDetail > 0.5) {
    // Windows: a column every 3.4 m along the wall, one per storey, counted
    // down from the eaves; shutters' frames a little darker than the wall.
    float along = abs(vLocalNormal.x) > 0.5 ? vLocal.y : vLocal.x;
    float fromTop = vWallTop - vLocal.z;
    float f = fract(fromTop / vStoreyM);
    float col = fract(along / 3.4 + 0.5);
    bool inStoreys = fromTop < vStoreys * vStoreyM - 0.2;
    if (inStoreys && col > 0.3 && col < 0.7 && f > 0.3 && f < 0.75) {
      albedo = vec3(0.10, 0.12, 0.15); // glass: the sky in it
    } else if (inStoreys && col > 0.26 && col < 0.74 && f > 0.26 && f < 0.79) {
      albedo = vWall * 0.62;
    }
  }
  float sun = max(dot(n, uSunDir), 0.0);
  float shade = plantShadow(vWorld, n);
  vec3 c = albedo * (uSunColour * sun * vSeen.x * shade +
                     uSkyAmbient * (0.55 + 0.45 * n.z) * vSeen.y);
  oColour = vec4(toneMap(applyHaze(c, vWorld)), 1.0);
}
