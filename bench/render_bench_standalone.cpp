// render-bench: frame times of Macchia's kind of scene with nothing but
// GL/EGL/libepoxy — a generated heightfield and grass billboards (one point per
// billboard, expanded on the GPU by a geometry shader or by instancing) — so
// the same figure can be taken on any machine with a GPU.
//   render-bench [--size 1280x720] [--grid 512] [--billboards 1000000] [--frames 5]
#include "render/gl_context.hpp"
#include "render/gl_util.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <epoxy/gl.h>
#include <string>
#include <vector>

using namespace macchia::render;

namespace {

const char* kTerrainVs = R"(#version 410 core
layout(location = 0) in vec3 aPos;
uniform mat4 uVp;
out float vH;
void main() { vH = aPos.z; gl_Position = uVp * vec4(aPos, 1.0); })";
const char* kTerrainFs = R"(#version 410 core
in float vH;
out vec4 o;
void main() { o = vec4(mix(vec3(0.55, 0.45, 0.3), vec3(0.3, 0.4, 0.2), clamp(vH / 80.0, 0.0, 1.0)), 1.0); })";

// Geometry-shader billboards: one point in, one camera-facing (axial) quad out.
const char* kGsVs = R"(#version 410 core
layout(location = 0) in vec4 aPoint; // x, y, z, size
out vec4 vPoint;
void main() { vPoint = aPoint; })";
const char* kGsGs = R"(#version 410 core
layout(points) in;
layout(triangle_strip, max_vertices = 4) out;
in vec4 vPoint[];
uniform mat4 uVp;
uniform vec3 uCam;
out vec2 gUv;
void main() {
  vec3 p = vPoint[0].xyz;
  vec2 side = normalize(vec2(-(uCam.y - p.y), uCam.x - p.x)) * vPoint[0].w * 0.5;
  float h = vPoint[0].w;
  vec3 c[4] = vec3[](p - vec3(side, 0), p + vec3(side, 0), p - vec3(side, 0) + vec3(0, 0, h), p + vec3(side, 0) + vec3(0, 0, h));
  vec2 uv[4] = vec2[](vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(1, 1));
  for (int i = 0; i < 4; ++i) { gUv = uv[i]; gl_Position = uVp * vec4(c[i], 1.0); EmitVertex(); }
  EndPrimitive();
})";
const char* kBillboardFs = R"(#version 410 core
in vec2 gUv;
out vec4 o;
void main() {
  float blade = abs(fract(gUv.x * 6.0) - 0.5) * 2.0;
  if (blade > 1.0 - gUv.y * 0.8) discard;
  o = vec4(mix(vec3(0.35, 0.42, 0.15), vec3(0.75, 0.70, 0.35), gUv.y), 1.0);
})";
// Instanced billboards: a unit quad, one instance per point.
const char* kInstVs = R"(#version 410 core
layout(location = 0) in vec2 aCorner;
layout(location = 1) in vec4 aPoint;
uniform mat4 uVp;
uniform vec3 uCam;
out vec2 gUv;
void main() {
  vec3 p = aPoint.xyz;
  vec2 side = normalize(vec2(-(uCam.y - p.y), uCam.x - p.x)) * aPoint.w * 0.5;
  vec3 c = p + vec3(side * (aCorner.x * 2.0 - 1.0), aCorner.y * aPoint.w);
  gUv = aCorner;
  gl_Position = uVp * vec4(c, 1.0);
})";

float heightAt(float x, float y) {
  return 40.0f + 30.0f * std::sin(x * 0.004f) * std::cos(y * 0.005f) +
         8.0f * std::sin(x * 0.03f + y * 0.02f);
}

void lookAt(float* m, const float* eye, const float* at, float fovY, float aspect) {
  float f[3] = {at[0] - eye[0], at[1] - eye[1], at[2] - eye[2]};
  float l = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  for (float& v : f)
    v /= l;
  const float up[3] = {0, 0, 1};
  float s[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2],
                f[0] * up[1] - f[1] * up[0]};
  l = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  for (float& v : s)
    v /= l;
  const float u[3] = {s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2],
                      s[0] * f[1] - s[1] * f[0]};
  const float t = 1.0f / std::tan(fovY / 2), n = 0.5f;
  // Reversed-Z infinite projection times the view matrix, column-major.
  const float view[16] = {s[0],
                          u[0],
                          -f[0],
                          0,
                          s[1],
                          u[1],
                          -f[1],
                          0,
                          s[2],
                          u[2],
                          -f[2],
                          0,
                          -(s[0] * eye[0] + s[1] * eye[1] + s[2] * eye[2]),
                          -(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2]),
                          (f[0] * eye[0] + f[1] * eye[1] + f[2] * eye[2]),
                          1};
  const float proj[16] = {t / aspect, 0, 0, 0, 0, t, 0, 0, 0, 0, 0, -1, 0, 0, n, 0};
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      float v = 0;
      for (int k = 0; k < 4; ++k)
        v += proj[k * 4 + r] * view[c * 4 + k];
      m[c * 4 + r] = v;
    }
}

} // namespace

