// The path tracer's material variants (pathtrace.comp with OT_PBR, OT_ALPHA and
// OT_ENVIRONMENT) and its thin lens against known answers: white furnaces inside a uniform
// environment (a Lambertian PBR sphere shows its albedo, a white metal 1 with the energy
// compensation), the environment's orientation and rotation, importance sampling of a
// one-texel sun against its exact irradiance, textured emission putting known texels where
// they belong (PNG and EXR; glTF's wrap modes and texture transform), ray cones choosing
// the mip level after a bounce, cut-outs that camera and shadow rays pass, the
// accelerators agreeing, and depth of field keeping the focal plane sharp.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <stb_image_write.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <filesystem>
#include <fstream>

#include "gpu_fixture.h"
#include "image/image.h"
#include "render/render_job.h"
#include "support/test_scenes.h"

namespace ot {
namespace {

using test::region_stats;

std::filesystem::path temp_dir(const std::string& name) {
  auto dir = std::filesystem::path(::testing::TempDir()) / ("octrace_pbr_" + name);
  std::filesystem::create_directories(dir);
  return dir;
}

// An equirectangular map of w x h texels, texel (x, y) = f(x, y), as PFM.
template <class F>
void write_env(const std::filesystem::path& file, int w, int h, F f) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at(x, y) = f(x, y);
  write_image(file, img);
}

Scene scene_in(const std::filesystem::path& dir, const std::string& json) {
  std::ofstream(dir / "scene.json") << json;
  return load_scene(dir / "scene.json");
}

void expect_converges(const test::Stats& s, double exact, double tolerance, const char* what) {
  EXPECT_NEAR(s.mean, exact, 4.0 * s.standard_error + tolerance * exact)
      << what << ": mean " << s.mean << " +- " << s.standard_error << ", exact " << exact;
}

// A sphere of `material` inside a uniform environment of radiance 1 (a 16 x 8 map of ones).
Scene furnace(const std::string& name, const std::string& material, int max_depth) {
  auto dir = temp_dir(name);
  write_env(dir / "white.pfm", 16, 8, [](int, int) { return vec3(1.0f); });
  return scene_in(dir, fmt::format(R"({{
    "camera": {{"position": [0, 0, 4], "look_at": [0, 0, 0], "fov_y": 40}},
    "render": {{"width": 32, "height": 32, "max_depth": {1}}},
    "environment": {{"file": "white.pfm"}},
    "materials": {{"m": {0}}},
    "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}}]}})",
                                   material, max_depth));
}

TEST(PathtracePbr, LambertianSphereInAUniformEnvironmentShowsItsAlbedo) {
  // ior 1: no specular layer, the base alone (pbr.glsl's diffuse weight is then 1).
  Scene s = furnace("lambert", R"({"type": "pbr", "base_color": [0.5, 0.5, 0.5], "metallic": 0, "ior": 1})", 3);
  Image img = test::render(s, AccelKind::Octree, 64);
  expect_converges(region_stats(img, 12, 12, 20, 20), 0.5, 0.005, "Lambertian PBR sphere");
  EXPECT_EQ(region_stats(img, 0, 0, 2, 2).mean, 1.0);  // the map itself, seen directly
  Scene diffuse = furnace("diffuse", R"({"albedo": [0.5, 0.5, 0.5]})", 3);
  expect_converges(region_stats(test::render(diffuse, AccelKind::Bvh, 64), 12, 12, 20, 20), 0.5, 0.005,
                   "diffuse sphere lit by the environment");
}

TEST(PathtracePbr, WhiteMetalsKeepAllEnergyWithTheCompensation) {
  for (double roughness : {0.3, 0.7, 1.0}) {
    Scene s = furnace(
        fmt::format("metal{}", roughness),
        fmt::format(R"({{"type": "pbr", "base_color": [1, 1, 1], "metallic": 1, "roughness": {}}})", roughness), 16);
    Image img = test::render(s, AccelKind::Octree, 64);
    expect_converges(region_stats(img, 13, 13, 19, 19), 1.0, 0.01, "white metal");
  }
}

TEST(PathtracePbr, HiddenEnvironmentShowsTheBackgroundButStillLights) {
  Scene s = furnace("hidden", R"({"albedo": [0.5, 0.5, 0.5]})", 3);
  s.environment.visible = false;
  s.background = vec3(0.25f);
  Image img = test::render(s, AccelKind::Octree, 64);
  EXPECT_EQ(region_stats(img, 0, 0, 2, 2).mean, 0.25);
  expect_converges(region_stats(img, 12, 12, 20, 20), 0.5, 0.005, "lit by the hidden map");
}

// A map whose texel (x, y) holds (x + 0.5) / w in red and (y + 0.5) / h in green, seen
// directly by a 1-pixel camera looking along `dir`.
vec3 seen_along(const std::string& name, const char* dir, float rotate_deg, const char* up = "[0, 1, 0]") {
  auto d = temp_dir(name);
  write_env(d / "uv.pfm", 64, 32, [](int x, int y) { return vec3((x + 0.5f) / 64.0f, (y + 0.5f) / 32.0f, 0.0f); });
  Scene s = scene_in(d, fmt::format(R"({{
    "camera": {{"position": [0, 0, 0], "look_at": {0}, "up": {2}, "fov_y": 0.01}},
    "render": {{"width": 1, "height": 1, "max_depth": 0}},
    "environment": {{"file": "uv.pfm", "rotate_deg": {1}}}}})",
                                    dir, rotate_deg, up));
  return test::render(s, AccelKind::Octree, 1).pixels[0];
}

