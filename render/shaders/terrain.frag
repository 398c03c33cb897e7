in vec3 vWorld;
in vec3 vNormal;
in vec2 vUv;
uniform sampler2DArray uSplat;  // RGBA weights, one layer per map
uniform sampler2DArray uGround; // one layer per texture (sRGB)
uniform sampler2D uColourMap;   // sRGB
uniform sampler2D uShore;       // signed distance to the shore, metres
uniform int uTextureCount;
uniform float uTileM[32]; // kMaxTextures (src/scene/scene.hpp)
uniform vec3 uMean[32];   // each texture's mean colour, linear
uniform float uDetailTint; // 1: near detail takes the colour map's colour
uniform float uDetailNear;
uniform float uDetailFar;
uniform float uSeaLevel;
uniform vec3 uSkyAmbient;
out vec4 oColour;

void main() {
  float dist = length(vWorld - uCamera);
  vec3 far = texture(uColourMap, vUv).rgb;
  vec3 albedo = far;
  // Derivatives taken here, in uniform control flow: texture lookups inside the
  // branches below use them explicitly (implicit ones are undefined there).
  vec2 p = vWorld.xy;
  vec2 dx = dFdx(p), dy = dFdy(p);
  if (dist < uDetailFar && uTextureCount > 0) {
    vec3 near = vec3(0.0), mean = vec3(0.0);
    float total = 0.0;
    int maps = (uTextureCount + 3) / 4;
    for (int m = 0; m < maps; ++m) {
      vec4 w = texture(uSplat, vec3(vUv, float(m)));
      for (int c = 0; c < 4; ++c) {
        int i = m * 4 + c;
        float wi = c == 0 ? w.x : (c == 1 ? w.y : (c == 2 ? w.z : w.w));
        if (i < uTextureCount && wi > 0.004) {
          float s = 1.0 / uTileM[i];
          near += wi * textureGrad(uGround, vec3(p * s, float(i)), dx * s, dy * s).rgb;
          mean += wi * uMean[i];
          total += wi;
        }
      }
    }
    near /= max(total, 1e-3);
    mean /= max(total, 1e-3);
    // Detail without changing the place's colour: the texture's variation
    // around its own mean, carried by the colour map's colour.
    near = mix(near, near * far / max(mean, vec3(1e-3)), uDetailTint);
    albedo = mix(near, far, smoothstep(uDetailNear, uDetailFar, dist));
  }
  // Wet sand just above the waterline.
  float shore = texture(uShore, vUv).r;
  float wet = (1.0 - smoothstep(0.0, 14.0, shore)) * (1.0 - smoothstep(0.3, 2.5, vWorld.z - uSeaLevel));
  albedo *= mix(1.0, 0.62, wet);
  vec3 n = normalize(vNormal);
  // As src/texturing/light_model.hpp, which the de-lit albedo divides out.
  float sun = max(dot(n, uSunDir), 0.0) * sunSeen(vWorld) * plantShadow(vWorld, n);
  vec3 colour = albedo * (uSunColour * sun + uSkyAmbient * (0.55 + 0.45 * n.z) * skySeen(vWorld));
  oColour = vec4(toneMap(applyHaze(colour, vWorld)), 1.0);
}
