// Cover shaders: ground height from the terrain's height texture, dithered fades.
uniform sampler2D uHeight; // terrain height over uRect (texture v runs north)
uniform vec4 uRect;        // xMin, yMax, width, height

float groundAt(vec2 p) {
  vec2 uv = vec2((p.x - uRect.x) / uRect.z, (p.y - (uRect.y - uRect.w)) / uRect.w);
  return texture(uHeight, uv).r;
}


uniform vec2 uWind; // clock (s), strength (0: still)
// A plant vertex's sway in the wind, in world metres: the crown bends more the
// higher it is, leaves flutter; the phase varies over the ground so a thicket
// does not move as one. `local` is the model's position, `modelHeight` its top.
vec3 windSway(vec3 local, vec2 at, float modelHeight, float material) {
  if (uWind.y <= 0.0) return vec3(0.0);
  float h = clamp(local.z / max(modelHeight, 0.01), 0.0, 1.5);
  float phase = dot(at, vec2(0.071, 0.053));
  float t = uWind.x;
  float bend = (0.6 * sin(1.1 * t + phase) + 0.3 * sin(2.3 * t + 1.7 * phase) + 0.3) * h * h;
  vec3 sway = vec3(0.8, 0.6, 0.0) * (0.015 * modelHeight * bend);
  if (material > 1.5)
    sway += (0.005 * modelHeight) * vec3(sin(6.0 * t + dot(local, vec3(3.1, 2.3, 1.7)) + phase),
                                         cos(5.3 * t + dot(local, vec3(1.9, 2.9, 2.1))),
                                         0.5 * sin(7.1 * t + 4.0 * local.x));
  return sway * uWind.y;
}