TEST(PathtracePbr, EnvironmentMapsDirectionsAsDocumented) {
  // u = 0.5 + atan2(d.x, -d.z) / (2 pi), v = acos(d.y) / pi; texel centres sit half a texel in.
  const float du = 0.5f / 64.0f, dv = 0.5f / 32.0f;
  vec3 ahead = seen_along("ahead", "[0.0001, 0, -1]", 0.0f);  // just right of the centre
  EXPECT_NEAR(ahead.x, 0.5f + du, 1e-5f);
  EXPECT_NEAR(ahead.y, 0.5f + dv, 1e-5f);
  EXPECT_NEAR(seen_along("right", "[1, 0, -0.0001]", 0.0f).x, 0.75f - du, 1e-5f);
  vec3 up = seen_along("up", "[0.0001, 1, -0.001]", 0.0f, "[0, 0, -1]");
  EXPECT_NEAR(up.y, dv, 1e-5f);  // the top row
  // Turned 90 degrees counter-clockwise seen from above, the centre is seen along -x.
  EXPECT_NEAR(seen_along("turned", "[-1, 0, -0.0001]", 90.0f).x, 0.5f, du + 1e-5f);
}

TEST(PathtracePbr, ImportanceSamplingFindsAOneTexelSun) {
  // A 32 x 16 black map with one texel of radiance L at row 3, column 5; a Lambertian floor
  // (normal +y) below it receives E = L (2 pi / w) (sin^2 theta1 - sin^2 theta0) / 2 and
  // shows rho E / pi.
  const int w = 32, h = 16, row = 3;
  const double L = 500.0, rho = 0.5;
  auto d = temp_dir("sun");
  write_env(d / "sun.pfm", w, h,
            [&](int x, int y) { return x == 5 && y == row ? vec3(static_cast<float>(L)) : vec3(0.0f); });
  Scene s = scene_in(d, R"({
    "camera": {"position": [0, 1, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov_y": 10},
    "render": {"width": 8, "height": 8, "max_depth": 1},
    "environment": {"file": "sun.pfm"},
    "materials": {"floor": {"albedo": [0.5, 0.5, 0.5]}},
    "objects": [{"type": "quad", "origin": [-50, 0, -50], "edge_u": [0, 0, 100], "edge_v": [100, 0, 0], "material": "floor"}]})");
  const double t0 = M_PI * row / h, t1 = M_PI * (row + 1) / h;
  const double e = L * (2.0 * M_PI / w) * (std::sin(t1) * std::sin(t1) - std::sin(t0) * std::sin(t0)) / 2.0;
  test::Stats st = region_stats(test::render(s, AccelKind::Octree, 64), 0, 0, 8, 8);
  expect_converges(st, rho * e / M_PI, 1e-3, "one-texel sun");
  EXPECT_LT(st.standard_error, 0.01 * st.mean);  // every light sample finds the texel
}

// An 8 x 4 RGBA PNG of 4 x 2 cells of 2 x 2 texels (bilinear filtering near a cell's
// centre then reads that cell alone): top row red, green, blue, white; bottom row
// (128, 128, 128), black, and two white cells of alpha 0.
void write_texture(const std::filesystem::path& file) {
  const std::uint8_t cells[8][4] = {{255, 0, 0, 255},     {0, 255, 0, 255}, {0, 0, 255, 255},   {255, 255, 255, 255},
                                    {128, 128, 128, 255}, {0, 0, 0, 255},   {255, 255, 255, 0}, {255, 255, 255, 0}};
  std::uint8_t px[8 * 4 * 4];
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x)
      for (int c = 0; c < 4; ++c) px[(y * 8 + x) * 4 + c] = cells[(y / 2) * 4 + x / 2][c];
  ASSERT_TRUE(stbi_write_png(file.c_str(), 8, 4, 4, px, 8 * 4));
}

// A quad filling the middle of a 64 x 32 view (fov_y 30 from distance 5) with `material`,
// its image upright: top-left at origin + edge_v.
constexpr const char* kScreenScene = R"({{
    "camera": {{"position": [0, 0, 5], "look_at": [0, 0, 0], "fov_y": 30}},
    "render": {{"width": 64, "height": 32, "max_depth": 0}},
    "materials": {{"screen": {0}}},
    "objects": [{{"type": "quad", "origin": [-1.2, -0.6, 0], "edge_u": [2.4, 0, 0], "edge_v": [0, 1.2, 0], "material": "screen"}}]}})";

// The pixel of that view holding the centre of the texture's cell (tx, ty) of 4 x 2.
glm::ivec2 cell_pixel(int tx, int ty) {
  const float fx = -1.2f + 2.4f * (static_cast<float>(tx) + 0.5f) / 4.0f;
  const float fy = 0.6f - 1.2f * (static_cast<float>(ty) + 0.5f) / 2.0f;
  const float half_h = 5.0f * std::tan(glm::radians(15.0f)), half_w = half_h * 2.0f;
  return {static_cast<int>((fx / half_w * 0.5f + 0.5f) * 64.0f), static_cast<int>((0.5f - fy / half_h * 0.5f) * 32.0f)};
}

