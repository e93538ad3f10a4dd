// scene_json.cpp: the scene format as the README gives it, and its errors (file, line, field).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "image/image.h"
#include "support/error_message.h"
#include "support/test_scenes.h"

namespace ot {
namespace {

const char* kFull = R"({
  "camera": {"position": [1, 2, 3], "look_at": [0, 0, 0], "up": [0, 0, 1], "fov_y": 45, "near_clip": 0.5},
  "render": {"width": 320, "height": 240, "spp": 16, "max_depth": 3, "seed": 7},
  "background": [0.1, 0.2, 0.3],
  // comments are allowed
  "materials": {
    "white": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]},
    "lamp": {"type": "diffuse", "albedo": [0, 0, 0], "emission": [5, 5, 5]},
    "chrome": {"type": "mirror", "albedo": [0.9, 0.9, 0.9]},
    "water": {"type": "glass", "ior": 1.33}
  },
  "objects": [
    {"type": "sphere", "center": [0, 1, 0], "radius": 0.5, "material": "chrome"},
    {"type": "quad", "origin": [-1, 0, -1], "edge_u": [2, 0, 0], "edge_v": [0, 0, 2], "material": "white"},
    {"type": "mesh", "file": "../assets/models/bunny/bunny_336.obj", "material": "water",
     "transform": {"scale": 2, "rotate_deg": [0, 90, 0], "translate": [0, 1, 0]}}
  ]
})";

TEST(SceneJson, ParsesEveryField) {
  test::asset("bunny/bunny_336.obj");
  Scene s = test::scene_from_json(kFull);
  EXPECT_EQ(s.camera.position, vec3(1, 2, 3));
  EXPECT_EQ(s.camera.up, vec3(0, 0, 1));
  EXPECT_FLOAT_EQ(s.camera.fov_y, 45.0f);
  EXPECT_FLOAT_EQ(s.camera.near_clip, 0.5f);
  EXPECT_EQ(s.render.width, 320);
  EXPECT_EQ(s.render.height, 240);
  EXPECT_EQ(s.render.spp, 16);
  EXPECT_EQ(s.render.max_depth, 3);
  EXPECT_EQ(s.render.seed, 7u);
  EXPECT_EQ(s.background, vec3(0.1f, 0.2f, 0.3f));
  ASSERT_EQ(s.materials.size(), 4u);
  EXPECT_EQ(s.materials[3].type, MaterialType::Glass);
  EXPECT_FLOAT_EQ(s.materials[3].ior, 1.33f);
  EXPECT_EQ(s.materials[3].albedo, vec3(1.0f));  // glass defaults to no tint
  EXPECT_TRUE(s.materials[1].emissive());
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.spheres().size(), 1u);
  EXPECT_EQ(s.triangles().size(), 2u + 336u);
  EXPECT_EQ(s.objects[2].transform.scale, vec3(2.0f));
}

TEST(SceneJson, Defaults) {
  Scene s = test::scene_from_json(R"({"camera": {"position": [0, 0, 1], "look_at": [0, 0, 0]}})");
  EXPECT_EQ(s.camera.up, vec3(0, 1, 0));
  EXPECT_FLOAT_EQ(s.camera.fov_y, 39.3f);
  EXPECT_EQ(s.render.width, 600);
  EXPECT_EQ(s.render.height, 600);
  EXPECT_EQ(s.render.max_depth, 8);
  EXPECT_EQ(s.background, vec3(0.0f));
  EXPECT_TRUE(s.objects.empty());
}

