#include "viewer/panel.h"

#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "viewer/object_edit.h"

namespace ot::viewer {
namespace {

template <class... Args>
void text(fmt::format_string<Args...> format, Args&&... args) {
  ImGui::TextUnformatted(fmt::format(format, std::forward<Args>(args)...).c_str());
}

std::string with_prefix(double v) {
  if (v >= 1e9) return fmt::format("{:.2f} G", v / 1e9);
  if (v >= 1e6) return fmt::format("{:.2f} M", v / 1e6);
  if (v >= 1e3) return fmt::format("{:.1f} k", v / 1e3);
  return fmt::format("{:.0f} ", v);
}

std::string memory(std::uint64_t bytes) {
  const double b = static_cast<double>(bytes);
  if (bytes >= (1ull << 20)) return fmt::format("{:.2f} MiB", b / 1048576.0);
  return fmt::format("{:.1f} KiB", b / 1024.0);
}

bool drag3(const char* label, vec3& v, float speed, float min = -FLT_MAX, float max = FLT_MAX) {
  return ImGui::DragFloat3(label, &v.x, speed, min, max, "%.3f");
}

// Once an edit of the item just drawn is finished (a drag released, a typed value entered),
// the line saying what it is now, for the verbose log.
template <class... Args>
void log_edit(PanelActions& actions, fmt::format_string<Args...> format, Args&&... args) {
  if (ImGui::IsItemDeactivatedAfterEdit()) actions.edits.push_back(fmt::format(format, std::forward<Args>(args)...));
}

std::string list(const vec3& v) { return fmt::format("[{:.4g}, {:.4g}, {:.4g}]", v.x, v.y, v.z); }
std::string list(const vec4& v) { return fmt::format("[{:.4g}, {:.4g}, {:.4g}, {:.4g}]", v.x, v.y, v.z, v.w); }

void stats_section(const PanelInfo& info, const ViewState& w) {
  const float progress = w.target_spp > 0 ? std::min(1.0f, static_cast<float>(info.samples) / w.target_spp) : 1.0f;
  const std::string spp = fmt::format("{} / {} spp{}", info.samples, w.target_spp, info.converged ? ", done" : "");
  ImGui::ProgressBar(progress, ImVec2(-FLT_MIN, 0.0f), spp.c_str());
  if (info.divisor > 1) {
    text("image    {} x {} (moving: {} x {}, 1/{})", info.full_width, info.full_height, info.width, info.height,
         info.divisor);
  } else {
    text("image    {} x {}", info.width, info.height);
  }
  text("frame    {:.1f} ms (wall clock)", info.frame_ms);
  text("tracing  {:.1f} ms per frame ({}), {} tiles of {} px", info.trace_ms,
       info.gpu_timer ? "GPU timer" : "wall clock", info.tiles_per_frame, info.tile);
  text("rays/s   {}(rays that hit)", with_prefix(info.rays_per_second));
  text("scene    {} triangles, {} spheres, {} lights", info.triangles, info.spheres, info.lights);
  ImGui::TextWrapped("GPU      %s", info.renderer.c_str());
  if (!info.message.empty()) ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "%s", info.message.c_str());
}

void render_section(ViewState& w, PanelActions& actions) {
  int accel = static_cast<int>(w.accel);
  if (ImGui::Combo("accelerator", &accel, kAccelNames.names.data(), 3)) w.accel = static_cast<AccelKind>(accel);
  ImGui::SliderInt("max depth", &w.max_depth, 0, 64, "%d", ImGuiSliderFlags_AlwaysClamp);
  if (ImGui::InputInt("target spp", &w.target_spp, 16, 256)) w.target_spp = std::clamp(w.target_spp, 1, 1 << 24);
  if (ImGui::InputFloat("noise threshold", &w.noise_threshold, 0.001f, 0.01f, "%.4f"))
    w.noise_threshold = std::isfinite(w.noise_threshold) ? std::clamp(w.noise_threshold, 0.0f, 1.0f) : 0.0f;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("adaptive sampling: pixels whose noise falls below this stop (0: off)");
  int curve = static_cast<int>(w.tonemap);
  if (ImGui::Combo("tone mapping", &curve, kToneMapNames.names.data(), 3)) w.tonemap = static_cast<ToneMap>(curve);
  ImGui::SliderFloat("exposure", &w.exposure, -10.0f, 10.0f, "%.2f EV", ImGuiSliderFlags_AlwaysClamp);
  ImGui::Checkbox("samples per pixel view", &w.spp_view);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("each pixel's sample count: dark blue 1, red the most any pixel has");
  ImGui::SliderFloat("field of view", &w.camera.fov_y, 5.0f, 150.0f, "%.1f deg", ImGuiSliderFlags_AlwaysClamp);
  drag3("background", w.background, 0.01f, 0.0f, 1e6f);
  if (ImGui::Button("reset samples (R)")) actions.reset_accumulation = true;
  ImGui::SameLine();
  if (ImGui::Button("screenshot (P)")) actions.screenshot = true;
  ImGui::SameLine();
  if (ImGui::Button("reset view (Home)")) actions.reset_view = true;
}

// Rotation and scale turn about the object's centre: keep_point corrects the translation.
void transform_editor(const Object& o, Transform& t, float speed) {
  vec3 position = world_center(o, t);
  if (drag3("position", position, speed)) t = place_center(o, t, position);
  Transform edited = t;
  if (drag3("rotation (deg)", edited.rotate_deg, 0.5f)) t = keep_point(t, edited, local_center(o));
  edited = t;
  if (drag3("scale", edited.scale, 0.005f, -kMaxScale, kMaxScale)) {  // negative: mirrored
    edited.scale = clamp_scale(edited.scale, t.scale);
    t = keep_point(t, edited, local_center(o));
  }
}

void selection_section(ViewState& w, const Scene& scene, const PanelInfo& info) {
  if (w.selected == OT_NO_OBJECT || w.selected >= scene.objects.size()) {
    ImGui::TextWrapped("Click an object to select it; drag it to move it (Shift: rotate, Ctrl: scale).");
    return;
  }
  text("{}", object_label(scene, w.selected));
  transform_editor(scene.objects[w.selected], w.transforms[w.selected], info.edit_speed);
  if (ImGui::Button("deselect")) w.selected = OT_NO_OBJECT;
}

void emission_editor(ViewState& w, std::uint32_t m) {
  ImGui::PushID(static_cast<int>(m));
  drag3("emission", w.materials[m].emission, 0.05f, 0.0f, 1e6f);
  ImGui::PopID();
}

void lights_section(ViewState& w, const Scene& scene, const PanelInfo& info, const std::vector<bool>& lights,
                    const std::vector<bool>& emissive_once) {
  bool any = false;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (i >= lights.size() || !lights[i]) continue;
    any = true;
    ImGui::PushID(static_cast<int>(i));
    ImGui::Separator();
    text("{}", object_label(scene, i));
    vec3 position = world_center(scene.objects[i], w.transforms[i]);
    if (drag3("position", position, info.edit_speed)) {
      w.transforms[i] = place_center(scene.objects[i], w.transforms[i], position);
    }
    for (std::uint32_t m : object_materials(scene, i)) {
      if (m >= emissive_once.size() || !emissive_once[m]) continue;
      text("material \"{}\"", w.materials[m].name);
      emission_editor(w, m);
    }
    ImGui::PopID();
  }
  if (!any) ImGui::TextUnformatted("no emissive object (light comes from the background)");
}

