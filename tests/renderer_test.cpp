// The path tracer against known answers, on whatever GPU EGL gives (llvmpipe in CI):
// furnaces whose radiance is exact, direct light from sphere and polygon lights against
// their analytic irradiance, a light seen in a mirror, a smooth mesh against the sphere it
// approximates, error falling as 1/sqrt(spp), determinism, accelerators agreeing, and the
// ray counters and NaN guard; the analytic answers under each sampler.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "gpu_fixture.h"
#include "support/test_scenes.h"

namespace ot {
namespace {

using test::region_stats;
using test::render;

std::string box_quads(const char* material) {
  // The cube [-1, 1]^3, every face's front (edge_u x edge_v) inside.
  return fmt::format(R"(
    {{"type": "quad", "origin": [-1, -1, -1], "edge_u": [0, 0, 2], "edge_v": [2, 0, 0], "material": "{0}"}},
    {{"type": "quad", "origin": [-1, 1, -1], "edge_u": [2, 0, 0], "edge_v": [0, 0, 2], "material": "{0}"}},
    {{"type": "quad", "origin": [-1, -1, -1], "edge_u": [0, 2, 0], "edge_v": [0, 0, 2], "material": "{0}"}},
    {{"type": "quad", "origin": [1, -1, -1], "edge_u": [0, 0, 2], "edge_v": [0, 2, 0], "material": "{0}"}},
    {{"type": "quad", "origin": [-1, -1, -1], "edge_u": [2, 0, 0], "edge_v": [0, 2, 0], "material": "{0}"}},
    {{"type": "quad", "origin": [-1, -1, 1], "edge_u": [0, 2, 0], "edge_v": [2, 0, 0], "material": "{0}"}})",
                     material);
}

Scene furnace_box(double albedo, double emission, int max_depth, int size, std::uint32_t seed = 0) {
  return test::scene_from_json(fmt::format(R"({{
    "camera": {{"position": [0, 0, 0.3], "look_at": [0.2, -0.1, -1], "fov_y": 70}},
    "render": {{"width": {2}, "height": {2}, "max_depth": {3}, "seed": {4}}},
    "materials": {{"wall": {{"albedo": [{0}, {0}, {0}], "emission": [{1}, {1}, {1}]}}}},
    "objects": [{5}]}})",
                                           albedo, emission, size, max_depth, seed, box_quads("wall")));
}

double furnace_answer(double albedo, double emission, int max_depth) {
  return emission * (1.0 - std::pow(albedo, max_depth + 1)) / (1.0 - albedo);
}

void expect_converges(const test::Stats& s, double exact, const char* what) {
  EXPECT_NEAR(s.mean, exact, 4.0 * s.standard_error + 1e-5 * exact)
      << what << ": mean " << s.mean << " +- " << s.standard_error << ", exact " << exact;
}

// The analytic tests run under each sampler: both must be unbiased.
class RenderWithEachSampler : public ::testing::TestWithParam<SamplerKind> {
protected:
  Image render(Scene& scene, AccelKind accel, int spp) { return test::render(scene, accel, spp, nullptr, GetParam()); }
};
INSTANTIATE_TEST_SUITE_P(Samplers, RenderWithEachSampler,
                         ::testing::Values(SamplerKind::Sobol, SamplerKind::Independent),
                         [](const auto& p) { return std::string(sampler_name(p.param)); });

TEST_P(RenderWithEachSampler, ClosedEmittingBoxConvergesToLeOverOneMinusRho) {
  for (auto [albedo, depth] : {std::pair{0.5, 8}, std::pair{0.8, 40}}) {
    Scene s = furnace_box(albedo, 1.0, depth, 32);
    Image img = render(s, AccelKind::Octree, 64);
    test::Stats st = region_stats(img, 0, 0, 32, 32);
    expect_converges(st, furnace_answer(albedo, 1.0, depth), "furnace");
    EXPECT_LT(st.standard_error, 0.01 * st.mean);
  }
}