TEST(PathtracePbr, TexturedEmissionPutsKnownTexelsWhereTheyBelong) {
  auto d = temp_dir("texquad");
  write_texture(d / "t.png");
  Scene s = scene_in(
      d, fmt::format(fmt::runtime(kScreenScene), R"({"type": "pbr", "base_color": [0, 0, 0], "emission": [1, 1, 1],
                                                     "emission_strength": 2, "emission_texture": "t.png"})"));
  Image img = test::render(s, AccelKind::Bvh, 4);
  auto texel = [&](int tx, int ty) { return img.at(cell_pixel(tx, ty).x, cell_pixel(tx, ty).y); };
  EXPECT_NEAR(texel(0, 0).x, 2.0f, 1e-3f);
  EXPECT_NEAR(texel(0, 0).y, 0.0f, 1e-3f);
  EXPECT_NEAR(texel(1, 0).y, 2.0f, 1e-3f);
  EXPECT_NEAR(texel(2, 0).z, 2.0f, 1e-3f);
  EXPECT_NEAR(texel(3, 0).x, 2.0f, 1e-3f);
  // sRGB 128 decodes to 0.2158 before filtering.
  EXPECT_NEAR(texel(0, 1).x, 2.0f * 0.21586f, 2e-3f);
  EXPECT_NEAR(texel(1, 1).x, 0.0f, 1e-3f);
}

// An EXR texture is linear (no sRGB decoding, even in an sRGB slot) and keeps values above
// 1: an 8 x 4 image of 4 x 2 cells, each a colour that half floats hold exactly.
TEST(PathtracePbr, ExrEmissionTexturePutsItsLinearTexelsWhereTheyBelong) {
  auto d = temp_dir("exrquad");
  const vec3 cells[8] = {{0.25f, 0.0f, 0.0f},   {0.0f, 3.5f, 0.0f}, {0.0f, 0.0f, 10.0f},     {0.5f, 0.5f, 0.5f},
                         {0.75f, 1.5f, 0.125f}, {0.0f, 0.0f, 0.0f}, {2.0f, 0.0625f, 0.375f}, {6.0f, 6.0f, 6.0f}};
  Image tex(8, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) tex.at(x, y) = cells[(y / 2) * 4 + x / 2];
  write_image(d / "t.exr", tex);
  Scene s = scene_in(d, fmt::format(fmt::runtime(kScreenScene), R"({"type": "pbr", "base_color": [0, 0, 0],
                                                     "emission": [1, 1, 1], "emission_texture": "t.exr"})"));
  Image img = test::render(s, AccelKind::Octree, 4);
  for (int ty = 0; ty < 2; ++ty) {
    for (int tx = 0; tx < 4; ++tx) {
      const vec3 got = img.at(cell_pixel(tx, ty).x, cell_pixel(tx, ty).y), want = cells[ty * 4 + tx];
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-4f * (1.0f + want[c])) << tx << ", " << ty;
    }
  }
}

TEST(PathtracePbr, AlbedoAovIsTheTexturedBaseColour) {
  auto d = temp_dir("aovquad");
  write_texture(d / "t.png");
  scene_in(d, fmt::format(fmt::runtime(kScreenScene),
                          R"({"type": "pbr", "base_color": [1, 1, 0.5], "base_color_texture": "t.png"})"));
  RenderJob job;
  job.scene = d / "scene.json";
  job.out = d / "out.exr";
  job.spp = 1;
  job.aovs = {Aov::Albedo};
  std::atomic<bool> never{false};
  run_render_job(job, never, nullptr);
  const Image albedo = read_exr(job.out, "albedo", "RGB");
  auto at = [&](int tx, int ty) { return albedo.at(cell_pixel(tx, ty).x, cell_pixel(tx, ty).y); };
  EXPECT_NEAR(at(0, 0).x, 1.0f, 1e-3f);  // red x the factor
  EXPECT_NEAR(at(0, 0).y, 0.0f, 1e-3f);
  EXPECT_NEAR(at(2, 0).z, 0.5f, 1e-3f);  // blue x 0.5
  EXPECT_NEAR(at(0, 1).x, 0.21586f, 2e-3f);
}

// A glTF quad in the plane z = 0 (x in [-1.2, 1.2], y in [-0.6, 0.6], facing +z) whose
// emissive texture is write_texture's image (t.png beside it) with the sampler's wrap
// modes and a texture transform; TEXCOORD_0 and TEXCOORD_1 are affine in x and y, each
// given by its values at the top-left corner and its steps across the quad's width and
// down its height.
struct QuadUvs {
  glm::vec2 top_left;
  glm::vec2 across;  // uv(top right) - uv(top left)
  glm::vec2 down;    // uv(bottom left) - uv(top left)
  glm::vec2 at(float x, float y) const { return top_left + across * ((x + 1.2f) / 2.4f) + down * ((0.6f - y) / 1.2f); }
};

