// The viewer's display pass (viewer/display.h) drawn into an offscreen framebuffer, and the
// renderer's object-id buffer against CPU picking: the screen shows what the PNG holds, the
// highlight marks the selected object, only traced rows are resolved again, and a click
// picks what the GPU traced.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "accel/ray_sets.h"
#include "gpu_fixture.h"
#include "viewer/display.h"
#include "viewer/picking.h"
#include "viewer_test_util.h"

namespace ot::viewer {
namespace {

// An RGBA8 colour attachment of w x h, bound as the draw framebuffer while alive.
class Target {
public:
  Target(int w, int h) : w_(w), h_(h) {
    glCreateTextures(GL_TEXTURE_2D, 1, &tex_);
    glTextureStorage2D(tex_, 1, GL_RGBA8, w, h);
    glCreateFramebuffers(1, &fbo_);
    glNamedFramebufferTexture(fbo_, GL_COLOR_ATTACHMENT0, tex_, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  }
  ~Target() {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &fbo_);
    glDeleteTextures(1, &tex_);
  }
  Target(const Target&) = delete;
  Target& operator=(const Target&) = delete;
  // RGB, top row first (as images are).
  std::vector<std::uint8_t> read() const {
    std::vector<std::uint8_t> rgba(static_cast<std::size_t>(w_) * h_ * 4), rgb;
    glFinish();
    glReadPixels(0, 0, w_, h_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    for (int y = h_ - 1; y >= 0; --y) {
      for (int x = 0; x < w_; ++x) {
        for (int k = 0; k < 3; ++k) rgb.push_back(rgba[(static_cast<std::size_t>(y) * w_ + x) * 4 + k]);
      }
    }
    return rgb;
  }

private:
  int w_, h_;
  GLuint tex_ = 0, fbo_ = 0;
};

struct Accumulation {
  std::vector<vec4> accum;  // rgb sum, count
  Image image;              // the mean
};

Accumulation random_accumulation(int w, int h, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> v(0.0f, 1.5f);
  std::uniform_int_distribution<int> n(1, 9);
  Accumulation a{{}, Image(w, h)};
  for (int i = 0; i < w * h; ++i) {
    const vec3 mean(v(rng), v(rng), v(rng));
    const float count = static_cast<float>(n(rng));
    a.accum.push_back(vec4(mean * count, count));
    a.image.pixels[i] = (mean * count) / count;  // as Renderer::image() divides
  }
  return a;
}

gpu::Buffer upload(const std::vector<vec4>& data) { return gpu::Buffer("test accumulation", data, test::gl().info()); }

// Resolves all of the image and presents it to the whole w x h target.
void show(Display& d, const gpu::Buffer& accum, const gpu::Buffer& ids, int w, int h, int vw, int vh,
          const DisplaySettings& s) {
  d.invalidate();
  d.resolve(accum, ids, w, h, 0, h, s);
  d.present(Viewport{0, 0, vw, vh});
  gpu::check_gl("display");
}

int max_difference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  int worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(int(a[i]) - int(b[i])));
  return worst;
}

TEST(ViewerDisplay, ShowsWhatThePngHolds) {
  test::gl();
  const int w = 37, h = 23;
  const Accumulation a = random_accumulation(w, h, 1);
  const gpu::Buffer accum = upload(a.accum), no_ids;
  Display display(test::gl().info());
  Target target(w, h);
  for (ToneMap curve : {ToneMap::Clamp, ToneMap::Aces, ToneMap::Reinhard}) {
    show(display, accum, no_ids, w, h, w, h, DisplaySettings{curve, 0.7f, OT_NO_OBJECT});
    // Rounding of pow on the GPU may move a value by one step of 255.
    EXPECT_LE(max_difference(target.read(), to_srgb8(a.image, curve, 0.7f)), 1) << tonemap_name(curve);
  }
}

TEST(ViewerDisplay, ScalesASmallerImageToTheViewport) {
  test::gl();
  // A 4 x 2 image with a dark left half and a bright right half, shown at 40 x 20.
  std::vector<vec4> accum(8);
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 4; ++x) accum[y * 4 + x] = x < 2 ? vec4(0.1f, 0.1f, 0.1f, 1.0f) : vec4(1.6f, 1.6f, 1.6f, 2.0f);
  }
  const gpu::Buffer buffer = upload(accum), no_ids;
  Display display(test::gl().info());
  Target target(40, 20);
  show(display, buffer, no_ids, 4, 2, 40, 20, DisplaySettings{});
  const std::vector<std::uint8_t> px = target.read();
  auto at = [&](int x, int y) { return px[(static_cast<std::size_t>(y) * 40 + x) * 3]; };
  const int dark = std::lround(255.0f * linear_to_srgb(0.1f)), bright = std::lround(255.0f * linear_to_srgb(0.8f));
  EXPECT_NEAR(at(2, 3), dark, 1);
  EXPECT_NEAR(at(37, 16), bright, 1);
  // Bilinear across the edge: monotone from dark to bright.
  for (int x = 1; x < 40; ++x) EXPECT_GE(at(x, 10), at(x - 1, 10));
  EXPECT_GT(at(20, 10), dark + 10);
  EXPECT_LT(at(19, 10), bright - 10);
}

