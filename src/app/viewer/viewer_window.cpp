#include "app/viewer/viewer_window.hpp"

#include <epoxy/gl.h>
// epoxy first: GLFW must not pull in its own GL header.
#define GLFW_INCLUDE_NONE
#include "app/viewer/viewer_app.hpp"
#include "geo/error.hpp"
#include "io/image_file.hpp"

#include <GLFW/glfw3.h>
#include <algorithm>
#include <cstdio>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <map>
#include <stdexcept>
#include <vector>

namespace macchia::app {

using namespace bundle;
using namespace render;

namespace {

class GlfwClock : public Clock {
public:
  double seconds() override { return glfwGetTime(); }
};

class GlfwInput : public InputSource {
public:
  explicit GlfwInput(GLFWwindow* w)
      : w_(w) {}
  InputState poll() override {
    InputState s;
    auto key = [&](int k) { return glfwGetKey(w_, k) == GLFW_PRESS; };
    const bool ui = ImGui::GetIO().WantCaptureKeyboard;
    if (!ui) {
      s.forward = key(GLFW_KEY_W) || key(GLFW_KEY_UP);
      s.back = key(GLFW_KEY_S) || key(GLFW_KEY_DOWN);
      s.left = key(GLFW_KEY_A) || key(GLFW_KEY_LEFT);
      s.right = key(GLFW_KEY_D) || key(GLFW_KEY_RIGHT);
      s.up = key(GLFW_KEY_E) || key(GLFW_KEY_PAGE_UP);
      s.down = key(GLFW_KEY_Q) || key(GLFW_KEY_PAGE_DOWN);
      s.fast = key(GLFW_KEY_LEFT_SHIFT) || key(GLFW_KEY_RIGHT_SHIFT);
      s.toggleWalk = edge(GLFW_KEY_TAB);
      s.screenshot = edge(GLFW_KEY_F12) || edge(GLFW_KEY_P);
      s.quit = key(GLFW_KEY_ESCAPE);
    }
    double x = 0, y = 0;
    glfwGetCursorPos(w_, &x, &y);
    const bool drag = glfwGetMouseButton(w_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS &&
                      !ImGui::GetIO().WantCaptureMouse;
    if (drag && haveLast_) {
      s.turnDeg = (x - lastX_) * 0.15;
      s.lookDeg = -(y - lastY_) * 0.15;
    }
    lastX_ = x, lastY_ = y, haveLast_ = true;
    s.quit = s.quit || glfwWindowShouldClose(w_);
    return s;
  }

private:
  bool edge(int k) {
    const bool down = glfwGetKey(w_, k) == GLFW_PRESS;
    const bool fired = down && !was_[k];
    was_[k] = down;
    return fired;
  }
  GLFWwindow* w_;
  std::map<int, bool> was_;
  double lastX_ = 0, lastY_ = 0;
  bool haveLast_ = false;
};

void panel(ViewerApp& app, std::string& saveAs) {
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(430, 560), ImGuiCond_FirstUseEver);
  ImGui::Begin("Macchia");
  ImGui::TextWrapped("%s", app.status().c_str());
  const FrameStats& st = app.stats();
  ImGui::Text("frame %.1f ms  terrain %zu tris in %d/%d tiles", app.frameMs(), st.triangles,
              st.tilesDrawn, st.tilesTotal);
  std::size_t plants = 0;
  for (auto n : st.instancesPerLod)
    plants += n;
  ImGui::Text("grass %zu billboards in %d regions  plants %zu", st.billboards, st.grassRegions,
              plants);
  {
    // The sun by the hour of the scene's day (local mean solar time), whole minutes.
    const SceneBundle& b = app.bundle();
    const std::int64_t day = app.moment()    ? app.moment()->unixSeconds / 86400
                             : b.lightMoment ? b.lightMoment->unixSeconds / 86400
                                             : 18434; // 2020-06-21: midsummer
    const double lonHours = b.centreLonLat().lon / 15.0;
    const std::int64_t now = app.moment()    ? app.moment()->unixSeconds
                             : b.lightMoment ? b.lightMoment->unixSeconds
                                             : day * 86400 + std::int64_t((12 - lonHours) * 3600);
    float hour = float(std::fmod(double(now - day * 86400) / 3600.0 + lonHours + 24.0, 24.0));
    if (ImGui::SliderFloat("sun: solar hour", &hour, 4.0f, 21.0f, "%.2f"))
      app.setMoment({day * 86400 + std::int64_t(std::llround((hour - lonHours) * 60.0)) * 60});
    const Lighting& l = app.lighting();
    ImGui::Text("sun azimuth %.1f°, elevation %.1f°", l.sunAzimuthDeg, l.sunElevationDeg);
  }
  bool walk = app.camera().walking();
  if (ImGui::Checkbox("walk (Tab)", &walk)) app.camera().setWalking(walk);
  ImGui::TextDisabled("WASD/arrows move, Q/E down/up, Shift fast, right-drag look, F12 screenshot");
  editor::SceneEditor* ed = app.editor();
  if (!ed) {
    ImGui::TextDisabled("(a bundle: open the scene file to edit parameters)");
    ImGui::End();
    return;
  }
  ImGui::Separator();
  if (app.rebuilding())
    ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "rebuilding in the background...");
  else {
    std::string ran, reused;
    for (const auto& s : app.lastStages())
      (s.reused ? reused : ran) += s.name + " ";
    ImGui::TextWrapped("last build ran: %s| reused: %s", ran.c_str(), reused.c_str());
  }
  if (!app.lastError().empty())
    ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", app.lastError().c_str());
  std::string group;
  bool open = false;
  for (const auto& p : ed->params()) {
    if (p.group != group) {
      group = p.group;
      open = ImGui::CollapsingHeader(group.c_str());
    }
    if (!open) continue;
    float v = float(p.value);
    ImGui::PushID(p.label.c_str());
    ImGui::SliderFloat(p.label.c_str(), &v, float(p.lo), float(p.hi));
    // Rebuild when the user lets go of a slider, not on every pixel of a drag.
    if (ImGui::IsItemDeactivatedAfterEdit()) {
      try {
        ed->set(p.path, double(v));
        app.rebuild();
      } catch (const std::exception& e) {
        std::fprintf(stderr, "macchia view: %s\n", e.what());
      }
    }
    ImGui::PopID();
  }
  ImGui::Separator();
  if (ImGui::Button("Save scene")) {
    ed->save(saveAs);
    std::printf("saved the edited scene to %s\n", saveAs.c_str());
  }
  ImGui::SameLine();
  ImGui::TextUnformatted(saveAs.c_str());
  ImGui::End();
}

} // namespace