void write_gltf_quad(const std::filesystem::path& dir, const QuadUvs& uv0, const QuadUvs& uv1, int wrap_s, int wrap_t,
                     const nlohmann::json& emissive_texture) {
  std::string bin;
  auto put = [&](std::initializer_list<float> values) {
    for (float v : values) bin.append(reinterpret_cast<const char*>(&v), sizeof(v));
  };
  const float corners[4][2] = {{-1.2f, -0.6f}, {1.2f, -0.6f}, {1.2f, 0.6f}, {-1.2f, 0.6f}};
  for (const auto& c : corners) put({c[0], c[1], 0.0f});
  for (int i = 0; i < 4; ++i) put({0.0f, 0.0f, 1.0f});
  for (const QuadUvs* uv : {&uv0, &uv1}) {
    for (const auto& c : corners) {
      const glm::vec2 t = uv->at(c[0], c[1]);
      put({t.x, t.y});
    }
  }
  for (std::uint16_t i : {0, 1, 2, 0, 2, 3}) bin.append(reinterpret_cast<const char*>(&i), sizeof(i));
  std::ofstream(dir / "quad.bin", std::ios::binary) << bin;
  using nlohmann::json;
  json views = json::array(), accessors = json::array();
  const std::pair<int, const char*> parts[4] = {{48, "VEC3"}, {48, "VEC3"}, {32, "VEC2"}, {32, "VEC2"}};
  int offset = 0;
  for (const auto& [bytes, type] : parts) {
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
    accessors.push_back({{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", 4}, {"type", type}});
    offset += bytes;
  }
  accessors[0]["min"] = {-1.2, -0.6, 0};
  accessors[0]["max"] = {1.2, 0.6, 0};
  views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", 12}});
  accessors.push_back({{"bufferView", 4}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}});
  json doc = {{"asset", {{"version", "2.0"}}},
              {"extensionsUsed", {"KHR_texture_transform"}},
              {"buffers", {{{"byteLength", bin.size()}, {"uri", "quad.bin"}}}},
              {"bufferViews", views},
              {"accessors", accessors},
              {"images", {{{"uri", "t.png"}}}},
              {"samplers", {{{"wrapS", wrap_s}, {"wrapT", wrap_t}}}},
              {"textures", {{{"source", 0}, {"sampler", 0}}}},
              {"materials",
               {{{"name", "screen"},
                 {"emissiveFactor", {1, 1, 1}},
                 {"emissiveTexture", emissive_texture},
                 {"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 0, 1}}, {"metallicFactor", 0}}}}}},
              {"meshes",
               {{{"primitives",
                  {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}, {"TEXCOORD_1", 3}}},
                    {"indices", 4},
                    {"material", 0}}}}}}},
              {"nodes", {{{"mesh", 0}}}},
              {"scenes", {{{"nodes", {0}}}}},
              {"scene", 0}};
  std::ofstream(dir / "quad.gltf") << doc.dump();
}

// write_texture's cells in linear colour (sRGB decoded; alpha is not used by emission).
vec3 cell_colour(int cx, int cy) {
  const float grey = 0.21586f;
  const vec3 cells[8] = {{1, 0, 0},          {0, 1, 0}, {0, 0, 1}, {1, 1, 1},
                         {grey, grey, grey}, {0, 0, 0}, {1, 1, 1}, {1, 1, 1}};
  return cells[cy * 4 + cx];
}

constexpr int kWrapRepeat = 10497, kWrapClamp = 33071, kWrapMirror = 33648;

// The cell (of n along the axis) that a texture coordinate in cells, c = uv * n, reads
// under a wrap mode, or -1 where bilinear filtering may mix two cells (cells are 2 texels
// wide: a lookup reads one cell alone in the middle half of it). `c` holds the values at a
// pixel's corners: they must all read the same cell.
int wrapped_cell(const std::array<float, 4>& c, int n, int wrap) {
  int cell = -1;
  for (float v : c) {
    if (wrap == kWrapClamp) v = std::clamp(v, 0.25f, float(n) - 0.25f);  // the edge cells reach out
    const float k = std::floor(v), f = v - k;
    if (f < 0.25f || f > 0.75f) return -1;
    int m = static_cast<int>(k);
    if (wrap == kWrapRepeat) m = ((m % n) + n) % n;
    if (wrap == kWrapMirror) {
      m = ((m % (2 * n)) + 2 * n) % (2 * n);
      m = m < n ? m : 2 * n - 1 - m;
    }
    if (cell != -1 && cell != m) return -1;
    cell = m;
  }
  return cell;
}

// The quad of write_gltf_quad filling a 128 x 64 view from z = 5 (fov_y 15), rendered with
// its emission alone. Every pixel whose four corners, taken through `uv` (the coordinates
// the texture reads, transform applied), lie inside one cell must show that cell's colour.
// Returns how many pixels were checked, how many of them with u or v outside [0, 1], and
// how many of the 8 cells they showed.
struct Checked {
  int pixels = 0;
  int wrong = 0;  // of those, pixels of another colour (the first five are reported)
  int u_below = 0, u_above = 0, v_below = 0, v_above = 0;
  int cells_seen = 0;
};

template <class Uv>
Checked check_quad_texels(const std::filesystem::path& dir, int wrap_s, int wrap_t, Uv uv) {
  Scene s = scene_in(dir, R"({
    "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov_y": 15},
    "render": {"width": 128, "height": 64, "max_depth": 0},
    "objects": [{"type": "mesh", "file": "quad.gltf"}]})");
  Image img = test::render(s, AccelKind::Bvh, 4);
  const float half_h = 5.0f * std::tan(glm::radians(7.5f)), half_w = 2.0f * half_h;
  auto world = [&](float px, float py) {
    return glm::vec2((px / 128.0f * 2.0f - 1.0f) * half_w, (1.0f - py / 64.0f * 2.0f) * half_h);
  };
  Checked out;
  bool seen[8] = {};
  for (int py = 0; py < 64; ++py) {
    for (int px = 0; px < 128; ++px) {
      std::array<float, 4> cu{}, cv{};
      bool on_quad = true;
      for (int k = 0; k < 4; ++k) {
        const glm::vec2 p = world(float(px + (k & 1)), float(py + (k >> 1)));
        on_quad = on_quad && std::abs(p.x) < 1.2f && std::abs(p.y) < 0.6f;
        const glm::vec2 t = uv(p.x, p.y);
        cu[static_cast<std::size_t>(k)] = 4.0f * t.x;
        cv[static_cast<std::size_t>(k)] = 2.0f * t.y;
      }
      const int cx = wrapped_cell(cu, 4, wrap_s), cy = wrapped_cell(cv, 2, wrap_t);
      if (!on_quad || cx < 0 || cy < 0) continue;
      const vec3 want = cell_colour(cx, cy), got = img.at(px, py);
      if (glm::any(glm::greaterThan(glm::abs(got - want), vec3(2e-3f))) && ++out.wrong <= 5) {
        ADD_FAILURE() << "pixel " << px << ", " << py << ": (" << got.x << ", " << got.y << ", " << got.z
                      << "), expected cell " << cx << ", " << cy << ": (" << want.x << ", " << want.y << ", " << want.z
                      << ")";
      }
      ++out.pixels;
      out.u_below += cu[0] < 0.0f ? 1 : 0;
      out.u_above += cu[0] > 4.0f ? 1 : 0;
      out.v_below += cv[0] < 0.0f ? 1 : 0;
      out.v_above += cv[0] > 2.0f ? 1 : 0;
      out.cells_seen += seen[cy * 4 + cx] ? 0 : 1;
      seen[cy * 4 + cx] = true;
    }
  }
  return out;
}