// The message of the error parsing `json` throws.
std::string error_of(const std::string& json) {
  try {
    test::scene_from_json(json);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

const std::string kCam = R"("camera": {"position": [0, 0, 1], "look_at": [0, 0, 0]})";

TEST(SceneJson, SyntaxErrorNamesTheLine) {
  std::string msg = error_of("{\n  \"camera\": {\n    \"position\": [0, 0, 1],\n    \"look_at\": [0, 0 0]\n  }\n}");
  EXPECT_NE(msg.find("inline-test.json:4:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("invalid JSON"), std::string::npos) << msg;
}

TEST(SceneJson, UnknownFieldNamesLineAndPath) {
  std::string msg = error_of("{" + kCam + ",\n \"render\": {\"width\": 10,\n \"sppp\": 4}}");
  EXPECT_NE(msg.find("inline-test.json:3: render.sppp: unknown field"), std::string::npos) << msg;
}

// Every object of the format refuses a field it does not know, with the field's path:
// camera, render, a material, each object type and a mesh's transform.
TEST(SceneJson, UnknownFieldAtEveryLevel) {
  const std::string sphere = R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m")";
  const std::string quad = R"({"type": "quad", "origin": [0, 0, 0], "edge_u": [1, 0, 0], "edge_v": [0, 1, 0], )"
                           R"("material": "m")";
  const std::string mesh = R"({"type": "mesh", "file": "nothing.obj", "material": "m")";
  const std::string materials = R"("materials": {"m": {}})";
  const struct {
    std::string json, path;
  } cases[] = {
      {R"({"camera": {"position": [0, 0, 1], "look_at": [0, 0, 0], "zoom": 2}})", "camera.zoom"},
      {"{" + kCam + R"(, "render": {"spp": 4, "sppp": 4}})", "render.sppp"},
      {"{" + kCam + R"(, "materials": {"m": {"type": "diffuse", "roughness": 0.5}}})", "materials.m.roughness"},
      {"{" + kCam + ", " + materials + R"(, "objects": [)" + sphere + R"(, "mass": 1}]})", "objects[0].mass"},
      {"{" + kCam + ", " + materials + R"(, "objects": [)" + quad + R"(, "mass": 1}]})", "objects[0].mass"},
      {"{" + kCam + ", " + materials + R"(, "objects": [)" + mesh + R"(, "mass": 1}]})", "objects[0].mass"},
      {"{" + kCam + ", " + materials + R"(, "objects": [)" + mesh + R"(, "transform": {"shear": 1}}]})",
       "objects[0].transform.shear"},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of(c.json);
    EXPECT_NE(msg.find(c.path + ": unknown field"), std::string::npos) << c.path << ": " << msg;
  }
}

// A name from the file with control characters in it (JSON allows "\n" in keys and
// strings; the scene fuzzer found one) is escaped: the error stays one line.
TEST(SceneJson, NamesWithControlCharactersStayOnOneLine) {
  std::string msg = error_of("{" + kCam + ",\n \"r\\nder\": {\"width\": 10}}");
  EXPECT_NE(msg.find("inline-test.json:2: r\\nder: unknown field"), std::string::npos) << msg;
  msg = error_of("{" + kCam + R"(, "materials": {"m": {}},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "go\tld\u0001"}]})");
  EXPECT_NE(msg.find("unknown material \"go\\tld\\x01\""), std::string::npos) << msg;
  EXPECT_EQ(Error("a\r\nb").what(), std::string("a\\r\\nb"));
  EXPECT_EQ(Error("f\n.json", 3, "x\x7fy").what(), std::string("f\\n.json:3: x\\x7fy"));
}

TEST(SceneJson, WrongTypes) {
  EXPECT_NE(error_of("{" + kCam + R"(, "render": {"width": "wide"}})").find("render.width: expected an integer"),
            std::string::npos);
  EXPECT_NE(error_of("{" + kCam + R"(, "background": [1, 2]})").find("background: expected an array of 3 numbers"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"camera": {"position": [0, 0, "x"], "look_at": [0, 0, 0]}})")
                .find("camera.position[2]: expected a number"),
            std::string::npos);
  EXPECT_NE(error_of("[1, 2]").find("expected an object"), std::string::npos);
}

TEST(SceneJson, MissingFields) {
  EXPECT_NE(error_of("{}").find("missing field \"camera\""), std::string::npos);
  EXPECT_NE(error_of(R"({"camera": {"position": [0, 0, 1]}})").find("camera: missing field \"look_at\""),
            std::string::npos);
  std::string msg =
      error_of("{" + kCam + R"(, "objects": [{"type": "sphere", "center": [0, 0, 0], "material": "m"}]})");
  EXPECT_NE(msg.find("objects[0]: missing field \"radius\""), std::string::npos) << msg;
}

TEST(SceneJson, UnknownMaterialListsTheDefinedOnes) {
  std::string msg = error_of("{" + kCam + R"(, "materials": {"red": {}, "blue": {}},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1,
                 "material": "green"}]})");
  EXPECT_NE(msg.find(":3: objects[0].material: unknown material \"green\" (defined: red, blue)"), std::string::npos)
      << msg;
}

