// What the user can change in the viewer, and what each change costs: ViewState holds
// every setting that affects the picture or its display; compare() says, between the
// state the renderer shows and the state the user now wants, which parts changed, and
// so whether the accumulated samples are still valid. Tone mapping, exposure, the
// selection, the samples-per-pixel view and the target sample count only change how (or
// how long) the same samples are shown; everything else starts the accumulation afresh.
#pragma once
#include <cstdint>
#include <vector>

#include "accel/accel.h"
#include "image/image.h"
#include "scene/scene.h"
#include "shaders/layout.h"

namespace ot::viewer {

struct ViewState {
  Camera camera;
  vec3 background{0.0f};
  float env_intensity = 1.0f;  // the environment light's (scenes with one)
  float env_rotate_deg = 0.0f;
  std::vector<Material> materials;
  std::vector<Transform> transforms;  // one per object
  AccelKind accel = AccelKind::Octree;
  int max_depth = 8;
  int target_spp = 1000;  // refinement stops here
  ToneMap tonemap = ToneMap::Clamp;
  float exposure = 0.0f;  // EV stops
  std::uint32_t selected = OT_NO_OBJECT;
  bool spp_view = false;         // show each pixel's sample count instead of its colour
  float noise_threshold = 0.0f;  // adaptive sampling (render/adaptive.h); 0: off
};

// The state a freshly loaded scene shows.
ViewState initial_state(const Scene& scene, AccelKind accel);

struct StateChange {
  bool camera = false;             // camera or background: Renderer::camera_changed
  bool materials = false;          // Renderer::materials_changed
  bool environment = false;        // intensity or rotation: Renderer::set_environment
  bool accel = false;              // Renderer::set_accel
  bool max_depth = false;          // Renderer::set_max_depth
  bool adaptive = false;           // the noise threshold: Renderer::set_adaptive
  std::vector<std::size_t> moved;  // objects with a new transform: Scene::set_transform + Renderer::object_moved
  bool display = false;            // tone mapping, exposure, selection or the spp view: only the display pass changes
  bool target_spp = false;         // refine further, or stop sooner: the samples stay valid

  // Whether the samples so far no longer show the wanted state.
  bool resets() const { return camera || materials || environment || accel || max_depth || adaptive || !moved.empty(); }
  bool any() const { return resets() || display || target_spp; }
};

StateChange compare(const ViewState& shown, const ViewState& wanted);

bool same_camera(const Camera& a, const Camera& b);
bool same_material(const Material& a, const Material& b);  // PBR factors included (textures are fixed)
bool same_transform(const Transform& a, const Transform& b);

}  // namespace ot::viewer
