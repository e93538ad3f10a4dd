// Helpers of the viewer's tests: where a world point appears in the image (the inverse of
// camera.glsl's camera_direction), and a small scene of known geometry.
#pragma once
#include "scene/gpu_scene.h"
#include "shaders/kernels.h"
#include "support/test_scenes.h"

namespace ot::test {

// Image position (pixels, y down) of world point p seen by the scene's camera.
inline vec2 project(const Scene& scene, int width, int height, vec3 p) {
  const gpu::FrameParams f = make_frame_params(scene, build_gpu_scene(scene), width, height, 0, 0);
  const vec3 rel = p - f.cam_position;
  const float depth = glm::dot(rel, f.cam_forward);
  const float x = glm::dot(rel, f.cam_right) / (depth * glm::dot(f.cam_right, f.cam_right));
  const float y = glm::dot(rel, f.cam_up) / (depth * glm::dot(f.cam_up, f.cam_up));
  return vec2((x + 1.0f) * 0.5f * static_cast<float>(width), (1.0f - y) * 0.5f * static_cast<float>(height));
}

// A grey wall at z = -1 behind two spheres (objects 1 and 2), seen head-on from z = 5.
inline Scene spheres_scene() {
  return scene_from_json(R"({
    "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov_y": 40},
    "materials": {"wall": {"albedo": [0.5, 0.5, 0.5]}, "red": {"albedo": [0.8, 0.1, 0.1]},
                  "lamp": {"emission": [4, 4, 4]}},
    "objects": [
      {"type": "quad", "origin": [-3, -2, -1], "edge_u": [6, 0, 0], "edge_v": [0, 4, 0], "material": "wall"},
      {"type": "sphere", "center": [-1, 0, 0], "radius": 0.5, "material": "red"},
      {"type": "sphere", "center": [1.2, 0.3, 0.5], "radius": 0.4, "material": "lamp"}
    ]})");
}

}  // namespace ot::test