// The three glTF wrap modes on the driver: a quad whose uv runs from -1 to 2 across and
// -0.5 to 1.5 down shows the texture repeated, mirrored, or its edge texels stretched.
TEST(PathtracePbr, GltfWrapModesPutKnownTexelsBeyondTheEdges) {
  const QuadUvs uv{{-1.0f, -0.5f}, {3.0f, 0.0f}, {0.0f, 2.0f}};
  for (int wrap : {kWrapRepeat, kWrapMirror, kWrapClamp}) {
    auto d = temp_dir(fmt::format("wrap{}", wrap));
    write_texture(d / "t.png");
    write_gltf_quad(d, uv, uv, wrap, wrap, {{"index", 0}});
    const Checked c = check_quad_texels(d, wrap, wrap, [&](float x, float y) { return uv.at(x, y); });
    EXPECT_EQ(c.wrong, 0) << wrap;
    EXPECT_GT(c.pixels, 400) << wrap;
    EXPECT_GT(std::min({c.u_below, c.u_above, c.v_below, c.v_above}), 20) << wrap;
    EXPECT_EQ(c.cells_seen, 8) << wrap;
  }
}

// KHR_texture_transform on the driver, with its own texCoord: the texture reads
// TEXCOORD_1 (TEXCOORD_0 is constant, as the textureInfo names it), offset, rotated and
// scaled as the extension defines: uv' = offset + R(rotation) (scale * uv).
TEST(PathtracePbr, GltfTextureTransformPutsKnownTexelsWhereItSays) {
  auto d = temp_dir("transform");
  write_texture(d / "t.png");
  const QuadUvs flat{{0.3f, 0.3f}, {0.0f, 0.0f}, {0.0f, 0.0f}}, uv{{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1.0f}};
  const glm::vec2 offset(0.25f, -0.5f), scale(1.5f, 0.75f);
  const float rotation = 0.5f;
  write_gltf_quad(d, flat, uv, kWrapRepeat, kWrapRepeat,
                  {{"index", 0},
                   {"texCoord", 0},
                   {"extensions",
                    {{"KHR_texture_transform",
                      {{"offset", {offset.x, offset.y}},
                       {"rotation", rotation},
                       {"scale", {scale.x, scale.y}},
                       {"texCoord", 1}}}}}});
  const Checked c = check_quad_texels(d, kWrapRepeat, kWrapRepeat, [&](float x, float y) {
    const glm::vec2 t = scale * uv.at(x, y);
    return offset + glm::vec2(std::cos(rotation) * t.x + std::sin(rotation) * t.y,
                              -std::sin(rotation) * t.x + std::cos(rotation) * t.y);
  });
  EXPECT_EQ(c.wrong, 0);
  EXPECT_GT(c.pixels, 400);
  EXPECT_EQ(c.cells_seen, 8);
}