int runViewerWindow(const std::string& input, int width, int height, int maxFrames,
                    const std::string& capture, const std::optional<CameraRequest>& start) {
  if (!glfwInit())
    throw InputError("view: GLFW cannot start (is there a display? set DISPLAY or use xvfb-run)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, 4);
  GLFWwindow* w = glfwCreateWindow(width, height, "Macchia", nullptr, nullptr);
  if (!w) {
    glfwTerminate();
    throw InputError("view: cannot open an OpenGL 4.5 core window");
  }
  glfwMakeContextCurrent(w);
  glfwSwapInterval(1);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr; // no imgui.ini beside the user's files
  ImGui_ImplGlfw_InitForOpenGL(w, true);
  ImGui_ImplOpenGL3_Init("#version 410");
  int rc = 0;
  {
    GlfwInput in(w);
    GlfwClock clock;
    ViewerApp app(input, in, clock, start);
    std::string saveAs = std::filesystem::is_directory(input) ? "" : input + ".edited.toml";
    for (int n = 0; maxFrames <= 0 || n < maxFrames; ++n) {
      glfwPollEvents();
      int fw = 0, fh = 0;
      glfwGetFramebufferSize(w, &fw, &fh);
      if (fw < 8 || fh < 8) continue;
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      if (!app.frame(fw, fh)) break;
      panel(app, saveAs);
      ImGui::Render();
      glDisable(GL_FRAMEBUFFER_SRGB);
      glClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
      glViewport(0, 0, fw, fh);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      if (!capture.empty() && maxFrames > 0 && n == maxFrames - 1) {
        std::vector<std::uint8_t> px(std::size_t(fw) * fh * 3), flipped(px.size());
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadBuffer(GL_BACK);
        glReadPixels(0, 0, fw, fh, GL_RGB, GL_UNSIGNED_BYTE, px.data());
        for (int y = 0; y < fh; ++y)
          std::copy_n(px.data() + std::size_t(fh - 1 - y) * fw * 3, std::size_t(fw) * 3,
                      flipped.data() + std::size_t(y) * fw * 3);
        io::writeImage(capture, fw, fh, 3, flipped.data());
      }
      glfwSwapBuffers(w);
    }
    std::printf("view: %s\n", app.status().c_str());
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(w);
  glfwTerminate();
  return rc;
}

} // namespace macchia::app
