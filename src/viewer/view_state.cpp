#include "viewer/view_state.h"

namespace ot::viewer {

ViewState initial_state(const Scene& scene, AccelKind accel) {
  ViewState s;
  s.camera = scene.camera;
  s.background = scene.background;
  s.env_intensity = scene.environment.intensity;
  s.env_rotate_deg = scene.environment.rotate_deg;
  s.materials = scene.materials;
  for (const Object& o : scene.objects) s.transforms.push_back(o.transform);
  s.accel = accel;
  s.max_depth = scene.render.max_depth;
  s.target_spp = scene.render.spp;
  s.noise_threshold = scene.render.noise_threshold;
  return s;
}

bool same_camera(const Camera& a, const Camera& b) {
  return a.position == b.position && a.look_at == b.look_at && a.up == b.up && a.fov_y == b.fov_y &&
         a.near_clip == b.near_clip && a.aperture_radius == b.aperture_radius && a.focus_distance == b.focus_distance;
}

namespace {

bool same_pbr(const PbrDesc& a, const PbrDesc& b) {
  return a.base_color == b.base_color && a.metallic == b.metallic && a.roughness == b.roughness && a.ior == b.ior &&
         a.transmission == b.transmission && a.clearcoat == b.clearcoat &&
         a.clearcoat_roughness == b.clearcoat_roughness && a.emission == b.emission && a.alpha_mode == b.alpha_mode &&
         a.alpha_cutoff == b.alpha_cutoff && a.normal_scale == b.normal_scale;
}

}  // namespace

bool same_material(const Material& a, const Material& b) {
  return a.type == b.type && a.albedo == b.albedo && a.emission == b.emission && a.ior == b.ior &&
         same_pbr(a.pbr, b.pbr);
}

bool same_transform(const Transform& a, const Transform& b) {
  return a.scale == b.scale && a.rotate_deg == b.rotate_deg && a.translate == b.translate;
}

StateChange compare(const ViewState& shown, const ViewState& wanted) {
  StateChange c;
  c.camera = !same_camera(shown.camera, wanted.camera) || shown.background != wanted.background;
  c.materials = shown.materials.size() != wanted.materials.size();
  for (std::size_t i = 0; !c.materials && i < wanted.materials.size(); ++i) {
    c.materials = !same_material(shown.materials[i], wanted.materials[i]);
  }
  for (std::size_t i = 0; i < wanted.transforms.size(); ++i) {
    if (i >= shown.transforms.size() || !same_transform(shown.transforms[i], wanted.transforms[i]))
      c.moved.push_back(i);
  }
  c.environment = shown.env_intensity != wanted.env_intensity || shown.env_rotate_deg != wanted.env_rotate_deg;
  c.accel = shown.accel != wanted.accel;
  c.max_depth = shown.max_depth != wanted.max_depth;
  c.adaptive = shown.noise_threshold != wanted.noise_threshold;
  c.display = shown.tonemap != wanted.tonemap || shown.exposure != wanted.exposure ||
              shown.selected != wanted.selected || shown.spp_view != wanted.spp_view;
  c.target_spp = shown.target_spp != wanted.target_spp;
  return c;
}

}  // namespace ot::viewer