// A 512 x 512 sRGB texture, white where inside(x, y), else black.
template <class F>
void write_mask(const std::filesystem::path& file, F inside) {
  const int n = 512;
  std::vector<std::uint8_t> px(static_cast<std::size_t>(n) * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) px[static_cast<std::size_t>(y) * n + x] = inside(x, y) ? 255 : 0;
  ASSERT_TRUE(stbi_write_png(file.c_str(), n, n, 1, px.data(), n));
}

// A Lambertian floor 16 x 16 wide (a texture of 512 texels: 32 a unit) under a uniform sky
// of radiance 1, with a small diffuse card facing down at height 1 (and `more` objects).
// The camera looks at the card from below (every path then reaches the floor after one
// diffuse bounce) or at the floor from above. Returns the pixels' mean and standard
// deviation.
struct Spread {
  double mean, sd;
};

Spread floor_seen(const std::string& name, const std::string& floor, bool through_card, int spp,
                  const std::string& more = "") {
  auto d = temp_dir(name);
  write_env(d / "white.pfm", 16, 8, [](int, int) { return vec3(1.0f); });
  write_mask(d / "checker.png", [](int x, int y) { return (x / 8 + y / 8) % 2 == 1; });  // squares of 8 texels
  write_mask(d / "square.png", [](int x, int y) { return std::abs(x - 256) < 64 && std::abs(y - 256) < 64; });
  const char* camera = through_card ? R"("position": [0, 0.5, 0], "look_at": [0, 1, 0], "up": [0, 0, -1], "fov_y": 40)"
                                    : R"("position": [3, 1, 3], "look_at": [3, 0, 3], "up": [0, 0, -1], "fov_y": 40)";
  Scene s = scene_in(d, fmt::format(R"({{
    "camera": {{{0}}},
    "render": {{"width": 48, "height": 48, "max_depth": 2}},
    "environment": {{"file": "white.pfm"}},
    "materials": {{"floor": {1}, "card": {{"albedo": [0.8, 0.8, 0.8]}},
                  "white": {{"type": "pbr", "metallic": 0, "ior": 1}}}},
    "objects": [{{"type": "quad", "origin": [-8, 0, -8], "edge_u": [0, 0, 16], "edge_v": [16, 0, 0], "material": "floor"}},
                {{"type": "quad", "origin": [-0.25, 1, -0.25], "edge_u": [0.5, 0, 0], "edge_v": [0, 0, 0.5], "material": "card"}}{2}]}})",
                                    camera, floor, more));
  const test::Stats st = region_stats(test::render(s, AccelKind::Octree, spp), 0, 0, 48, 48);
  return {st.mean, st.standard_error * std::sqrt(48.0 * 48.0 - 1.0)};
}

// Ray cones choose the mip level after a bounce, and only then. Seen by the camera (a cone
// of zero width), a checker of 8-texel squares shows its black and white texels. Seen from
// the card, after a diffuse bounce (the cone's spread grows by 1 radian), the footprint on
// the floor spans a unit (32 texels, mip level 5) or more, where that checker has averaged
// to grey: the card shows what it shows over a plain grey floor, with no more spread (its
// pixels' spread grows by 7 % with mip levels two lower, by 40 % with three, by 150 % at
// level 0). And a white square 4 units wide (128 texels) under the card, on black, shows
// 0.82 of what a white quad of that size on a black floor shows: the cone blurs its edges
// (0.47 with mip levels one higher; 0.09 at the coarsest level, the image's mean).
TEST(PathtracePbr, RayConesPickTheMipLevelAfterABounce) {
  const std::string lambert = R"({"type": "pbr", "metallic": 0, "ior": 1, )";
  const Spread direct = floor_seen("cone_direct", lambert + R"("base_color_texture": "checker.png"})", false, 16);
  EXPECT_NEAR(direct.mean, 0.5, 0.05);
  EXPECT_GT(direct.sd, 0.35) << "the checker seen directly: squares 16 pixels wide, not a grey";
  const Spread grey = floor_seen("cone_grey", lambert + R"("base_color": [0.5, 0.5, 0.5]})", true, 1);
  const Spread fine = floor_seen("cone_fine", lambert + R"("base_color_texture": "checker.png"})", true, 1);
  EXPECT_NEAR(fine.mean, grey.mean, 0.03 * grey.mean);
  EXPECT_LT(fine.sd, 1.1 * grey.sd) << "the checker after a bounce, beside a grey floor";
  const Spread quad = floor_seen("cone_quad", lambert + R"("base_color": [0, 0, 0]})", true, 4,
                                 R"(, {"type": "quad", "origin": [-2, 0.001, -2], "edge_u": [0, 0, 4],
                                       "edge_v": [4, 0, 0], "material": "white"})");
  const Spread square = floor_seen("cone_square", lambert + R"("base_color_texture": "square.png"})", true, 4);
  EXPECT_GT(square.mean, 0.65 * quad.mean) << "a white square after a bounce, beside a white quad";
  EXPECT_LT(square.mean, 1.02 * quad.mean) << "a white square after a bounce, beside a white quad";
}

