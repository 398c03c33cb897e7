// Fragment shaders of leaf cards.
// A leaf card's alpha, raised with the mip level: averaging thins a cut-out's
// coverage in the coarser mips, and crowns seen far would fade to twigs.
float leafCoverage(float alpha, sampler2DArray t, vec2 uv) {
  return alpha * (1.0 + 0.35 * max(textureQueryLod(t, uv).x, 0.0));
}
