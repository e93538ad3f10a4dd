// shader_source.cpp: includes resolved once each, defines after #version, and driver
// messages mapped back to the file and line they came from.
#include <gtest/gtest.h>

#include "core/error.h"
#include "gpu/shader_source.h"

namespace ot::gpu {
namespace {

TEST(ShaderSource, ExpandsIncludesOnceWithDefinesAfterVersion) {
  ExpandedShader s = expand_shader("pathtrace.comp", {{"OT_ACCEL_OCTREE", "1"}, {"OT_OCTREE_STACK", "9"}});
  EXPECT_EQ(s.text.rfind("#version 430\n#define OT_ACCEL_OCTREE 1\n#define OT_OCTREE_STACK 9\n", 0), 0u);
  EXPECT_EQ(s.text.find("#include \""), std::string::npos);  // only C++'s <...> includes remain, in #ifdef __cplusplus
  EXPECT_EQ(s.files[0], "pathtrace.comp");
  int layouts = 0;
  for (const std::string& f : s.files) layouts += f == "layout.h";
  EXPECT_EQ(layouts, 1);
  EXPECT_NE(std::find(s.files.begin(), s.files.end(), "trace_octree.glsl"), s.files.end());
}

TEST(ShaderSource, MapsDriverMessagesToFiles) {
  ExpandedShader s = expand_shader("raycast.comp", {});
  std::size_t intersect = std::find(s.files.begin(), s.files.end(), "intersect.glsl") - s.files.begin();
  ASSERT_LT(intersect, s.files.size());
  std::string n = std::to_string(intersect);
  EXPECT_EQ(map_shader_log(n + ":12(5): error: `x' undeclared", s), "intersect.glsl:12: error: `x' undeclared");
  EXPECT_EQ(map_shader_log(n + "(12) : error C1008: undefined variable", s),
            "intersect.glsl:12 : error C1008: undefined variable");
  EXPECT_EQ(map_shader_log("ERROR: " + n + ":12: 'x' : undeclared identifier", s),
            "ERROR: intersect.glsl:12: 'x' : undeclared identifier");
}

TEST(ShaderSource, UnknownFileIsAnError) { EXPECT_THROW(shader_text("nope.glsl"), Error); }

}  // namespace
}  // namespace ot::gpu