TEST(SceneJson, AbsurdValues) {
  EXPECT_NE(error_of("{" + kCam + R"(, "render": {"width": -5}})").find("render.width: -5 is out of range"),
            std::string::npos);
  EXPECT_NE(error_of("{" + kCam + R"(, "render": {"width": 100000}})").find("out of range"), std::string::npos);
  EXPECT_NE(error_of("{" + kCam + R"(, "render": {"spp": 0}})").find("render.spp"), std::string::npos);
  EXPECT_NE(error_of("{" + kCam + R"(, "render": {"spp": 1e12}})").find("render.spp: expected an integer"),
            std::string::npos);
  EXPECT_NE(error_of("{" + kCam + R"(, "render": {"seed": 5000000000}})").find("render.seed"), std::string::npos);
  EXPECT_NE(error_of(R"({"camera": {"position": [0, 0, 1], "look_at": [0, 0, 0], "fov_y": 180}})").find("camera.fov_y"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"camera": {"position": [0, 0, 0], "look_at": [0, 0, 0]}})").find("camera looks nowhere"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"camera": {"position": [0, 0, 0], "look_at": [0, 1, 0]}})").find("camera.up"),
            std::string::npos);
  EXPECT_NE(error_of("{" + kCam + R"(, "materials": {"m": {"albedo": [2, 0, 0]}}})").find("materials.m.albedo[0]"),
            std::string::npos);
  EXPECT_NE(error_of("{" + kCam + R"(, "materials": {"m": {"type": "mirror", "ior": 1.5}}})").find("only glass"),
            std::string::npos);
  for (const char* ior : {"0", "-1.5", "1e-4", "101"}) {
    const std::string msg =
        error_of("{" + kCam + R"(, "materials": {"m": {"type": "glass", "ior": )" + std::string(ior) + "}}}");
    EXPECT_NE(msg.find("materials.m.ior"), std::string::npos) << ior << ": " << msg;
  }
  EXPECT_NE(
      error_of("{" + kCam + R"(, "materials": {"m": {"type": "metal"}}})").find("unknown material type \"metal\""),
      std::string::npos);
  EXPECT_NE(
      error_of(
          "{" + kCam +
          R"(, "materials": {"m": {}}, "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 0, "material": "m"}]})")
          .find("objects[0].radius: must be positive"),
      std::string::npos);
  const std::string sphere =
      "{" + kCam + R"(, "materials": {"m": {}}, "objects": [{"type": "sphere", "center": [0, 0, 0], )";
  EXPECT_NE(error_of(sphere + R"("radius": 1e6, "material": "m"}]})").find("objects[0].radius: 1000000.0 is too large"),
            std::string::npos)
      << error_of(sphere + R"("radius": 1e6, "material": "m"}]})");
  EXPECT_EQ(error_of(sphere + R"("radius": 1e5, "material": "m"}]})"), "no error");
  EXPECT_NE(
      error_of(
          "{" + kCam +
          R"(, "materials": {"m": {}}, "objects": [{"type": "quad", "origin": [0, 0, 0], "edge_u": [1, 0, 0], "edge_v": [2, 0, 0], "material": "m"}]})")
          .find("parallel"),
      std::string::npos);
  EXPECT_NE(error_of("{" + kCam + R"(, "objects": [{"type": "cone"}]})").find("unknown object type \"cone\""),
            std::string::npos);
}

TEST(SceneJson, DuplicateFieldIsAnError) {
  std::string msg = error_of(R"({"camera": {"position": [0, 0, 1], "position": [0, 0, 2], "look_at": [0, 0, 0]}})");
  EXPECT_NE(msg.find("camera.position: field given twice"), std::string::npos) << msg;
}

TEST(SceneJson, MeshErrorsNameTheMeshFileAndTheObject) {
  std::string msg = error_of("{" + kCam + R"(, "objects": [{"type": "mesh", "file": "no-such-file.obj"}]})");
  EXPECT_NE(msg.find("no-such-file.obj: mesh file not found"), std::string::npos) << msg;
  EXPECT_NE(msg.find("objects[0]"), std::string::npos) << msg;
  // A mesh named like its scene (its path starts with the scene's) still gets the context,
  // and the scene's own errors get none.
  const auto dir = std::filesystem::temp_directory_path() / "octrace-mesh-context";
  std::filesystem::create_directories(dir);
  const auto scene = dir / "a.json";
  std::ofstream(scene) << "{" << kCam << R"(, "objects": [{"type": "mesh", "file": "a.json.obj"}]})";
  try {
    load_scene(scene);
    ADD_FAILURE() << "a missing mesh loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a.json.obj: mesh file not found (loaded for objects[0] in "),
              std::string::npos)
        << e.what();
  }
  msg = error_of("{" + kCam + R"(, "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": -1}]})");
  EXPECT_EQ(msg.find("loaded for"), std::string::npos) << msg;
  std::filesystem::remove_all(dir);
}

