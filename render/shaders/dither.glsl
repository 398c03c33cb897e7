// Fragment shaders of cover only.
// 4 x 4 Bayer threshold in [0, 1): a fade of f keeps that share of the pixels;
// a negative fade keeps exactly the complement, so two cross-fading LODs tile the screen.
bool ditherKeep(float fade) {
  ivec2 p = ivec2(gl_FragCoord.xy) & 3;
  int m[16] = int[](0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5);
  float t = (float(m[p.y * 4 + p.x]) + 0.5) / 16.0;
  return fade >= 0.0 ? t < fade : t >= 1.0 + fade;
}