// A PBR material's factors (its textures are the file's); albedo, emission and ior follow
// them for what reads only those (light power, the albedo AOV).
void pbr_editor(Material& m, PanelActions& actions) {
  PbrDesc& d = m.pbr;
  const ImGuiSliderFlags clamp = ImGuiSliderFlags_AlwaysClamp;
  const std::string& name = m.name;
  ImGui::ColorEdit4("base colour", &d.base_color.x, ImGuiColorEditFlags_Float);
  log_edit(actions, "material \"{}\": base colour {}", name, list(d.base_color));
  const auto factor = [&](const char* label, float& v, float min, float max) {
    ImGui::SliderFloat(label, &v, min, max, "%.3f", clamp);
    log_edit(actions, "material \"{}\": {} {:.4g}", name, label, v);
  };
  factor("metallic", d.metallic, 0.0f, 1.0f);
  factor("roughness", d.roughness, 0.0f, 1.0f);
  factor("ior", d.ior, 1.0f, 3.0f);
  factor("transmission", d.transmission, 0.0f, 1.0f);
  factor("clearcoat", d.clearcoat, 0.0f, 1.0f);
  factor("clearcoat roughness", d.clearcoat_roughness, 0.0f, 1.0f);
  drag3("emission", d.emission, 0.05f, 0.0f, 1e6f);
  log_edit(actions, "material \"{}\": emission {}", name, list(d.emission));
  int textures = 0;
  for (const TextureSlot* t : d.slots()) textures += t->present() ? 1 : 0;
  text("{} texture(s); the factors above multiply them", textures);
  m.albedo = vec3(d.base_color);
  m.emission = d.emission;
  m.ior = d.ior;
}

