// The window: GLFW and OpenGL show the session's latest image (as an ImGui background image)
// under the panels; the loop redraws at most 60 times a second while something moves, and
// sleeps until an event or a new image otherwise.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#define GL_GLEXT_PROTOTYPES
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "render/output/output.h"
#include "render/scene/scene.h"
#include "ui/panels.h"
#include "ui/script.h"
#include "ui/session.h"
#include "ui/viewer.h"

namespace topovol {

namespace {

using Clock = Session::Clock;

std::vector<uint8_t> readWindow(int width, int height) {
  std::vector<uint8_t> pixels(size_t(width) * height * 3), flipped(pixels.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
  const size_t row = size_t(width) * 3;
  for (int y = 0; y < height; ++y) std::copy_n(&pixels[size_t(height - 1 - y) * row], row, &flipped[size_t(y) * row]);
  return flipped;
}

// The GL texture the latest image is shown with.
struct ImageTexture {
  GLuint id = 0;
  int width = 0, height = 0;
  ImageTexture() {
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  }
  ~ImageTexture() { glDeleteTextures(1, &id); }
  void upload(const Frame& frame) {
    const std::vector<uint8_t>& pixels = frame.srgb;
    glBindTexture(GL_TEXTURE_2D, id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (frame.image.width != width || frame.image.height != height) {  // allocate once per size
      width = frame.image.width;
      height = frame.image.height;
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, width, height, 0, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
    } else {
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
    }
  }
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[size_t(p * double(v.size() - 1))];
}

// Responsiveness figures: UI frame times, and per change the time until its first image.
struct Stats {
  std::vector<double> frameSeconds, firstImageSeconds, afterMoveSeconds;
  std::optional<Session::Change> changeOnScreen;  // whose first image the frame drawn shows

  void shown() {  // once the frame is swapped to the screen
    if (!changeOnScreen) return;
    const double seconds = std::chrono::duration<double>(Clock::now() - changeOnScreen->at).count();
    (changeOnScreen->cameraMove ? afterMoveSeconds : firstImageSeconds).push_back(seconds);
    changeOnScreen.reset();
  }

  void print() const {
    const double medianFrame = percentile(frameSeconds, 0.5), slowFrame = percentile(frameSeconds, 0.95);
    std::printf("stats     %zu frames: median %.1f fps, 95th-percentile frame %.1f ms (%.1f fps)\n",
                frameSeconds.size(), medianFrame > 0 ? 1 / medianFrame : 0, 1e3 * slowFrame,
                slowFrame > 0 ? 1 / slowFrame : 0);
    auto latency = [](const char* what, const std::vector<double>& s) {
      std::printf("stats     first image on screen after %s: median %.1f ms, max %.1f ms over %zu\n", what,
                  1e3 * percentile(s, 0.5), 1e3 * percentile(s, 1.0), s.size());
    };
    latency("a camera move", afterMoveSeconds);
    latency("another change", firstImageSeconds);
  }
};

// Ctrl-Z undoes, Ctrl-Shift-Z redoes (unless a text field has the keys); left drag orbits, a left
// click picks the segment under it (ctrl: adds it), the wheel zooms, unless ImGui's panels take
// the mouse.
void input(Session& s, const ImGuiIO& io) {
  if (!io.WantTextInput && io.KeyCtrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Z), false))
    io.KeyShift ? s.redo() : s.undo();
  // A panel's edits while the button is held (a drag) are one undo step.
  s.gesture = ImGui::IsMouseDown(ImGuiMouseButton_Left);
  if (io.WantCaptureMouse || !s.loaded() || !s.scene.camera) return;
  // A release within ImGui's drag threshold of the press is a click.
  const float threshold = io.MouseDragThreshold;
  if (ImGui::IsMouseReleased(ImGuiMouseButton_Left) && io.MouseDragMaxDistanceSqr[0] < threshold * threshold)
    s.pickAt(io.MousePos.x * io.DisplayFramebufferScale.x, io.MousePos.y * io.DisplayFramebufferScale.y, io.KeyCtrl);
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
    orbit(*s.scene.camera, -0.3 * io.MouseDelta.x, 0.3 * io.MouseDelta.y);
    s.moved();
  }
  if (io.MouseWheel != 0) {
    zoom(*s.scene.camera, std::pow(0.9, io.MouseWheel));
    s.moved();
  }
}

struct Glfw {
  Glfw() {
    if (!glfwInit()) throw InputError("no display: cannot open a window (run under X, or xvfb-run)");
  }
  ~Glfw() { glfwTerminate(); }
};

struct ImGuiSetup {
  explicit ImGuiSetup(GLFWwindow* window) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // the same layout every run (scripts compare screenshots)
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
  }
  ~ImGuiSetup() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
};