TEST(ViewerDisplay, PixelsWithoutSamplesShowTheKeptImage) {
  test::gl();
  const int w = 16, h = 8;
  std::vector<vec4> old(w * h, vec4(0.5f, 0.0f, 0.0f, 1.0f)), fresh(w * h, vec4(0.0f));
  for (int i = 0; i < w * h / 2; ++i) fresh[i] = vec4(0.0f, 0.4f, 0.0f, 1.0f);  // the top half refilled
  const gpu::Buffer old_buffer = upload(old), fresh_buffer = upload(fresh), no_ids;
  Display display(test::gl().info());
  Target target(w, h);
  show(display, fresh_buffer, no_ids, w, h, w, h, DisplaySettings{});
  std::vector<std::uint8_t> px = target.read();
  EXPECT_EQ(px[(2 * w + 3) * 3 + 1], std::lround(255.0f * linear_to_srgb(0.4f)));
  EXPECT_EQ(px[(6 * w + 3) * 3 + 0], 0);  // nothing kept yet: black
  display.keep(old_buffer, w, h);
  EXPECT_TRUE(display.has_kept());
  show(display, fresh_buffer, no_ids, w, h, w, h, DisplaySettings{});
  px = target.read();
  EXPECT_EQ(px[(2 * w + 3) * 3 + 1], std::lround(255.0f * linear_to_srgb(0.4f)));  // new samples win
  EXPECT_EQ(px[(6 * w + 3) * 3 + 0], std::lround(255.0f * linear_to_srgb(0.5f)));  // the kept image elsewhere
  display.forget();
  EXPECT_FALSE(display.has_kept());
}

TEST(ViewerDisplay, HighlightsTheSelectedObject) {
  test::gl();
  const int w = 24, h = 16;
  std::vector<vec4> accum(w * h, vec4(0.2f, 0.2f, 0.2f, 1.0f));
  std::vector<std::uint32_t> ids(w * h, 0u);
  for (int y = 4; y < 12; ++y) {
    for (int x = 6; x < 18; ++x) ids[y * w + x] = 7u;  // object 7 covers a rectangle
  }
  accum[12 * w + 10] = vec4(0.0f);  // below it, a pixel without samples: its id is stale
  const gpu::Buffer buffer = upload(accum), id_buffer("test ids", ids, test::gl().info());
  Display display(test::gl().info());
  Target target(w, h);
  show(display, buffer, id_buffer, w, h, w, h, DisplaySettings{ToneMap::Clamp, 0.0f, 7u});
  const std::vector<std::uint8_t> px = target.read();
  auto rgb = [&](int x, int y) {
    const std::size_t i = (static_cast<std::size_t>(y) * w + x) * 3;
    return glm::ivec3(px[i], px[i + 1], px[i + 2]);
  };
  auto near = [](glm::ivec3 a, glm::ivec3 b) {
    return std::abs(a.x - b.x) <= 1 && std::abs(a.y - b.y) <= 1 && std::abs(a.z - b.z) <= 1;
  };
  const int grey = std::lround(255.0f * linear_to_srgb(0.2f));
  const glm::ivec3 outline(255, 140, 26);          // display_resolve.comp's highlight (1, 0.55, 0.1)
  EXPECT_TRUE(near(rgb(1, 1), glm::ivec3(grey)));  // outside: untouched
  EXPECT_TRUE(near(rgb(6, 8), outline));           // the object's border: the outline colour
  EXPECT_TRUE(near(rgb(17, 11), outline));
  EXPECT_TRUE(near(rgb(11, 4), outline));
  EXPECT_TRUE(near(rgb(9, 11), outline));
  EXPECT_FALSE(near(rgb(10, 11), outline));  // its neighbour below has no samples: no edge there
  const glm::ivec3 inside = rgb(12, 8);      // inside: tinted towards it
  EXPECT_GT(inside.x, grey + 20);
  EXPECT_LT(inside.z, grey);
  EXPECT_FALSE(near(inside, outline));
  show(display, buffer, id_buffer, w, h, w, h, DisplaySettings{ToneMap::Clamp, 0.0f, OT_NO_OBJECT});
  std::vector<std::uint8_t> plain = target.read();
  EXPECT_EQ(plain[(12 * w + 10) * 3], 0);  // no samples and nothing kept: black
  plain[(12 * w + 10) * 3] = plain[(12 * w + 10) * 3 + 1] = plain[(12 * w + 10) * 3 + 2] =
      static_cast<std::uint8_t>(grey);
  EXPECT_LE(max_difference(plain, std::vector<std::uint8_t>(px.size(), static_cast<std::uint8_t>(grey))), 1);
}