TEST_P(RenderWithEachSampler, DepthZeroSeesOnlyEmission) {
  Scene s = furnace_box(0.9, 2.5, 0, 16);
  Image img = render(s, AccelKind::Bvh, 2);
  for (const vec3& p : img.pixels) EXPECT_EQ(p, vec3(2.5f));
}

Scene furnace_sphere(const char* material, int max_depth) {
  return test::scene_from_json(fmt::format(R"({{
    "camera": {{"position": [0, 0, 4], "look_at": [0, 0, 0], "fov_y": 40}},
    "render": {{"width": 32, "height": 32, "max_depth": {1}}},
    "background": [1, 1, 1],
    "materials": {{"diffuse": {{"albedo": [0.5, 0.5, 0.5]}}, "mirror": {{"type": "mirror", "albedo": [0.7, 0.7, 0.7]}},
                   "glass": {{"type": "glass", "ior": 1.5}}}},
    "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "{0}"}}]}})",
                                           material, max_depth));
}

TEST_P(RenderWithEachSampler, ConvexObjectsUnderUniformSky) {
  // A convex diffuse or mirror object sees only the sky: exactly albedo x sky.
  Scene d = furnace_sphere("diffuse", 3);
  Image img = render(d, AccelKind::Octree, 4);
  EXPECT_NEAR(region_stats(img, 12, 12, 20, 20).mean, 0.5, 1e-5);
  EXPECT_NEAR(region_stats(img, 0, 0, 2, 2).mean, 1.0, 1e-6);
  Scene m = furnace_sphere("mirror", 3);
  EXPECT_NEAR(region_stats(render(m, AccelKind::Bvh, 4), 12, 12, 20, 20).mean, 0.7, 1e-5);
}

TEST_P(RenderWithEachSampler, GlassConservesEnergyUnderUniformSky) {
  // Clear glass neither adds nor removes light: the sky seen through it is the sky.
  Scene g = furnace_sphere("glass", 64);
  Image img = render(g, AccelKind::Octree, 128);
  expect_converges(region_stats(img, 9, 9, 23, 23), 1.0, "glass furnace");
}

// Radiance of a diffuse plane (albedo rho) at a point p, lit by a light above: rho / pi x E.
// The view is narrow enough (0.02 degrees) that E varies by under 1e-6 across the image.
Scene plane_with_light(const std::string& light, vec3 target, int size, int spp_seed) {
  return test::scene_from_json(fmt::format(R"({{
    "camera": {{"position": [2.5, 2, 1.5], "look_at": [{0}, {1}, {2}], "fov_y": 0.02}},
    "render": {{"width": {3}, "height": {3}, "max_depth": 1, "seed": {4}}},
    "materials": {{"floor": {{"albedo": [0.6, 0.6, 0.6]}}, "lamp": {{"albedo": [0, 0, 0], "emission": [4, 4, 4]}}}},
    "objects": [{{"type": "quad", "origin": [-50, 0, -50], "edge_u": [0, 0, 100], "edge_v": [100, 0, 0], "material": "floor"}},
                {5}]}})",
                                           target.x, target.y, target.z, size, spp_seed, light));
}

TEST_P(RenderWithEachSampler, SphereLightMatchesAnalyticIrradiance) {
  // E = pi Le sin^2(alpha) straight below a sphere: L = rho Le (r / h)^2.
  Scene s = plane_with_light(R"({"type": "sphere", "center": [0, 1.2, 0], "radius": 0.25, "material": "lamp"})",
                             vec3(0.0f), 8, 1);
  Image img = render(s, AccelKind::Octree, 512);
  expect_converges(region_stats(img, 0, 0, 8, 8), 0.6 * 4.0 * (0.25 / 1.2) * (0.25 / 1.2), "sphere light");
}