// The environment light's intensity and rotation, and the thin lens.
void environment_and_lens_section(ViewState& w, const Scene& scene, PanelActions& actions) {
  const ImGuiSliderFlags clamp = ImGuiSliderFlags_AlwaysClamp;
  if (scene.environment.map) {
    ImGui::SliderFloat("environment", &w.env_intensity, 0.0f, 100.0f, "%.3f", clamp | ImGuiSliderFlags_Logarithmic);
    log_edit(actions, "environment intensity {:.4g}", w.env_intensity);
    ImGui::SliderFloat("rotation", &w.env_rotate_deg, -180.0f, 180.0f, "%.1f deg", clamp);
    log_edit(actions, "environment rotation {:.4g} deg", w.env_rotate_deg);
  } else {
    ImGui::TextUnformatted("no environment map (the scene file's \"environment\")");
  }
  ImGui::DragFloat("aperture radius", &w.camera.aperture_radius, 0.001f, 0.0f, 1e6f, "%.4f", clamp);
  log_edit(actions, "aperture radius {:.4g}", w.camera.aperture_radius);
  float focus = w.camera.focus();
  if (ImGui::DragFloat("focus distance", &focus, 0.01f, 1e-4f, 1e9f, "%.4g", clamp)) w.camera.focus_distance = focus;
  log_edit(actions, "focus distance {:.4g}", w.camera.focus());
  ImGui::TextUnformatted("F: focus on what is under the cursor");
}

