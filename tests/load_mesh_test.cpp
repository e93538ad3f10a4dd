// load_mesh.cpp: every format octrace promises (OBJ+MTL, PLY ASCII/binary/gzip, glTF,
// GLB), counts checked against the asset list, and bad files as one-line errors.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <filesystem>

#include "core/error.h"
#include "core/sanitizer.h"
#include "scene/mesh.h"
#include "support/test_scenes.h"

namespace ot {
namespace {

std::string data(const char* name) { return std::string(OCTRACE_TEST_DATA_DIR) + "/" + name; }

TEST(LoadMesh, ObjCounts) {
  EXPECT_EQ(load_mesh(test::asset("bunny/bunny_336.obj")).faces.size(), 336u);
  EXPECT_EQ(load_mesh(test::asset("deer/deer_1508.obj")).faces.size(), 1508u);
  EXPECT_EQ(load_mesh(test::asset("space/hubble_nasa_7672.obj")).faces.size(), 7672u);
  EXPECT_EQ(load_mesh(test::asset("dragon/dragon_100k.obj")).faces.size(), 100000u);
}

TEST(LoadMesh, ObjWithMtlMaterials) {
  Mesh m = load_mesh(test::asset("cornell/CornellBox-Original.obj"));
  EXPECT_EQ(m.faces.size(), 36u);
  bool red = false, light = false;
  for (const MeshMaterial& mm : m.materials) {
    red = red || (std::abs(mm.diffuse.x - 0.63f) < 1e-4f && std::abs(mm.diffuse.y - 0.065f) < 1e-4f);
    light = light || mm.emission.x > 1.0f;
  }
  EXPECT_TRUE(red);
  EXPECT_TRUE(light);
  ASSERT_EQ(m.face_material.size(), m.faces.size());
}

TEST(LoadMesh, QuadFacesAreTriangulated) { EXPECT_EQ(load_mesh(data("quad_face.obj")).faces.size(), 2u); }

TEST(LoadMesh, PlyAsciiBinaryAndGzip) {
  EXPECT_EQ(load_mesh(test::asset("bunny/bun_zipper_res4.ply")).faces.size(), 948u);
  EXPECT_EQ(load_mesh(test::asset("dragon/dragon_vrip_res4.ply.gz")).faces.size(), 11102u);
  Mesh binary = load_mesh(data("tetra_binary.ply"));
  EXPECT_EQ(binary.faces.size(), 4u);
  Mesh gz = load_mesh(data("tetra_binary.ply.gz"));
  ASSERT_EQ(gz.positions.size(), binary.positions.size());
  for (std::size_t i = 0; i < gz.positions.size(); ++i) EXPECT_EQ(gz.positions[i], binary.positions[i]);
}

TEST(LoadMesh, Gltf) {
  EXPECT_EQ(load_mesh(test::asset("gltf/BoxTextured-glTF/BoxTextured.gltf")).faces.size(), 12u);
  EXPECT_EQ(load_mesh(test::asset("gltf/BoxTextured.glb")).faces.size(), 12u);
  Mesh duck = load_mesh(test::asset("gltf/Duck.glb"));
  EXPECT_EQ(duck.faces.size(), 4212u);
  EXPECT_FALSE(duck.normals.empty());
  EXPECT_EQ(load_mesh(test::asset("gltf/DamagedHelmet.glb")).faces.size(), 15452u);
}

TEST(LoadMesh, FilesWithoutMaterialsGetTheDefaultDiffuse) {
  // assimp makes up a grey of its own per format (0.6 for OBJ, 1.0 for PLY); the scene
  // format's default is 0.8.
  for (const char* file : {"quad_face.obj", "tetra_binary.ply"}) {
    Mesh m = load_mesh(data(file));
    ASSERT_EQ(m.materials.size(), 1u) << file;
    EXPECT_EQ(m.materials[0].diffuse, vec3(0.8f)) << file;
    EXPECT_EQ(m.materials[0].emission, vec3(0.0f)) << file;
  }
}

// The message of loading `file`.
std::string error_of(const std::string& file) {
  try {
    load_mesh(file);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(LoadMesh, BadFilesAreOneLineErrors) {
  // A PLY cut off in the middle of its vertex list.
  std::string truncated = (std::filesystem::temp_directory_path() / "octrace-truncated.ply").string();
  std::filesystem::copy_file(test::asset("bunny/bun_zipper_res4.ply"), truncated,
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(truncated, 20000);
  std::vector<std::string> files{truncated};
  for (const char* name :
       {"index_out_of_range.obj", "bad_index.ply", "garbage.obj", "empty.obj", "not_gzip.ply.gz", "no_such_file.obj"}) {
    files.push_back(data(name));
  }
  for (const std::string& file : files) {
    std::string msg = error_of(file);
    EXPECT_EQ(msg.rfind(file, 0), 0u) << file << ": " << msg;  // names the file first
    EXPECT_EQ(msg.find('\n'), std::string::npos) << file << ": " << msg;
    EXPECT_NE(msg, "no error") << file;
  }
  EXPECT_NE(error_of(data("empty.obj")).find("empty"), std::string::npos);
  EXPECT_NE(error_of(data("not_gzip.ply.gz")).find("gzip"), std::string::npos);
  EXPECT_NE(error_of(OCTRACE_TEST_DATA_DIR).find("not a regular file"), std::string::npos);
}

// A 1 KB GLB whose chunk sizes made the importer take 2.2 GB (found by fuzzing): the
// importer's process has an address-space budget, so the file fails fast and small.
// (Not under AddressSanitizer, whose shadow memory rules out such a limit.)
TEST(LoadMesh, ImporterMemoryIsBounded) {
  if (kAddressSanitizer) GTEST_SKIP() << "no address-space budget under AddressSanitizer";
  const std::string file = std::string(OCTRACE_TEST_DATA_DIR) + "/bad/chunk_claims_gigabytes.glb";
  EXPECT_THROW(load_mesh(file), Error);
  struct rusage usage {};
  ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &usage), 0);
  EXPECT_LT(usage.ru_maxrss, 512 * 1024) << "the importer's process grew to " << usage.ru_maxrss << " KB";
}

TEST(LoadMesh, NanAndInfCoordinatesLoadButAreFlaggedLater) {
  // The loader keeps them; GpuScene marks such triangles degenerate (gpu_scene_test).
  Mesh m = load_mesh(data("nan_inf.obj"));
  EXPECT_EQ(m.faces.size(), 4u);
}

}  // namespace
}  // namespace ot