// Lambert's formula: irradiance at p (normal n) from a polygon of radiance le.
double polygon_irradiance(glm::dvec3 p, glm::dvec3 n, const std::vector<glm::dvec3>& poly, double le) {
  double sum = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    glm::dvec3 a = glm::normalize(poly[i] - p), b = glm::normalize(poly[(i + 1) % poly.size()] - p);
    sum += std::acos(glm::clamp(glm::dot(a, b), -1.0, 1.0)) * glm::dot(n, glm::normalize(glm::cross(a, b)));
  }
  return 0.5 * le * std::abs(sum);
}

TEST_P(RenderWithEachSampler, TriangleAndQuadLightsMatchLambertsFormula) {
  const glm::dvec3 target(0.15, 0.0, 0.05);
  const std::vector<glm::dvec3> tri{{-0.3, 1.0, -0.2}, {0.1, 1.0, 0.5}, {0.4, 1.0, -0.3}};  // faces down
  const std::string tri_light = R"({"type": "mesh", "file": "../tests/data/light_triangle.obj", "material": "lamp"})";
  Scene t = plane_with_light(tri_light, vec3(target), 8, 2);
  double exact_t = 0.6 / M_PI * polygon_irradiance(target, {0, 1, 0}, tri, 4.0);
  expect_converges(region_stats(render(t, AccelKind::Bvh, 512), 0, 0, 8, 8), exact_t, "triangle light");

  const std::vector<glm::dvec3> quad{{-0.2, 0.8, -0.3}, {-0.2, 0.8, 0.3}, {0.3, 0.8, 0.3}, {0.3, 0.8, -0.3}};
  Scene q = plane_with_light(
      R"({"type": "quad", "origin": [-0.2, 0.8, -0.3], "edge_u": [0.5, 0, 0], "edge_v": [0, 0, 0.6], "material": "lamp"})",
      vec3(target), 8, 3);
  double exact_q = 0.6 / M_PI * polygon_irradiance(target, {0, 1, 0}, quad, 4.0);
  expect_converges(region_stats(render(q, AccelKind::Octree, 512), 0, 0, 8, 8), exact_q, "quad light");
}

// Just below a large light, directions are drawn by the solid angle each of its
// triangles subtends (Arvo): the estimate stays exact, and its noise per sample stays low.
// With the independent sampler the spread of one sample is 0.40 of the mean; drawn by
// area (with MIS against the cosine) it was 0.98.
TEST_P(RenderWithEachSampler, ACloseLargeLightIsSampledBySolidAngle) {
  const glm::dvec3 target(0.05, 0.0, -0.05);  // under a corner, where the camera sees it
  const std::vector<glm::dvec3> quad{{-1, 0.1, -1}, {-1, 0.1, 0}, {0.1, 0.1, 0}, {0.1, 0.1, -1}};
  Scene q = plane_with_light(
      R"({"type": "quad", "origin": [-1, 0.1, -1], "edge_u": [1.1, 0, 0], "edge_v": [0, 0, 1], "material": "lamp"})",
      vec3(target), 8, 5);
  const int spp = 64;
  test::Stats st = region_stats(render(q, AccelKind::Octree, spp), 0, 0, 8, 8);
  expect_converges(st, 0.6 / M_PI * polygon_irradiance(target, {0, 1, 0}, quad, 4.0), "close quad light");
  const double spread_per_sample = st.standard_error * 8.0 * std::sqrt(double(spp)) / st.mean;
  if (GetParam() == SamplerKind::Independent) {
    EXPECT_LT(spread_per_sample, 0.6);
  }
}

TEST_P(RenderWithEachSampler, LightsEmitFromTheirFrontOnly) {
  // The same quad turned up (edges swapped): the floor below gets nothing.
  Scene q = plane_with_light(
      R"({"type": "quad", "origin": [-0.2, 0.8, -0.3], "edge_u": [0, 0, 0.6], "edge_v": [0.5, 0, 0], "material": "lamp"})",
      vec3(0.0f), 4, 4);
  EXPECT_EQ(region_stats(render(q, AccelKind::Octree, 16), 0, 0, 4, 4).mean, 0.0);
}