int main(int argc, char** argv) {
  int w = 1280, h = 720, grid = 512, frames = 5;
  long billboards = 1000000, trees = 100000;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--size")
      std::sscanf(argv[i + 1], "%dx%d", &w, &h);
    else if (k == "--grid")
      grid = std::atoi(argv[i + 1]);
    else if (k == "--billboards")
      billboards = std::atol(argv[i + 1]);
    else if (k == "--frames")
      frames = std::atoi(argv[i + 1]);
  }
  OffscreenContext ctx;
  std::printf("{\"renderer\": \"%s\", \"size\": [%d, %d]", ctx.renderer().c_str(), w, h);
  RenderTarget target(w, h, 4);
  target.bind();
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);

  // Terrain: grid x grid vertices over 4 x 4 km.
  const float extent = 4000.0f, step = extent / float(grid - 1);
  std::vector<float> v;
  for (int y = 0; y < grid; ++y)
    for (int x = 0; x < grid; ++x)
      v.insert(v.end(), {x * step, y * step, heightAt(x * step, y * step)});
  std::vector<unsigned> idx;
  for (int y = 0; y + 1 < grid; ++y)
    for (int x = 0; x + 1 < grid; ++x) {
      const unsigned a = unsigned(y * grid + x), b = a + 1, c = a + unsigned(grid), d = c + 1;
      idx.insert(idx.end(), {a, b, d, a, d, c});
    }
  GlObject tvao = makeVertexArray(), tvbo = makeBuffer(), tibo = makeBuffer();
  glBindVertexArray(tvao.id());
  glBindBuffer(GL_ARRAY_BUFFER, tvbo.id());
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * 4), v.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, tibo.id());
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(idx.size() * 4), idx.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 12, nullptr);

  // Billboards: a jittered grid around the camera's view.
  std::vector<float> pts;
  const long side = long(std::sqrt(double(billboards)));
  const float cell = 600.0f / float(side);
  unsigned seed = 12345;
  auto rnd = [&] {
    seed = seed * 1664525u + 1013904223u;
    return float(seed >> 8) / 16777216.0f;
  };
  for (long j = 0; j < side; ++j)
    for (long i = 0; i < side; ++i) {
      const float x = 1700.0f + (float(i) + rnd()) * cell, y = 1700.0f + (float(j) + rnd()) * cell;
      pts.insert(pts.end(), {x, y, heightAt(x, y), 0.4f + 0.4f * rnd()});
    }
  const long count = long(pts.size() / 4);
  GlObject bvao = makeVertexArray(), bvbo = makeBuffer(), ivao = makeVertexArray(),
           quad = makeBuffer();
  glBindVertexArray(bvao.id());
  glBindBuffer(GL_ARRAY_BUFFER, bvbo.id());
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(pts.size() * 4), pts.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 16, nullptr);
  const float corners[8] = {0, 0, 1, 0, 0, 1, 1, 1};
  glBindVertexArray(ivao.id());
  glBindBuffer(GL_ARRAY_BUFFER, quad.id());
  glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 8, nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, bvbo.id());
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 16, nullptr);
  glVertexAttribDivisor(1, 1);
  glBindVertexArray(0);

  // Trees: one low-poly crown on a trunk (an octahedron-ish crown, 5-sided trunk), instanced.
  std::vector<float> tv;
  std::vector<unsigned> ti;
  const int sides = 5;
  for (int i = 0; i < sides; ++i) {
    const float a = 6.2832f * float(i) / sides;
    tv.insert(tv.end(), {0.15f * std::cos(a), 0.15f * std::sin(a), 0.0f, 0.1f * std::cos(a),
                         0.1f * std::sin(a), 2.5f});
  }
  for (int i = 0; i < sides; ++i) {
    const unsigned a = unsigned(2 * i), b = unsigned(2 * ((i + 1) % sides));
    ti.insert(ti.end(), {a, b, b + 1, a, b + 1, a + 1});
  }
  const unsigned crown = unsigned(tv.size() / 3);
  for (int i = 0; i < 8; ++i) {
    const float a = 6.2832f * float(i) / 8;
    tv.insert(tv.end(), {2.0f * std::cos(a), 2.0f * std::sin(a), 4.0f});
  }
  tv.insert(tv.end(), {0, 0, 6.5f, 0, 0, 2.2f});
  for (unsigned i = 0; i < 8; ++i)
    ti.insert(ti.end(), {crown + i, crown + (i + 1) % 8, crown + 8, crown + (i + 1) % 8, crown + i,
                         crown + 9});
  std::vector<float> tpos;
  for (long i = 0; i < trees; ++i) {
    const float x = 1500.0f + rnd() * 1000.0f, y = 1600.0f + rnd() * 1400.0f;
    tpos.insert(tpos.end(), {x, y, heightAt(x, y), 0.6f + 0.8f * rnd()});
  }
  GlObject treeVao = makeVertexArray(), treeVbo = makeBuffer(), treeIbo = makeBuffer(),
           treeInst = makeBuffer();
  glBindVertexArray(treeVao.id());
  glBindBuffer(GL_ARRAY_BUFFER, treeVbo.id());
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(tv.size() * 4), tv.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 12, nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, treeIbo.id());
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(ti.size() * 4), ti.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, treeInst.id());
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(tpos.size() * 4), tpos.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 16, nullptr);
  glVertexAttribDivisor(1, 1);
  glBindVertexArray(0);
  const char* kTreeVs = R"(#version 410 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec4 aInst;
