// The environment light: environment.cpp's distributions through environment.glsl's C++
// compilation. Samples follow env_pdf (chi-square on sub-texel cells, constant maps and a
// map with one bright texel, rotated too), sample values equal env_eval / env_pdf, the
// pdf is positive exactly where radiance is, the direction convention and the rotation's
// sense hold, the shared HDRIs load, and bad input is an ot::Error naming the file.
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "scene/environment.h"
#include "scene/material_kernels.h"
#include "support/error_message.h"
#include "support/sphere_chi_square.h"

namespace ot {
namespace {

using glsl::EnvironmentKernel;
using glsl::vec2;
using glsl::vec3;

struct Env {
  EnvironmentMap map;
  EnvironmentKernel k;
  explicit Env(EnvironmentMap m) : map(std::move(m)) {
    k.env = map.params;
    k.env_data = map.data;
  }
};

Image constant_image(int w, int h, vec3 c) {
  Image image(w, h);
  for (vec3& p : image.pixels) p = c;
  return image;
}

// Chi-square of env_sample's directions in (u, v) of the map's frame, on cells of half a
// texel, against the integral of env_pdf over each cell (exact: pdf x sin(theta) is
// constant within a texel).
test::ChiSquareResult uv_chi_square(EnvironmentKernel& k, int samples) {
  const int nu = 2 * static_cast<int>(k.env.width), nv = 2 * static_cast<int>(k.env.height);
  std::vector<double> observed(nu * nv + 1, 0.0), expected(nu * nv + 1, 0.0);
  const double dt = M_PI / nv, dp = 2.0 * M_PI / nu;
  double sum = 0.0;
  for (int y = 0; y < nv; ++y) {
    for (int x = 0; x < nu; ++x) {
      vec2 uv((x + 0.5f) / nu, (y + 0.5f) / nv);
      vec3 d = k.env_map_to_world(k.env_uv_to_direction(uv));
      double sin_theta = std::sin(M_PI * double(uv.y));
      expected[y * nu + x] = double(k.env_pdf(d)) * sin_theta * dt * dp;
      sum += expected[y * nu + x];
    }
  }
  EXPECT_NEAR(sum, 1.0, 1e-3);
  expected[nu * nv] = std::max(0.0, 1.0 - sum);
  test::Uniforms u(21);
  for (int i = 0; i < samples; ++i) {
    EnvironmentKernel::EnvSample s = k.env_sample(u.next2());
    if (s.pdf <= 0.0f) {
      observed[nu * nv] += 1.0;
      continue;
    }
    vec2 uv = k.env_direction_to_uv(k.env_world_to_map(s.dir));
    int x = std::min(nu - 1, static_cast<int>(uv.x * nu)), y = std::min(nv - 1, static_cast<int>(uv.y * nv));
    observed[y * nu + x] += 1.0;
  }
  return test::pooled_chi_square(observed, expected, samples);
}

TEST(Environment, ConstantMapsAreSampledByTheirPdf) {
  for (auto [w, h] : {std::pair{64, 32}, std::pair{8, 4}, std::pair{1, 1}}) {
    Env e(build_environment(constant_image(w, h, vec3(0.5f)), 2.0f, 30.0f, "constant"));
    auto r = uv_chi_square(e.k, 200000);
    EXPECT_LT(r.chi2, r.critical) << w << "x" << h << " dof " << r.dof;
    EXPECT_FLOAT_EQ(e.k.env_eval(vec3(0.3f, 0.8f, -0.5f)).x, 1.0f);
  }
  // Over solid angle the constant map's density integrates to 1 (a sphere quadrature).
  Env e(build_environment(constant_image(64, 32, vec3(1.0f)), 1.0f, 0.0f, "constant"));
  auto r =
      test::sphere_chi_square([&](test::Uniforms& u) -> std::optional<vec3> { return e.k.env_sample(u.next2()).dir; },
                              [&](vec3 d) { return double(e.k.env_pdf(d)); }, 100000, 40, 80, 8);
  EXPECT_NEAR(r.density_integral, 1.0, 2e-3);
  EXPECT_LT(r.chi2, r.critical);
}

TEST(Environment, OneBrightTexelIsSampledByItsPdf) {
  Image image = constant_image(32, 16, vec3(0.01f));
  image.at(20, 5) = vec3(1000.0f, 500.0f, 100.0f);
  image.at(3, 15) = vec3(0.0f);  // a black texel near the bottom pole
  for (float rotate : {0.0f, 123.0f}) {
    Env e(build_environment(image, 1.0f, rotate, "bright"));
    auto r = uv_chi_square(e.k, 200000);
    EXPECT_LT(r.chi2, r.critical) << rotate << " dof " << r.dof;
  }
}

TEST(Environment, SampleValuesAreEvalAndPdf) {
  Image image = constant_image(40, 20, vec3(0.2f, 0.4f, 0.1f));
  image.at(7, 3) = vec3(50.0f);
  image.at(30, 12) = vec3(0.0f, 9.0f, 0.0f);
  Env e(build_environment(image, 2.5f, 37.0f, "values"));
  test::Uniforms u(2);
  const int n = 20000;
  int across_an_edge = 0;
  for (int i = 0; i < n; ++i) {
    EnvironmentKernel::EnvSample s = e.k.env_sample(u.next2());
    ASSERT_GT(s.pdf, 0.0f);
    EXPECT_NEAR(glm::length(s.dir), 1.0f, 1e-5f);
    if (s.radiance != e.k.env_eval(s.dir)) {
      ++across_an_edge;  // rounded into the neighbouring texel
      continue;
    }
    EXPECT_FLOAT_EQ(s.pdf, e.k.env_pdf(s.dir));
  }
  EXPECT_LT(across_an_edge, n / 1000);
}

TEST(Environment, PdfIsPositiveExactlyWhereRadianceIs) {
  Image image(24, 12);
  test::Uniforms u(5);
  for (vec3& p : image.pixels) p = u.next() < 0.5f ? vec3(0.0f) : vec3(u.next(), 0.0f, u.next());
  Env e(build_environment(image, 1.0f, 10.0f, "holes"));
  for (int i = 0; i < 50000; ++i) {
    vec3 d = e.k.sample_uniform_sphere(u.next2());
    bool lit = e.k.luminance(e.k.env_eval(d)) > 0.0f;
    EXPECT_EQ(lit, e.k.env_pdf(d) > 0.0f) << d.x << " " << d.y << " " << d.z;
  }
}

TEST(Environment, DirectionConventionAndRotation) {
  Image image = constant_image(64, 32, vec3(0.0f));
  image.at(32, 16) = vec3(1.0f, 0.0f, 0.0f);                             // the centre: seen along -z
  image.at(48, 16) = vec3(0.0f, 1.0f, 0.0f);                             // three quarters across: +x
  for (int x = 0; x < 64; ++x) image.at(x, 0) = vec3(0.0f, 0.0f, 1.0f);  // the top row: +y
  Env e(build_environment(image, 1.0f, 0.0f, "convention"));
  const float tilt = -0.02f;  // just below the horizon, inside row 16
  EXPECT_EQ(e.k.env_eval(glm::normalize(vec3(0.0f, tilt, -1.0f))), vec3(1.0f, 0.0f, 0.0f));
  EXPECT_EQ(e.k.env_eval(glm::normalize(vec3(1.0f, tilt, 0.01f))), vec3(0.0f, 1.0f, 0.0f));
  EXPECT_EQ(e.k.env_eval(vec3(0.0f, 1.0f, 0.0f)), vec3(0.0f, 0.0f, 1.0f));
  EXPECT_EQ(e.k.env_eval(glm::normalize(vec3(0.0f, tilt, 1.0f))), vec3(0.0f));  // behind: black
  // Turned 90 degrees counter-clockwise seen from above: -z goes to -x, +x to -z.
  Env r(build_environment(image, 1.0f, 90.0f, "rotated"));
  EXPECT_EQ(r.k.env_eval(glm::normalize(vec3(-1.0f, tilt, -0.01f))), vec3(1.0f, 0.0f, 0.0f));
  EXPECT_EQ(r.k.env_eval(glm::normalize(vec3(0.01f, tilt, -1.0f))), vec3(0.0f, 1.0f, 0.0f));
  // Sampling a map lit by the centre texel alone finds -z, and -x once rotated.
  Image dot = constant_image(64, 32, vec3(0.0f));
  dot.at(32, 16) = vec3(5.0f);
  test::Uniforms u(3);
  for (auto [deg, expect] : {std::pair{0.0f, vec3(0, 0, -1)}, std::pair{90.0f, vec3(-1, 0, 0)}}) {
    Env d(build_environment(dot, 1.0f, deg, "dot"));
    for (int i = 0; i < 100; ++i) EXPECT_GT(glm::dot(d.k.env_sample(u.next2()).dir, expect), 0.99f);
  }
}

TEST(Environment, SharedHdrisLoad) {
  const std::filesystem::path dir = std::filesystem::path(OCTRACE_ASSET_DIR) / "hdri";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << dir << " is missing: run scripts/get-assets.sh";
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::string ext = entry.path().extension().string();
    if (ext != ".hdr" && ext != ".exr") continue;
    Env e(load_environment(entry.path(), 1.0f, 0.0f));
    EXPECT_GT(e.map.params.width, 0u);
    EXPECT_GT(e.map.params.inv_integral, 0.0f) << entry.path();
    EXPECT_GT(e.map.bytes(), 12u * e.map.params.width * e.map.params.height);
    test::Uniforms u(4);
    for (int i = 0; i < 1000; ++i) {
      EnvironmentKernel::EnvSample s = e.k.env_sample(u.next2());
      ASSERT_GT(s.pdf, 0.0f) << entry.path();
      ASSERT_TRUE(std::isfinite(s.pdf) && finite(s.radiance)) << entry.path();
    }
    ++loaded;
  }
  EXPECT_GT(loaded, 0);
}

TEST(Environment, BadInputIsAnErrorNamingTheFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "octrace_environment_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path missing = dir / "missing.hdr";
  EXPECT_NE(test::error_message([&] { load_environment(missing); }).find(missing.string()), std::string::npos);
  for (const char* name : {"corrupt.hdr", "corrupt.exr"}) {
    std::filesystem::path file = dir / name;
    std::ofstream(file) << "#?RADIANCE\nthis is not an image\n";
    EXPECT_NE(test::error_message([&] { load_environment(file); }).find(file.string()), std::string::npos) << name;
  }
  std::string big = test::error_message(
      [] { build_environment(constant_image(512, 256, vec3(1.0f)), 1.0f, 0.0f, "big.exr", 1 << 20); });
  EXPECT_NE(big.find("big.exr"), std::string::npos);
  EXPECT_NE(big.find("limit"), std::string::npos);
  Image bad = constant_image(4, 2, vec3(1.0f));
  bad.at(1, 1).y = std::nanf("");
  EXPECT_NE(test::error_message([&] { build_environment(bad, 1.0f, 0.0f, "nan.hdr"); }).find("nan.hdr"),
            std::string::npos);
  EXPECT_NE(test::error_message([&] { build_environment(bad, 1.0f, 0.0f, "nan.hdr"); }).find("(1, 1)"),
            std::string::npos);
  EXPECT_NE(test::error_message([] { build_environment(Image(), 1.0f, 0.0f, "empty.hdr"); }).find("empty"),
            std::string::npos);
  EXPECT_NE(test::error_message([] {
              build_environment(constant_image(2, 1, vec3(1.0f)), -1.0f, 0.0f, "i.hdr");
            }).find("intensity"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

// A black map lights nothing and is never sampled.
TEST(Environment, NegativeTexelsAreBlack) {
  Image image = constant_image(4, 2, vec3(1.0f));
  image.at(2, 0) = vec3(-0.003f, 2.0f, -1.0f);
  Env e(build_environment(image, 1.0f, 0.0f, "ringing.exr"));
  EXPECT_EQ(e.k.env_eval(glm::normalize(vec3(0.5f, 0.5f, -0.5f))), vec3(0.0f, 2.0f, 0.0f));
}

TEST(Environment, BlackMapIsNeverSampled) {
  Env e(build_environment(constant_image(8, 4, vec3(0.0f)), 1.0f, 0.0f, "black"));
  EXPECT_EQ(e.k.env_sample(vec2(0.3f, 0.6f)).pdf, 0.0f);
  EXPECT_EQ(e.k.env_pdf(vec3(0.0f, 0.0f, -1.0f)), 0.0f);
  EXPECT_EQ(e.k.env_eval(vec3(0.0f, 0.0f, -1.0f)), vec3(0.0f));
}

}  // namespace
}  // namespace ot
