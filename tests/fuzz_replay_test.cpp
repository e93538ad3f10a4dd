// The fuzzers' findings as regression tests (FUZZING.md): every kept corpus input and
// every crasher goes through the same run_input as its fuzzer, and the bad files of
// tests/data/bad through the product's loaders. Each must load or be refused with a
// one-line ot::Error; a crash, a hang, another exception or a broken invariant fails.
// Inputs of octrace's own targets run in this process (under the asan preset, watched by
// the sanitizers); those of the importer targets run through load_mesh's child process,
// which must turn whatever assimp does with them into an error.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "fuzz_targets.h"
#include "scene/mesh.h"
#include "scene/scene.h"

namespace ot::fuzz {
namespace {

namespace fs = std::filesystem;

// The importer's crashes in load_mesh's child stay the child's (see fuzz_targets.h).
[[maybe_unused]] const bool kPlainChildren = (plain_crash_handling_in_children(), true);

std::string read_all(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file()) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

class Replay : public ::testing::TestWithParam<Target> {};

TEST_P(Replay, CorpusLoadsOrIsRefused) {
  const Target t = GetParam();
  const fs::path dir = fs::path(OCTRACE_FUZZ_DIR) / "corpus" / std::string(target_name(t));
  const std::vector<fs::path> inputs = files_in(dir);
  ASSERT_FALSE(inputs.empty()) << "no corpus in " << dir << " (scripts/fuzz.sh makes it)";
  // The importer targets' corpora hold inputs on which assimp corrupts its heap without
  // always crashing at once (fork mode goes on after a crash): they load through the
  // child process, as in the product; octrace's own checks of the result run here.
  const Loader loader = is_mesh_format(t) ? Loader::Guarded : Loader::InProcess;
  std::size_t loaded = 0;
  for (const fs::path& file : inputs) {
    Outcome o = run_input(t, read_all(file), loader);
    EXPECT_EQ(o.violation, "") << file;
    EXPECT_TRUE(o.loaded || !o.error.empty()) << file;
    loaded += o.loaded ? 1 : 0;
  }
  // A corpus that reaches no success at all would only be testing the first error check.
  if (t != Target::Gunzip) {
    EXPECT_GT(loaded, 0u) << dir;
  }
}

TEST_P(Replay, CrashersAreErrorsThroughTheGuardedLoader) {
  const Target t = GetParam();
  const fs::path dir = fs::path(OCTRACE_FUZZ_DIR) / "crashers" / std::string(target_name(t));
  for (const fs::path& file : files_in(dir)) {
    // The fuzz targets of octrace's own code keep crashers only once they are fixed; they
    // run in this process. The importer's crashers need the child process.
    const Loader loader = is_mesh_format(t) || t == Target::LoadMesh ? Loader::Guarded : Loader::InProcess;
    Outcome o = run_input(t, read_all(file), loader);
    EXPECT_EQ(o.violation, "") << file;
    EXPECT_TRUE(o.loaded || !o.error.empty()) << file;
  }
}

INSTANTIATE_TEST_SUITE_P(Fuzz, Replay, ::testing::ValuesIn(kAllTargets),
                         [](const ::testing::TestParamInfo<Target>& target) {
                           std::string name(target_name(target.param));
                           name.erase(std::remove(name.begin(), name.end(), '_'), name.end());
                           return name;
                         });

// The bad files of tests/data/bad (see its README): every mesh file through load_mesh,
// every scene through parse_scene; a load or a one-line error naming the file.
TEST(BadFiles, MeshesLoadOrGiveAnErrorNamingTheFile) {
  std::size_t count = 0;
  for (const fs::path& file : files_in(OCTRACE_BAD_DATA_DIR)) {
    const std::string ext = file.extension().string();
    if (ext == ".json" || ext == ".md" || ext == ".ckpt" || ext == ".mtl" || ext == ".bin" || ext == ".glsl") continue;
    ++count;
    const auto start = std::chrono::steady_clock::now();
    try {
      Mesh m = load_mesh(file, kGuardedTimeLimit);
      EXPECT_FALSE(m.faces.empty()) << file;
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(file.string(), 0), 0u) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (seconds > 2.0) std::printf("%s took %.1f s\n", file.filename().c_str(), seconds);
  }
  EXPECT_GE(count, 10u);
}

TEST(BadFiles, ScenesLoadOrGiveAnErrorNamingTheFile) {
  std::size_t count = 0;
  for (const fs::path& file : files_in(OCTRACE_BAD_DATA_DIR)) {
    if (file.extension() != ".json") continue;
    ++count;
    try {
      load_scene(file);
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(file.filename().string()), std::string::npos) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }
  EXPECT_GE(count, 10u);
}

}  // namespace
}  // namespace ot::fuzz