TEST(SceneJson, MeshWithoutMaterialKeepsTheFilesMaterials) {
  test::asset("cornell/CornellBox-Original.obj");
  Scene s = test::scene_from_json(
      "{" + kCam + R"(, "objects": [{"type": "mesh", "file": "../assets/models/cornell/CornellBox-Original.obj"}]})");
  bool found_light = false, found_red = false;
  for (const WorldTriangle& t : s.triangles()) {
    const Material& m = s.materials[t.material];
    found_light = found_light || m.emissive();
    found_red = found_red || (m.albedo.x > 0.6f && m.albedo.y < 0.1f);
  }
  EXPECT_TRUE(found_light);
  EXPECT_TRUE(found_red);
}

// A missing MTL file matters only where the file's materials are used: a scene that gives
// the mesh its own material hears nothing of it, one that does not is warned once.
TEST(SceneJson, MaterialFileWarningsOnlyWhereTheFilesMaterialsAreUsed) {
  const std::string mesh = std::string(OCTRACE_TEST_DATA_DIR) + "/bad/missing_mtl.obj";
  const auto warnings_of = [&](const std::string& objects) {
    testing::internal::CaptureStderr();
    test::scene_from_json("{" + kCam + R"(, "materials": {"grey": {"type": "diffuse"}}, "objects": [)" + objects +
                          "]}");
    return testing::internal::GetCapturedStderr();
  };
  const std::string own = R"({"type": "mesh", "file": ")" + mesh + R"(", "material": "grey"})";
  const std::string files = R"({"type": "mesh", "file": ")" + mesh + R"("})";
  EXPECT_EQ(warnings_of(own), "");
  const std::string warned = warnings_of(own + ", " + files + ", " + files);
  const std::string expected = "missing_mtl.obj: loaded, but the importer reported ";
  const std::size_t at = warned.find(expected);
  ASSERT_NE(at, std::string::npos) << warned;
  EXPECT_NE(warned.find("with its materials; the first:"), std::string::npos) << warned;
  EXPECT_EQ(warned.find(expected, at + 1), std::string::npos) << "warned twice: " << warned;
}