// A floor lit by a quad lamp above, with a cut-out card between them, seen from above.
Scene card_scene(const std::string& name, const std::string& card) {
  auto d = temp_dir(name);
  write_texture(d / "t.png");
  return scene_in(d, fmt::format(R"({{
    "camera": {{"position": [0, 3, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov_y": 30}},
    "render": {{"width": 16, "height": 16, "max_depth": 1}},
    "materials": {{"floor": {{"albedo": [0.5, 0.5, 0.5]}}, "lamp": {{"albedo": [0, 0, 0], "emission": [5, 5, 5]}},
                  "card": {0}}},
    "objects": [{{"type": "quad", "origin": [-5, 0, -5], "edge_u": [0, 0, 10], "edge_v": [10, 0, 0], "material": "floor"}},
                {{"type": "quad", "origin": [-2, 4, -2], "edge_u": [4, 0, 0], "edge_v": [0, 0, 4], "material": "lamp"}},
                {{"type": "quad", "origin": [-3, 1, -3], "edge_u": [6, 0, 0], "edge_v": [0, 0, 6], "material": "card"}}]}})",
                                 card));
}

TEST(PathtracePbr, CutOutsPassCameraAndShadowRays) {
  // A card that is all hole (alpha 0.2 under a MASK cut-off of 0.5) hides nothing: the
  // floor is lit as without it.
  Scene open = card_scene("hole", R"({"type": "pbr", "base_color": [1, 1, 1, 0.2], "alpha_mode": "mask"})");
  Scene none = card_scene("nocard", R"({"albedo": [0, 0, 0]})");
  none.objects.pop_back();
  none.build_world();
  for (AccelKind k : {AccelKind::None, AccelKind::Octree, AccelKind::Bvh}) {
    double lit = region_stats(test::render(none, k, 32), 0, 0, 16, 16).mean;
    ASSERT_GT(lit, 0.1);
    EXPECT_NEAR(region_stats(test::render(open, k, 32), 0, 0, 16, 16).mean, lit, 1e-3 * lit) << accel_name(k);
  }
  // Opaque, the card hides the floor and the lamp (camera ray and shadow ray blocked).
  Scene solid = card_scene(
      "solid", R"({"type": "pbr", "base_color": [0, 0, 0, 1], "metallic": 0, "ior": 1, "alpha_mode": "mask"})");
  EXPECT_LT(region_stats(test::render(solid, AccelKind::Octree, 8), 0, 0, 16, 16).mean, 1e-6);
  // BLEND at alpha 0.5 lets half the light through on each pass: the floor behind a black
  // card shows a quarter (camera ray and shadow ray each pass half the time).
  Scene blend = card_scene(
      "blend", R"({"type": "pbr", "base_color": [0, 0, 0, 0.5], "metallic": 0, "ior": 1, "alpha_mode": "blend"})");
  double lit = region_stats(test::render(none, AccelKind::Octree, 256), 4, 4, 12, 12).mean;
  expect_converges(region_stats(test::render(blend, AccelKind::Octree, 256), 4, 4, 12, 12), 0.25 * lit, 0.03,
                   "blended card");
}

TEST(PathtracePbr, AcceleratorsRenderTheSameTexturedScene) {
  auto d = temp_dir("accels");
  write_texture(d / "t.png");
  write_env(d / "sky.pfm", 16, 8, [](int x, int y) { return vec3(0.2f + 0.1f * x, 0.5f, 0.1f * y); });
  Scene s = scene_in(d, R"({
    "camera": {"position": [0, 1, 4], "look_at": [0, 0, 0], "fov_y": 50},
    "render": {"width": 24, "height": 24, "max_depth": 4},
    "environment": {"file": "sky.pfm", "rotate_deg": 30},
    "materials": {"tex": {"type": "pbr", "base_color_texture": "t.png", "metallic": 0.3, "roughness": 0.4},
                  "metal": {"type": "pbr", "base_color": [0.9, 0.6, 0.3], "roughness": 0.2},
                  "glass": {"type": "pbr", "transmission": 1, "metallic": 0, "roughness": 0},
                  "card": {"type": "pbr", "base_color_texture": "t.png", "alpha_mode": "mask"}},
    "objects": [{"type": "quad", "origin": [-2, -1, -2], "edge_u": [0, 0, 4], "edge_v": [4, 0, 0], "material": "tex"},
                {"type": "sphere", "center": [-0.8, 0, 0], "radius": 0.6, "material": "metal"},
                {"type": "sphere", "center": [0.8, 0, 0], "radius": 0.6, "material": "glass"},
                {"type": "quad", "origin": [-1, -0.5, 1], "edge_u": [2, 0, 0], "edge_v": [0, 1, 0], "material": "card"}]})");
  Image none = test::render(s, AccelKind::None, 2), octree = test::render(s, AccelKind::Octree, 2),
        bvh = test::render(s, AccelKind::Bvh, 2);
  EXPECT_EQ(none.pixels, octree.pixels);
  EXPECT_EQ(none.pixels, bvh.pixels);
  double sum = 0.0;
  for (const vec3& p : none.pixels) sum += static_cast<double>(p.x + p.y + p.z);
  EXPECT_GT(sum, 0.0);
  EXPECT_TRUE(std::isfinite(sum));
}

