# octrace_viewer: the interactive viewer (`octrace view`): GLFW window, Dear ImGui panel.
octrace_layer(viewer
  SOURCES orbit_camera.cpp view_state.cpp object_edit.cpp picking.cpp gestures.cpp frame_budget.cpp
          screenshot.cpp display.cpp panel.cpp window.cpp timer_ring.cpp tile_plan.cpp app.cpp app_input.cpp
  PUBLIC octrace_render
  PRIVATE glfw PkgConfig::IMGUI ${CMAKE_DL_LIBS})