TEST_P(RenderWithEachSampler, AMirrorShowsALightAtFullWeight) {
  // A light seen in a mirror floor. A mirror takes no light samples, so the path through it
  // is the only one to find the light and counts in full (no MIS weight): albedo x Le.
  Scene s = test::scene_from_json(R"({
    "camera": {"position": [2.5, 2, 1.5], "look_at": [0, 0, 0], "fov_y": 0.02},
    "render": {"width": 4, "height": 4, "max_depth": 2},
    "materials": {"mirror": {"type": "mirror", "albedo": [0.7, 0.7, 0.7]},
                  "lamp": {"albedo": [0, 0, 0], "emission": [4, 4, 4]}},
    "objects": [{"type": "quad", "origin": [-50, 0, -50], "edge_u": [0, 0, 100], "edge_v": [100, 0, 0], "material": "mirror"},
                {"type": "quad", "origin": [-1.3, 0.8, -0.9], "edge_u": [0.6, 0, 0], "edge_v": [0, 0, 0.6], "material": "lamp"}]})");
  EXPECT_NEAR(region_stats(render(s, AccelKind::Octree, 4), 0, 0, 4, 4).mean, 0.7 * 4.0, 1e-5);
}

// A UV sphere of radius 1 about the origin (32 rings of 64 segments), written as OBJ with
// the exact sphere's normal at each vertex, or with no normals (flat shading).
std::string write_uv_sphere(bool normals) {
  std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / (normals ? "smooth.obj" : "flat.obj");
  std::ofstream f(path);
  const int rings = 32, segments = 64;
  for (int i = 0; i <= rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      double theta = M_PI * i / rings, phi = 2.0 * M_PI * j / segments;
      glm::dvec3 v(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
      f << fmt::format("v {} {} {}\n", v.x, v.y, v.z);
      if (normals) f << fmt::format("vn {} {} {}\n", v.x, v.y, v.z);
    }
  }
  auto corner = [&](int i, int j) {
    int k = i * segments + j % segments + 1;
    return normals ? fmt::format(" {0}//{0}", k) : fmt::format(" {}", k);
  };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {  // the quad a b d c, less the triangle a pole collapses
      if (i > 0) f << "f" << corner(i, j) << corner(i + 1, j + 1) << corner(i, j + 1) << "\n";
      if (i + 1 < rings) f << "f" << corner(i, j) << corner(i + 1, j) << corner(i + 1, j + 1) << "\n";
    }
  }
  return path.string();
}

// The sphere lit by a small sphere light, seen from `camera` (JSON), as the analytic sphere
// or as a mesh file.
Image lit_sphere(const std::string& camera, const std::string& light_center, const std::string& mesh_file) {
  std::string sphere = mesh_file.empty()
                           ? R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "white"})"
                           : fmt::format(R"({{"type": "mesh", "file": "{}", "material": "white"}})", mesh_file);
  Scene s = test::scene_from_json(fmt::format(R"({{
    "camera": {0}, "render": {{"width": 48, "height": 48, "max_depth": 1}},
    "materials": {{"white": {{"albedo": [0.8, 0.8, 0.8]}}, "lamp": {{"albedo": [0, 0, 0], "emission": [30, 30, 30]}}}},
    "objects": [{1}, {{"type": "sphere", "center": {2}, "radius": 0.1, "material": "lamp"}}]}})",
                                              camera, sphere, light_center));
  return render(s, AccelKind::Octree, 16);
}

double mean_abs_difference(const Image& a, const Image& b, int x0, int y0, int x1, int y1) {
  double sum = 0.0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      vec3 d = glm::abs(a.at(x, y) - b.at(x, y));
      sum += (double(d.x) + double(d.y) + double(d.z)) / 3.0;
    }
  }
  return sum / ((x1 - x0) * (y1 - y0));
}