// An emitting disc-like quad (a small square) at distance z in front of a pinhole or a lens
// focused at distance f; the image's count of partly covered pixels measures the blur.
Image lens_view(float z, float aperture, float focus) {
  Scene s = test::scene_from_json(fmt::format(R"({{
    "camera": {{"position": [0, 0, 0], "look_at": [0, 0, -1], "fov_y": 20, "aperture_radius": {1}, "focus_distance": {2}}},
    "render": {{"width": 32, "height": 32, "max_depth": 0}},
    "materials": {{"lamp": {{"albedo": [0, 0, 0], "emission": [1, 1, 1]}}}},
    "objects": [{{"type": "quad", "origin": [-0.1, -0.1, {0}], "edge_u": [0.2, 0, 0], "edge_v": [0, 0.2, 0], "material": "lamp"}}]}})",
                                              -z, aperture, focus));
  return test::render(s, AccelKind::Octree, 256);
}

int blurred_pixels(const Image& img) {
  int n = 0;
  for (const vec3& p : img.pixels) n += p.x > 0.02f && p.x < 0.98f ? 1 : 0;
  return n;
}

double total(const Image& img) {
  double t = 0.0;
  for (const vec3& p : img.pixels) t += static_cast<double>(p.x);
  return t;
}

// A white mirror (metallic 1, roughness 0: F = 1) facing the camera head-on in a uniform
// environment of radiance 1, its normal map tilting every normal by 60 degrees: the view's
// mirror image about such a normal points 120 degrees from the view, into the surface, and
// the path would end there (a black mirror). valid_reflection_normal turns the normal back
// until the reflection clears the surface, so the mirror shows the environment: 1.
TEST(PathtracePbr, SteepNormalMapsStillReflectAboveTheSurface) {
  auto d = temp_dir("steepnormal");
  write_env(d / "white.pfm", 16, 8, [](int, int) { return vec3(1.0f); });
  // Tangent space (sin 60, 0, cos 60) = (0.866, 0, 0.5) as a texel: (m + 1) / 2 in 8 bits.
  const std::uint8_t texel[4] = {238, 128, 191, 255};
  ASSERT_TRUE(stbi_write_png((d / "tilt.png").c_str(), 1, 1, 4, texel, 4));
  Scene s = scene_in(d, R"({
    "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov_y": 30},
    "render": {"width": 32, "height": 32, "max_depth": 2},
    "environment": {"file": "white.pfm"},
    "materials": {"mirror": {"type": "pbr", "base_color": [1, 1, 1], "metallic": 1, "roughness": 0,
                             "normal_texture": "tilt.png"}},
    "objects": [{"type": "quad", "origin": [-2, -2, 0], "edge_u": [4, 0, 0], "edge_v": [0, 4, 0], "material": "mirror"}]})");
  Image img = test::render(s, AccelKind::Octree, 4);
  const test::Stats mirror = region_stats(img, 8, 8, 24, 24);
  EXPECT_NEAR(mirror.mean, 1.0, 1e-3) << "the tilted mirror went dark";
}

TEST(PathtracePbr, ThinLensKeepsTheFocalPlaneSharpAndBlursTheRest) {
  Image pinhole = lens_view(2.0f, 0.0f, 2.0f), in_focus = lens_view(2.0f, 0.05f, 2.0f),
        out_of_focus = lens_view(2.0f, 0.05f, 1.0f);
  // In focus, the lens images the square as the pinhole does (its edges' pixels aside).
  EXPECT_LE(blurred_pixels(in_focus), blurred_pixels(pinhole) + 4);
  // Out of focus: the circle of confusion, 2 a |z - f| / z = 0.05 in the focal plane at
  // f = 1, spreads the square's edges over several pixels; the light's total stays.
  EXPECT_GT(blurred_pixels(out_of_focus), 2 * blurred_pixels(pinhole) + 16);
  EXPECT_NEAR(total(out_of_focus), total(pinhole), 0.03 * total(pinhole));
}

// DamagedHelmet's emissive factor is (1, 1, 1): without its emissive texture the whole
// helmet would glow white (what octrace once rendered). Lit by nothing else, only the
// texture's lit parts may glow, in its colours; its base colour texture colours the rest.
TEST(PathtracePbr, GltfHelmetGlowsOnlyWhereItsEmissiveTextureDoes) {
  test::asset("gltf/DamagedHelmet.glb");
  Scene s = test::scene_from_json(R"({
    "camera": {"position": [0, 0, 3.2], "look_at": [0, 0, 0], "fov_y": 38},
    "render": {"width": 48, "height": 48, "max_depth": 0},
    "objects": [{"type": "mesh", "file": "../assets/models/gltf/DamagedHelmet.glb"}]})");
  Image img = test::render(s, AccelKind::Octree, 4);
  int glowing = 0, coloured = 0;
  for (const vec3& p : img.pixels) {
    const float hi = std::max(p.x, std::max(p.y, p.z)), lo = std::min(p.x, std::min(p.y, p.z));
    glowing += hi > 0.02f ? 1 : 0;
    coloured += hi > 0.05f && hi - lo > 0.3f * hi ? 1 : 0;
  }
  const int pixels = 48 * 48;
  EXPECT_GT(glowing, pixels / 100) << "no emission at all";
  EXPECT_LT(glowing, pixels / 4) << "the emissive factor without its texture";
  EXPECT_GT(coloured, glowing / 4) << "the glow has the texture's colours";
}

}  // namespace
}  // namespace ot
