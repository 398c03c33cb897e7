// Lit as the town's buildings are (building.frag): windows by storey on the
// walls near, tile rows on pitched roofs, terraces half the image's colour,
// pools' water with the sun's glint.
in vec3 vNormal;
in vec3 vWorld;
in vec4 vColour;
in vec4 vWall;
in vec2 vSeen;
uniform vec3 uSkyAmbient;
uniform float uDetail;
uniform sampler2D uColourMap; // sRGB: the image's colours over the DEM grid
out vec4 oColour;
void main() {
  vec3 n = normalize(vNormal);
  vec3 albedo = vColour.rgb;
  float kind = vColour.a;
  float glint = 0.0;
  if (kind > 2.5) {
    // A pool: its tiles' blue, and the sun's glint off the water.
    vec3 view = normalize(uCamera - vWorld);
    glint = pow(max(dot(reflect(-uSunDir, n), view), 0.0), 80.0) * 0.6;
  } else if (kind > 1.5) {
    albedo = mix(albedo, texture(uColourMap, gridUv(vWorld.xy)).rgb, 0.5);
  } else if (kind > 0.5) {
    if (uDetail > 0.5) albedo *= 0.82 + 0.18 * smoothstep(0.0, 0.25, fract(vWorld.z * 4.0));
  } else if (uDetail > 0.5) {
    // A window every 3.4 m along the wall, one per storey down from the eaves,
    // none in the gable over them nor in the last metre over the foot.
    float fromTop = vWall.y, storeyM = vWall.w;
    float f = fract(fromTop / storeyM);
    float col = fract(vWall.x / 3.4 + 0.5);
    bool inStoreys = fromTop > 0.0 && vWall.z > 1.0;
    if (inStoreys && col > 0.3 && col < 0.7 && f > 0.3 && f < 0.75) {
      albedo = vec3(0.10, 0.12, 0.15);
    } else if (inStoreys && col > 0.26 && col < 0.74 && f > 0.26 && f < 0.79) {
      albedo = vColour.rgb * 0.62;
    }
  }
  float sun = max(dot(n, uSunDir), 0.0);
  float shade = plantShadow(vWorld, n);
  vec3 c = albedo * (uSunColour * sun * vSeen.x * shade +
                     uSkyAmbient * (0.55 + 0.45 * n.z) * vSeen.y) +
           uSunColour * glint * vSeen.x * shade;
  oColour = vec4(toneMap(applyHaze(c, vWorld)), 1.0);
}