TEST(Render, InterpolatedNormalsShadeAMeshLikeTheSphereItApproximates) {
  // Vertex normals interpolated over each triangle shade the mesh close to the exact
  // sphere; faceted normals do not. From inside the sphere the mesh's normals point away
  // from the rays and must be turned to them. The same seed gives both renders the same
  // samples, so the differences are the normals'.
  const std::string smooth = write_uv_sphere(true), flat = write_uv_sphere(false);
  struct View {
    const char *name, *camera, *light;
    int x0, x1;
  };
  for (View v :
       {View{"outside", R"({"position": [0, 0, 4], "look_at": [0, 0, 0], "fov_y": 30})", "[1.6, 1.2, 1.4]", 10, 38},
        View{"inside", R"({"position": [0, 0, 0.2], "look_at": [0, 0, -1], "fov_y": 60})", "[0.4, 0.5, 0.3]", 0, 48}}) {
    Image exact = lit_sphere(v.camera, v.light, "");
    double smooth_error = mean_abs_difference(lit_sphere(v.camera, v.light, smooth), exact, v.x0, v.x0, v.x1, v.x1);
    double flat_error = mean_abs_difference(lit_sphere(v.camera, v.light, flat), exact, v.x0, v.x0, v.x1, v.x1);
    double signal = region_stats(exact, v.x0, v.x0, v.x1, v.x1).mean;
    EXPECT_GT(flat_error, 0.005 * signal) << v.name << ": the facets should show";
    EXPECT_LT(smooth_error, 0.3 * flat_error) << v.name << ": smooth " << smooth_error << ", flat " << flat_error;
  }
}

TEST_P(RenderWithEachSampler, ErrorFallsAsOneOverSqrtSppOrFaster) {
  const double exact = furnace_answer(0.5, 1.0, 2);
  auto rmse = [&](int spp, std::uint32_t seed) {
    Scene s = furnace_box(0.5, 1.0, 2, 48, seed);
    Image img = render(s, AccelKind::Octree, spp);
    double sum = 0.0;
    for (const vec3& p : img.pixels) sum += (static_cast<double>(p.x) - exact) * (static_cast<double>(p.x) - exact);
    return std::sqrt(sum / img.pixels.size());
  };
  // Independent samples: 16x the samples quarter the error. Stratified (0,2)-nets do
  // better on this smooth integrand of few dimensions (two bounces, no roulette: 5.8x on
  // llvmpipe; with six bounces the padded dimensions bring it down to 4.8x).
  double ratio = rmse(4, 1) / rmse(64, 2);
  EXPECT_GT(ratio, 3.4) << "16x the samples should at least quarter the error";
  if (GetParam() == SamplerKind::Independent) {
    EXPECT_LT(ratio, 4.7) << "16x the samples should quarter the error";
  } else {
    EXPECT_GT(ratio, 4.7) << "the nets should beat 1/sqrt(spp)";
  }
}

TEST_P(RenderWithEachSampler, SameSeedSameImageBitForBit) {
  Scene a = load_scene(std::string(OCTRACE_SCENE_DIR) + "/cornell-bunny.json");
  a.render.width = a.render.height = 24;
  Image first = render(a, AccelKind::Octree, 3), second = render(a, AccelKind::Octree, 3);
  EXPECT_EQ(first.pixels, second.pixels);
  a.render.seed = 99;
  EXPECT_NE(render(a, AccelKind::Octree, 3).pixels, first.pixels);
}

TEST(Render, AcceleratorsRenderTheSameImage) {
  Scene s = load_scene(std::string(OCTRACE_SCENE_DIR) + "/cornell-bunny.json");
  s.render.width = s.render.height = 24;
  Image none = render(s, AccelKind::None, 2), octree = render(s, AccelKind::Octree, 2),
        bvh = render(s, AccelKind::Bvh, 2);
  EXPECT_EQ(none.pixels, octree.pixels);
  EXPECT_EQ(none.pixels, bvh.pixels);
}