void materials_section(ViewState& w, PanelActions& actions) {
  const bool scroll = w.materials.size() > 6;
  const ImGuiTreeNodeFlags open = w.materials.size() <= 4 ? ImGuiTreeNodeFlags_DefaultOpen : 0;
  if (scroll) ImGui::BeginChild("materials", ImVec2(0.0f, 320.0f), true);
  for (std::size_t i = 0; i < w.materials.size(); ++i) {
    Material& m = w.materials[i];
    ImGui::PushID(static_cast<int>(i));
    if (ImGui::TreeNodeEx("material", open, "%s", m.name.c_str())) {
      int type = static_cast<int>(m.type);
      if (ImGui::Combo("type", &type, kMaterialTypeNames.names.data(), 4)) m.type = static_cast<MaterialType>(type);
      log_edit(actions, "material \"{}\": type {}", m.name, kMaterialTypeNames.names[type]);
      if (m.type == MaterialType::Pbr) {
        pbr_editor(m, actions);
        ImGui::TreePop();
        ImGui::PopID();
        continue;
      }
      ImGui::ColorEdit3("albedo", &m.albedo.x, ImGuiColorEditFlags_Float);
      log_edit(actions, "material \"{}\": albedo {}", m.name, list(m.albedo));
      drag3("emission", m.emission, 0.05f, 0.0f, 1e6f);
      log_edit(actions, "material \"{}\": emission {}", m.name, list(m.emission));
      ImGui::BeginDisabled(m.type != MaterialType::Glass);
      ImGui::SliderFloat("ior", &m.ior, 1.0f, 3.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
      log_edit(actions, "material \"{}\": ior {:.4g}", m.name, m.ior);
      ImGui::EndDisabled();
      ImGui::TreePop();
    }
    ImGui::PopID();
  }
  if (scroll) ImGui::EndChild();
}

void accel_row(const char* name, const std::optional<AccelStats>& octree, const std::optional<AccelStats>& bvh,
               std::string (*value)(const AccelStats&)) {
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(name);
  for (const auto* s : {&octree, &bvh}) {
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(*s ? value(**s).c_str() : "building...");
  }
}

void accel_section(const PanelInfo& info, const ViewState& w) {
  if (!ImGui::BeginTable("accel", 3, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchProp)) return;
  ImGui::TableSetupColumn("");
  ImGui::TableSetupColumn(w.accel == AccelKind::Octree ? "octree (used)" : "octree");
  ImGui::TableSetupColumn(w.accel == AccelKind::Bvh ? "BVH (used)" : "BVH");
  ImGui::TableHeadersRow();
  accel_row("nodes", info.octree, info.bvh, [](const AccelStats& s) { return fmt::format("{}", s.nodes); });
  accel_row("leaves", info.octree, info.bvh, [](const AccelStats& s) { return fmt::format("{}", s.leaves); });
  accel_row("empty leaves", info.octree, info.bvh,
            [](const AccelStats& s) { return fmt::format("{}", s.empty_leaves); });
  accel_row("height", info.octree, info.bvh, [](const AccelStats& s) { return fmt::format("{}", s.height); });
  accel_row("references", info.octree, info.bvh, [](const AccelStats& s) { return fmt::format("{}", s.references); });
  accel_row("root list", info.octree, info.bvh, [](const AccelStats& s) { return fmt::format("{}", s.root_list); });
  accel_row("largest leaf", info.octree, info.bvh, [](const AccelStats& s) { return fmt::format("{}", s.max_leaf); });
  accel_row("memory", info.octree, info.bvh, [](const AccelStats& s) { return memory(s.bytes); });
  accel_row("build", info.octree, info.bvh,
            [](const AccelStats& s) { return fmt::format("{:.1f} ms", s.build_seconds * 1e3); });
  ImGui::EndTable();
}

void controls_section() {
  ImGui::TextUnformatted(
      "left drag      orbit\n"
      "middle drag    pan\n"
      "wheel          zoom\n"
      "right drag     look; with WASD/QE fly (Shift: faster)\n"
      "click          select an object\n"
      "drag selected  move it (Shift: rotate, Ctrl: scale)\n"
      "Ctrl+click     type a slider's or drag's value\n"
      "Home / V       reset the view\n"
      "R              reset samples\n"
      "F              focus the lens on what is under the cursor\n"
      "P              save a PNG screenshot\n"
      "F1             hide or show this panel\n"
      "Esc            quit");
}

}  // namespace

PanelActions draw_panel(ViewState& w, const Scene& scene, const PanelInfo& info, const std::vector<bool>& lights,
                        const std::vector<bool>& emissive_once) {
  PanelActions actions;
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(8.0f, 8.0f), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSizeConstraints(ImVec2(320.0f, 60.0f), ImVec2(560.0f, std::max(60.0f, io.DisplaySize.y - 16.0f)));
  if (!ImGui::Begin(info.title.c_str(), nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    return actions;
  }
  ImGui::PushItemWidth(200.0f);
  stats_section(info, w);
  if (ImGui::CollapsingHeader("Render", ImGuiTreeNodeFlags_DefaultOpen)) render_section(w, actions);
  if (ImGui::CollapsingHeader("Selection", ImGuiTreeNodeFlags_DefaultOpen)) selection_section(w, scene, info);
  if (ImGui::CollapsingHeader("Lights")) lights_section(w, scene, info, lights, emissive_once);
  if (ImGui::CollapsingHeader("Materials")) materials_section(w, actions);
  if (ImGui::CollapsingHeader("Environment and lens")) environment_and_lens_section(w, scene, actions);
  if (ImGui::CollapsingHeader("Accelerators")) {
    actions.accel_stats_open = true;
    accel_section(info, w);
  }
  if (ImGui::CollapsingHeader("Controls")) controls_section();
  ImGui::PopItemWidth();
  ImGui::End();
  return actions;
}

}  // namespace ot::viewer
