// Cover shaders: ground height from the terrain's height texture, dithered fades.
uniform sampler2D uHeight; // terrain height over uRect (texture v runs north)
uniform vec4 uRect;        // xMin, yMax, width, height

float groundAt(vec2 p) {
  vec2 uv = vec2((p.x - uRect.x) / uRect.z, (p.y - (uRect.y - uRect.w)) / uRect.w);
  return texture(uHeight, uv).r;
}