// The accumulation of two passes of the bunny with accelerator `kind`, kernel variant as
// `texel_fetch` and `specialize` ask (the bunny has no spheres, so specialising applies).
std::vector<vec4> two_passes(Scene& s, AccelKind kind, bool texel_fetch, bool specialize) {
  RendererOptions options;
  options.accel = kind;
  options.texel_fetch = texel_fetch;
  options.specialize = specialize;
  Renderer r(test::gl().info(), s, options);
  EXPECT_EQ(r.texel_fetch(), texel_fetch) << accel_name(kind);
  EXPECT_EQ(r.sphere_free(), specialize) << accel_name(kind);
  for (int i = 0; i < 2; ++i) r.render_pass();
  return r.accumulation();
}

// The kernels read the traversal's data through buffer textures or storage buffers, and a
// scene without spheres gets kernels without sphere code (SceneBuffers, OT_NO_SPHERES);
// specialised kernels hold the octree's root list (the box's five walls here) as constants
// (OT_ROOT_LIST), the others read it from the parameter block. Each variant reads the same
// bytes and does the same arithmetic, so every accelerator's picture is the same bit for
// bit. A scene with spheres keeps the sphere code.
TEST(Render, KernelVariantsRenderTheSameImage) {
  Scene s = load_scene(std::string(OCTRACE_SCENE_DIR) + "/cornell-bunny.json");
  s.render.width = s.render.height = 24;
  for (AccelKind kind : {AccelKind::None, AccelKind::Octree, AccelKind::Bvh}) {
    std::vector<vec4> texel_specialized = two_passes(s, kind, true, true);
    ASSERT_EQ(texel_specialized.size(), 24u * 24u);
    EXPECT_EQ(two_passes(s, kind, false, true), texel_specialized) << accel_name(kind) << ": storage reads";
    EXPECT_EQ(two_passes(s, kind, true, false), texel_specialized) << accel_name(kind) << ": sphere code kept";
  }
  Scene spheres = furnace_sphere("diffuse", 3);
  EXPECT_FALSE(Renderer(test::gl().info(), spheres, RendererOptions{}).sphere_free());
}

// A pass of several samples per pixel regenerates paths (a lane whose path ends starts its
// next sample) and adds the samples in sample order: the accumulation is the same bits
// however the samples are split into passes. With adaptive sampling a pass holds one.
TEST(Render, SamplesPerPassDoNotChangeTheImage) {
  for (const char* name : {"cornell-bunny.json", "smallpt.json"}) {
    Scene s = load_scene(std::string(OCTRACE_SCENE_DIR) + "/" + name);
    s.render.width = 24;
    s.render.height = 16;
    auto accumulate = [&](const std::vector<int>& split) {
      Renderer r(test::gl().info(), s, RendererOptions{});
      for (int k : split) {
        r.set_pass_samples(k);
        EXPECT_EQ(r.pass_samples(), k);
        r.render_pass();
      }
      EXPECT_EQ(r.samples(), 12);
      EXPECT_EQ(r.counters().bad_samples, 0u);
      return r.accumulation();
    };
    std::vector<vec4> one = accumulate(std::vector<int>(12, 1));
    EXPECT_EQ(accumulate({12}), one) << name;
    EXPECT_EQ(accumulate({5, 7}), one) << name;
    EXPECT_EQ(one[0].w, 12.0f);
  }
}

