# The window: GLFW + OpenGL to show the CPU image, Dear ImGui for the panels. Drives the render
# library's API, as the command line does.
find_package(glfw3 CONFIG REQUIRED)
find_package(OpenGL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET GLOBAL imgui)

add_library(topovol_ui STATIC
  classification.cpp
  edit_history.cpp
  panels.cpp
  persistence_panel.cpp
  plot_axes.cpp
  render_worker.cpp
  script.cpp
  scripted_pointer.cpp
  session.cpp
  transfer_function_panel.cpp
  tree_layout.cpp
  tree_panel.cpp
  viewer_loading.cpp
  window.cpp
)
target_include_directories(topovol_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topovol_ui PUBLIC topovol_render topovol_output PRIVATE glfw OpenGL::GL PkgConfig::IMGUI)