uniform mat4 uVp;
out float vH;
void main() { vH = aPos.z; gl_Position = uVp * vec4(aInst.xyz + aPos * aInst.w, 1.0); })";
  const char* kTreeFs = R"(#version 410 core
in float vH;
out vec4 o;
void main() { o = vec4(vH < 2.4 ? vec3(0.35, 0.27, 0.2) : vec3(0.2, 0.32, 0.16), 1.0); })";
  GlObject treeProg = makeProgram("bench trees", kTreeVs, kTreeFs);

  GlObject terrain = makeProgram("bench terrain", kTerrainVs, kTerrainFs);
  GlObject gs = makeProgram("bench gs billboards", kGsVs, kBillboardFs, kGsGs);
  GlObject inst = makeProgram("bench instanced billboards", kInstVs, kBillboardFs);
  const float eye[3] = {1950.0f, 1700.0f, heightAt(1950, 1700) + 1.7f},
              at[3] = {2000.0f, 2300.0f, heightAt(2000, 2300)};
  float vp[16];
  lookAt(vp, eye, at, 50.0f * 3.14159f / 180.0f, float(w) / float(h));

  auto frame = [&](int mode) { // 0 terrain only, 1 + GS billboards, 2 + instanced billboards, 3 +
                               // instanced trees
    glClearDepth(0.0);
    glClearColor(0.6f, 0.7f, 0.85f, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_GREATER);
    glUseProgram(terrain.id());
    glUniformMatrix4fv(uniform(terrain.id(), "uVp"), 1, GL_FALSE, vp);
    glBindVertexArray(tvao.id());
    glDrawElements(GL_TRIANGLES, GLsizei(idx.size()), GL_UNSIGNED_INT, nullptr);
    if (mode == 1) {
      glUseProgram(gs.id());
      glUniformMatrix4fv(uniform(gs.id(), "uVp"), 1, GL_FALSE, vp);
      glUniform3fv(uniform(gs.id(), "uCam"), 1, eye);
      glBindVertexArray(bvao.id());
      glDrawArrays(GL_POINTS, 0, GLsizei(count));
    } else if (mode == 2) {
      glUseProgram(inst.id());
      glUniformMatrix4fv(uniform(inst.id(), "uVp"), 1, GL_FALSE, vp);
      glUniform3fv(uniform(inst.id(), "uCam"), 1, eye);
      glBindVertexArray(ivao.id());
      glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(count));
    } else if (mode == 3) {
      glUseProgram(treeProg.id());
      glUniformMatrix4fv(uniform(treeProg.id(), "uVp"), 1, GL_FALSE, vp);
      glBindVertexArray(treeVao.id());
      glDrawElementsInstanced(GL_TRIANGLES, GLsizei(ti.size()), GL_UNSIGNED_INT, nullptr,
                              GLsizei(trees));
    }
    glFinish();
  };
  const char* names[4] = {"terrain_only", "geometry_shader", "instancing", "instanced_trees"};
  std::printf(", \"terrain_triangles\": %zu, \"billboards\": %ld, \"trees\": %ld", idx.size() / 3,
              count, trees);
  for (int mode = 0; mode < 4; ++mode) {
    frame(mode); // warm-up: shader compilation
    const auto t0 = std::chrono::steady_clock::now();
    for (int f = 0; f < frames; ++f)
      frame(mode);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
        frames;
    std::printf(", \"%s_ms\": %.2f", names[mode], ms);
  }
  std::printf("}\n");
  return 0;
}