// With adaptive sampling a pass ends at the next test (after min_spp samples, then every
// 16), so passes of several samples test the pixels at the same counts as passes of one:
// the same sums, even-sample sums and converged pixels, bit for bit.
TEST(Render, AdaptivePassesOfSeveralSamplesStopAtEachTest) {
  Scene s = load_scene(std::string(OCTRACE_SCENE_DIR) + "/cornell-bunny.json");
  s.render.width = 24;
  s.render.height = 16;
  AdaptiveSampling a;
  a.threshold = 0.05f;
  a.min_spp = 4;
  struct Result {
    std::vector<vec4> accum, half;
    std::vector<std::uint8_t> converged;
    std::vector<int> passes;
  };
  auto render = [&](int per_pass) {
    Renderer r(test::gl().info(), s, RendererOptions{});
    r.set_adaptive(a);
    r.set_pass_samples(per_pass);
    Result out;
    while (r.samples() < 44) {
      out.passes.push_back(r.pass_samples());
      r.render_pass();
    }
    out.accum = r.accumulation();
    out.half = r.half_accumulation();
    out.converged = r.converged_flags();
    return out;
  };
  const Result one = render(1), eight = render(8);
  EXPECT_EQ(eight.passes, (std::vector<int>{4, 8, 8, 8, 8, 8}));
  EXPECT_EQ(eight.accum, one.accum);
  EXPECT_EQ(eight.half, one.half);
  EXPECT_EQ(eight.converged, one.converged);
  EXPECT_GT(std::count(one.converged.begin(), one.converged.end(), 1), 0);  // some pixels stopped
}

// A pass stopped midway is taken back (Renderer::keep_pass_start): the accumulation,
// samples and ray counts are those of the passes before it, and the passes after it give
// the same bits as if it had never begun.
TEST(Render, AnAbandonedPassLeavesThePassesBefore) {
  Scene s = load_scene(std::string(OCTRACE_SCENE_DIR) + "/cornell-bunny.json");
  s.render.width = 40;
  s.render.height = 30;
  RendererOptions options;
  options.tile = 16;  // 6 tiles a pass
  Renderer r(test::gl().info(), s, options), plain(test::gl().info(), s, options);
  r.keep_pass_start(true);
  EXPECT_FALSE(r.abandon_pass());  // nothing begun
  for (Renderer* x : {&r, &plain}) x->render_pass();
  const std::vector<vec4> one = r.accumulation();
  const RenderCounters counted = r.counters();
  r.set_pass_samples(3);
  EXPECT_FALSE(r.render_tiles(2));
  EXPECT_TRUE(r.abandon_pass());
  EXPECT_EQ(r.samples(), 1);
  EXPECT_EQ(r.next_tile(), 0);
  EXPECT_EQ(r.accumulation(), one);
  EXPECT_EQ(r.counters().rays, counted.rays);
  r.render_pass();
  plain.set_pass_samples(3);
  plain.render_pass();
  EXPECT_EQ(r.samples(), 4);
  EXPECT_EQ(r.accumulation(), plain.accumulation());
  EXPECT_EQ(r.counters().rays, plain.counters().rays);
}

// Tiles of any edge cover every pixel once, their work groups in the shader's spread order
// (render/group_order.h): the accumulation is the same bits with one dispatch of many rows
// of work groups, with dispatches of three rows and with dispatches of one.
TEST(Render, TileEdgesDoNotChangeTheImage) {
  Scene s = load_scene(std::string(OCTRACE_SCENE_DIR) + "/cornell-bunny.json");
  s.render.width = 61;
  s.render.height = 45;
  auto accumulate = [&](int tile) {
    RendererOptions options;
    options.tile = tile;
    Renderer r(test::gl().info(), s, options);
    r.set_pass_samples(2);
    r.render_pass();
    return r.accumulation();
  };
  const std::vector<vec4> whole = accumulate(256);
  EXPECT_TRUE(std::all_of(whole.begin(), whole.end(), [](const vec4& p) { return p.w == 2.0f; }));
  EXPECT_EQ(accumulate(24), whole);
  EXPECT_EQ(accumulate(8), whole);
}