TEST(ViewerDisplay, ResolvesOnlyTracedRowsUntilSomethingElseChanges) {
  test::gl();
  const int w = 16, h = 12;
  std::vector<vec4> accum(w * h, vec4(0.2f, 0.2f, 0.2f, 1.0f));
  gpu::Buffer buffer = upload(accum);
  const gpu::Buffer no_ids;
  Display display(test::gl().info());
  Target target(w, h);
  const DisplaySettings plain{};
  display.resolve(buffer, no_ids, w, h, 0, 0, plain);  // the first resolve covers everything
  // New samples everywhere, but only rows 4..7 said to be traced: those and the row on
  // either side are resolved.
  for (vec4& a : accum) a = vec4(0.6f, 0.6f, 0.6f, 1.0f);
  buffer.upload(accum.data(), accum.size() * sizeof(vec4));
  display.resolve(buffer, no_ids, w, h, 4, 8, plain);
  display.present(Viewport{0, 0, w, h});
  std::vector<std::uint8_t> px = target.read();
  const int old_value = std::lround(255.0f * linear_to_srgb(0.2f)),
            new_value = std::lround(255.0f * linear_to_srgb(0.6f));
  for (int y = 0; y < h; ++y) {
    EXPECT_NEAR(px[(y * w + 5) * 3], y >= 3 && y < 9 ? new_value : old_value, 1) << "row " << y;
  }
  // Other settings resolve everything.
  display.resolve(buffer, no_ids, w, h, 0, 0, DisplaySettings{ToneMap::Clamp, 0.0f, 3u});
  display.present(Viewport{0, 0, w, h});
  px = target.read();
  for (int y = 0; y < h; ++y) EXPECT_NEAR(px[(y * w + 5) * 3], new_value, 1) << "row " << y;
  // So does a reset (invalidate), and keeping an image.
  for (vec4& a : accum) a = vec4(0.0f, 0.0f, 0.0f, 0.0f);
  buffer.upload(accum.data(), accum.size() * sizeof(vec4));
  display.invalidate();
  display.resolve(buffer, no_ids, w, h, 0, 0, DisplaySettings{ToneMap::Clamp, 0.0f, 3u});
  display.present(Viewport{0, 0, w, h});
  EXPECT_EQ(target.read()[(2 * w + 5) * 3], 0);
}

// The object-id buffer of the first pass holds, per pixel, the object its jittered camera
// ray hit; CPU picking of the same rays (make_primary_rays draws the same jitter) must
// agree: what the user clicks is what the GPU traced.
TEST(ViewerDisplay, GpuObjectIdsMatchCpuPicking) {
  test::gl();
  for (AccelKind kind : {AccelKind::None, AccelKind::Octree, AccelKind::Bvh}) {
    SCOPED_TRACE(std::string(accel_name(kind)));
    Scene s = test::spheres_scene();
    s.render.width = 48;
    s.render.height = 36;
    s.render.max_depth = 0;
    RendererOptions o;
    o.accel = kind;
    o.tile = 16;
    Renderer r(test::gl().info(), s, o);
    r.enable_object_ids(true);
    r.render_pass();
    std::vector<std::uint32_t> ids(48 * 36);
    r.object_id_buffer().download(ids.data(), ids.size() * sizeof(std::uint32_t));
    const std::vector<gpu::RayQuery> rays = make_primary_rays(s, r.gpu_scene(), 48, 36, s.render.seed);
    const CpuTracer tracer(r.gpu_scene(), r.accel_data());
    int mismatches = 0;
    std::set<std::uint32_t> seen;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const std::uint32_t cpu = pick(tracer, r.gpu_scene(), rays[i]).object;
      mismatches += cpu != ids[i];
      seen.insert(cpu);
    }
    EXPECT_EQ(seen, (std::set<std::uint32_t>{0u, 1u, 2u, OT_NO_OBJECT}));
    // Bit for bit on llvmpipe; other drivers may round an edge pixel differently.
    if (test::gl().info().renderer.find("llvmpipe") != std::string::npos) {
      EXPECT_EQ(mismatches, 0);
    } else {
      EXPECT_LE(mismatches, 3);
    }
  }
}

}  // namespace
}  // namespace ot::viewer