GLFWwindow* openWindow(int width, int height) {
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GL_TRUE);
  GLFWwindow* window = glfwCreateWindow(width, height, "TopoVol", nullptr, nullptr);
  if (!window) throw InputError("cannot open an OpenGL 3.3 window");
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  return window;
}

// One frame: take finished work, feed input, run script steps, draw. Returns whether there was input.
bool frame(GLFWwindow* window, Session& s, Panels& panels, ScriptRunner& script, ImageTexture& texture, Stats& stats) {
  s.poll();
  std::optional<Session::Change> firstImageOf;
  if (s.takeFrame(&firstImageOf)) {
    texture.upload(s.frame());
    if (firstImageOf) stats.changeOnScreen = firstImageOf;
  }
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  panels.pointer.feed(ImGui::GetIO());
  ImGui::NewFrame();
  const ImGuiIO& io = ImGui::GetIO();
  input(s, io);
  const bool input = io.MouseDelta.x != 0 || io.MouseDelta.y != 0 || io.MouseWheel != 0 || io.WantTextInput ||
                     ImGui::IsAnyMouseDown() || !io.InputQueueCharacters.empty();
  std::string screenshot;
  try {
    screenshot = script.run(s, &panels);
  } catch (const std::exception& e) {
    std::cerr << "topovol: error: " << shortMessage(e.what()) << "\n";
    s.failed = true;
    glfwSetWindowShouldClose(window, GLFW_TRUE);
  }
  const auto [width, height] = s.imageSize;
  if (texture.width > 0)
    ImGui::GetBackgroundDrawList()->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(texture.id)),
                                             ImVec2(0, 0), ImVec2(float(width), float(height)));
  panels.draw(s);
  ImGui::Render();
  glViewport(0, 0, width, height);
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  if (!screenshot.empty()) writeSrgbBytes(width, height, readWindow(width, height), screenshot);
  glfwSwapBuffers(window);
  stats.shown();
  return input;
}

}  // namespace

int runViewer(const ViewerOptions& o) {
  ScriptRunner script = o.scriptPath.empty() ? ScriptRunner() : ScriptRunner(o.scriptPath);
  Glfw glfw;
  GLFWwindow* window = openWindow(o.width, o.height);
  int status = 0;
  {
    ImGuiSetup imgui(window);
    ImageTexture texture;
    Stats stats;
    Panels panels;
    Session session(dataSearchPath(o.dataDir), [] { glfwPostEmptyEvent(); });
    glfwGetFramebufferSize(window, &session.imageSize[0], &session.imageSize[1]);
    if (!o.path.empty()) session.open(o.path, o.volumeFile);  // in the background: the window is up at once

    auto last = Clock::now();
    int liveFrames = 0;  // frames still to draw at full rate after the last input
    while (!glfwWindowShouldClose(window) && !script.quit() && interruptSignal() == 0) {
      // While something moves (input, background work, a script) at most 60 frames a second, the
      // rest of the CPU rendering: wait what is left of 1/60 s. Idle, wait for an event: a new
      // image from the render thread posts one, so the CPU goes to the passes, not to redrawing.
      const bool live = liveFrames > 0 || session.busy() || script.running();
      const double drawn = std::chrono::duration<double>(Clock::now() - last).count();
      glfwWaitEventsTimeout(live ? std::max(1e-3, 1.0 / 60 - drawn) : 0.5);
      const auto now = Clock::now();
      if (live) stats.frameSeconds.push_back(std::chrono::duration<double>(now - last).count());
      last = now;
      const bool input = frame(window, session, panels, script, texture, stats);
      liveFrames = input ? 10 : std::max(0, liveFrames - 1);  // a few more for ImGui to settle
    }
    session.close();
    if (o.stats) stats.print();
    status = script.scripted() && session.failed ? 2 : 0;
  }
  glfwDestroyWindow(window);
  return interruptSignal() != 0 ? 128 + interruptSignal() : status;
}

}  // namespace topovol