// An octree of one leaf (smallpt's box: 15 primitives) is traced by brute force's kernels
// when specialising, by the octree's walk when not; both test every primitive, so the
// pictures are the same bit for bit. The bunny's octree keeps its walk.
TEST(Render, OctreeOfOneLeafRunsTheBruteForceKernels) {
  Scene s = load_scene(std::string(OCTRACE_SCENE_DIR) + "/smallpt.json");
  s.render.width = 32;
  s.render.height = 24;
  auto passes = [&](bool specialize, AccelKind traversal) {
    RendererOptions options;
    options.specialize = specialize;
    Renderer r(test::gl().info(), s, options);
    EXPECT_EQ(r.accel_stats().nodes, 1u);
    EXPECT_EQ(r.traversal(), traversal) << specialize;
    for (int i = 0; i < 2; ++i) r.render_pass();
    return r.accumulation();
  };
  std::vector<vec4> brute = passes(true, AccelKind::None);
  EXPECT_EQ(passes(false, AccelKind::Octree), brute);
  Scene bunny = load_scene(std::string(OCTRACE_SCENE_DIR) + "/cornell-bunny.json");
  EXPECT_EQ(Renderer(test::gl().info(), bunny, RendererOptions{}).traversal(), AccelKind::Octree);
}

// Moving an object rebuilds the accelerator in place; the picture must be the one a fresh
// renderer of the moved scene makes. With the floor 2,000 units down only the floor and
// the ceiling span half the scene's box; with it 2,000 units back instead, only the back
// wall does. The trees have the same height, but the octree's root list changes, so the
// kernels, which hold the list as constants, must be compiled anew (kept, they would miss
// the back wall).
TEST(Render, MovingAnObjectRendersAsAFreshRendererOfTheMovedScene) {
  for (AccelKind kind : {AccelKind::Octree, AccelKind::Bvh}) {
    Scene s = load_scene(std::string(OCTRACE_SCENE_DIR) + "/cornell-bunny.json");
    s.render.width = s.render.height = 24;
    Transform t = s.objects[0].transform;
    t.translate.y -= 2000.0f;
    s.set_transform(0, t);
    RendererOptions options;
    options.accel = kind;
    Renderer moved(test::gl().info(), s, options);
    moved.render_pass();
    const std::vector<std::uint32_t> before = moved.accel_data().root_list;
    const std::uint32_t height = moved.accel_stats().height;
    t.translate += vec3(0.0f, 2000.0f, 2000.0f);
    s.set_transform(0, t);
    moved.object_moved(0);
    if (kind == AccelKind::Octree) {
      EXPECT_EQ(before, (std::vector<std::uint32_t>{0, 1, 2, 3}));
      EXPECT_EQ(moved.accel_data().root_list, (std::vector<std::uint32_t>{4, 5}));
      EXPECT_EQ(moved.accel_stats().height, height);
    }
    for (int i = 0; i < 2; ++i) moved.render_pass();
    Renderer fresh(test::gl().info(), s, options);
    for (int i = 0; i < 2; ++i) fresh.render_pass();
    EXPECT_EQ(moved.accumulation(), fresh.accumulation()) << accel_name(kind);
  }
}

TEST(Render, CountersCountEveryRay) {
  RenderCounters c;
  Scene zero = furnace_box(0.5, 1.0, 0, 16);
  render(zero, AccelKind::Octree, 3, &c);
  EXPECT_EQ(c.rays, 16u * 16u * 3u);  // camera rays only, all hit the closed box
  EXPECT_EQ(c.rays_hit, c.rays);
  Scene one = furnace_box(0.5, 1.0, 1, 16);
  render(one, AccelKind::Octree, 3, &c);
  // Camera + bounce ray always, a shadow ray unless the light sample lies in the surface's own plane.
  EXPECT_GE(c.rays, 2u * 16u * 16u * 3u);
  EXPECT_LE(c.rays, 3u * 16u * 16u * 3u);
  EXPECT_EQ(c.rays_hit, c.rays);
  EXPECT_EQ(c.bad_samples, 0u);
}

TEST(Render, NonFiniteSamplesAreDroppedAndCounted) {
  Scene s = furnace_box(0.5, 1.0, 2, 16);
  s.materials[0].emission = vec3(std::numeric_limits<float>::infinity());
  RenderCounters c;
  Image img = render(s, AccelKind::Octree, 2, &c);
  EXPECT_EQ(c.bad_samples, 16u * 16u * 2u);
  for (const vec3& p : img.pixels) EXPECT_TRUE(finite(p));
}

}  // namespace
}  // namespace ot
