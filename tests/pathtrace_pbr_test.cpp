// The path tracer's material variants (pathtrace.comp with OT_PBR, OT_ALPHA and
// OT_ENVIRONMENT) and its thin lens against known answers: white furnaces inside a uniform
// environment (a Lambertian PBR sphere shows its albedo, a white metal 1 with the energy
// compensation), the environment's orientation and rotation, importance sampling of a
// one-texel sun against its exact irradiance, textured emission putting known texels where
// they belong, cut-outs that camera and shadow rays pass, the accelerators agreeing, and
// depth of field keeping the focal plane sharp.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <stb_image_write.h>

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