TEST(SceneJson, FileErrors) {
  EXPECT_THROW(load_scene("/nonexistent/scene.json"), Error);
  try {
    load_scene(OCTRACE_SCENE_DIR);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos);
  }
  EXPECT_NE(error_of("").find("invalid JSON"), std::string::npos);
  EXPECT_NE(error_of("{\"camera\": {\"position\": [0, 0, 1], \"look_at\": [0, 0").find("invalid JSON"),
            std::string::npos);
  const auto load_error = [](const std::filesystem::path& file) {
    try {
      load_scene(file);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(load_error("/dev/zero").find("/dev/zero: is not a regular file"), std::string::npos);
  const auto big = std::filesystem::temp_directory_path() / "octrace-big-scene.json";
  std::ofstream(big) << "{}";
  std::filesystem::resize_file(big, kMaxSceneFileBytes + 1);  // sparse: nothing is written
  EXPECT_NE(load_error(big).find("octrace-big-scene.json: is 64 MiB; a scene file is at most 64 MiB"),
            std::string::npos)
      << load_error(big);
  std::filesystem::remove(big);
}

TEST(SceneJson, ShippedScenesLoad) {
  for (const char* model : {"deer/deer_1508.obj", "space/hubble_nasa_7672.obj"}) test::asset(model);
  for (const char* name : {"cornell-bunny.json", "cornell-deer.json", "cornell-hubble.json", "cornell-dragon.json",
                           "cornell-empty.json", "smallpt.json"}) {
    EXPECT_NO_THROW(load_scene(std::string(OCTRACE_SCENE_DIR) + "/" + name)) << name;
  }
}

// The material, environment and lens fields: values, and errors naming the field path.
TEST(SceneJson, PbrMaterialEnvironmentAndLens) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "octrace_scene_pbr";
  std::filesystem::create_directories(dir);
  Image sky(4, 2);
  for (vec3& p : sky.pixels) p = vec3(2.0f);
  write_image(dir / "sky.pfm", sky);
  write_image(dir / "tex.png", sky);
  std::ofstream(dir / "broken.png") << "not a PNG";
  auto scene_with = [&](const std::string& body) {
    std::ofstream(dir / "s.json") << "{" << kCam << ", " << body << "}";
    return dir / "s.json";
  };
  Scene s =
      load_scene(scene_with(R"("environment": {"file": "sky.pfm", "intensity": 0.5, "rotate_deg": 90, "visible": false},
    "materials": {"gold": {"type": "pbr", "base_color": [1, 0.8, 0.3, 0.9], "metallic": 1, "roughness": 0.25,
                           "ior": 1.45, "transmission": 0.1, "clearcoat": 0.5, "clearcoat_roughness": 0.2,
                           "emission": [1, 2, 3], "emission_strength": 2, "alpha_mode": "mask", "alpha_cutoff": 0.3,
                           "base_color_texture": "tex.png", "emission_texture": "tex.png", "normal_texture": "tex.png"}})"));
  ASSERT_EQ(s.materials.size(), 1u);
  const Material& m = s.materials[0];
  EXPECT_EQ(m.type, MaterialType::Pbr);
  EXPECT_EQ(m.pbr.base_color, glm::vec4(1, 0.8f, 0.3f, 0.9f));
  EXPECT_FLOAT_EQ(m.pbr.roughness, 0.25f);
  EXPECT_FLOAT_EQ(m.pbr.ior, 1.45f);
  EXPECT_EQ(m.pbr.emission, vec3(2, 4, 6));
  EXPECT_EQ(m.emission, vec3(2, 4, 6));  // what light sampling weighs
  EXPECT_EQ(m.pbr.alpha_mode, OT_ALPHA_MASK);
  // The same file as sRGB (base colour, emission) is one image; as linear (normals) another.
  ASSERT_EQ(s.images.size(), 2u);
  EXPECT_EQ(m.pbr.base_color_texture.image, m.pbr.emission_texture.image);
  EXPECT_NE(m.pbr.base_color_texture.image, m.pbr.normal_texture.image);
  EXPECT_TRUE(s.images[static_cast<std::size_t>(m.pbr.base_color_texture.image)].srgb);
  EXPECT_FALSE(m.pbr.metallic_roughness_texture.present());
  ASSERT_NE(s.environment.map, nullptr);
  EXPECT_FALSE(s.environment.visible);
  EXPECT_FLOAT_EQ(s.environment.map->params.intensity, 0.5f);
  EXPECT_NEAR(s.environment.map->params.sin_rotation, 1.0f, 1e-6f);

  Scene lens = test::scene_from_json(
      R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "aperture_radius": 0.1, "focus_distance": 2}})");
  EXPECT_FLOAT_EQ(lens.camera.aperture_radius, 0.1f);
  EXPECT_FLOAT_EQ(lens.camera.focus(), 2.0f);
  EXPECT_FLOAT_EQ(test::scene_from_json("{" + kCam + "}").camera.focus(), 1.0f);  // look_at's distance

  auto error = [&](const std::string& body) { return test::error_message([&] { load_scene(scene_with(body)); }); };
  const struct {
    std::string body, expected;
  } cases[] = {
      {R"("materials": {"m": {"type": "pbr", "roughness": 1.5}})", ":1: materials.m.roughness: 1.5 is out of range"},
      {R"("materials": {"m": {"type": "pbr", "albedo": [1, 1, 1]}})", "materials.m.albedo: unknown field"},
      {R"("materials": {"m": {"type": "pbr", "base_color": [1, 1]}})", "materials.m.base_color: expected an array"},
      {R"("materials": {"m": {"type": "pbr", "alpha_mode": "dither"}})", "materials.m.alpha_mode: unknown alpha mode"},
      {R"("materials": {"m": {"type": "pbr", "metallic": "yes"}})", "materials.m.metallic: expected a number"},
      {R"("materials": {"m": {"type": "pbr", "base_color_texture": "missing.png"}})",
       "missing.png: cannot read texture"},
      {R"("materials": {"m": {"type": "pbr", "normal_texture": "broken.png"}})", "broken.png: cannot read texture"},
      {R"("materials": {"m": {"type": "diffuse", "metallic": 1}})", "materials.m.metallic: unknown field"},
      {R"("environment": {"file": "nothing.hdr"})", "nothing.hdr"},
      {R"("environment": {"file": "sky.pfm", "intensity": -1})", "environment.intensity: -1"},
      {R"("environment": {"file": "sky.pfm", "visible": 1})", "environment.visible: expected true or false"},
      {R"("environment": {"file": "sky.pfm", "spin": 1})", "environment.spin: unknown field"},
      {R"("environment": {})", "environment: missing field \"file\""},
  };
  for (const auto& c : cases) {
    const std::string msg = error(c.body);
    EXPECT_NE(msg.find(c.expected), std::string::npos) << c.body << ": " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  EXPECT_NE(error_of(R"({"camera": {"position": [0, 0, 1], "look_at": [0, 0, 0], "aperture_radius": -1}})")
                .find("camera.aperture_radius: -1 is out of range"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"camera": {"position": [0, 0, 1], "look_at": [0, 0, 0], "focus_distance": 0}})")
                .find("camera.focus_distance: must be positive"),
            std::string::npos);
}

}  // namespace
}  // namespace ot
