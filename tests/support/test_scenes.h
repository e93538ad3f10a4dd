// Scenes and ray sets the tests share: scenes written inline as JSON, the models of
// assets/models (scripts/get-assets.sh brings them), random rays and the special rays
// that stress a traversal (axis-parallel, +0/-0 and tiny components, directions 2^-60 and
// 2^60 long, origins on splitting planes and inside nodes, rays grazing cell edges, mesh
// vertices and mesh edges, clipped t ranges).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "scene/gpu_scene.h"
#include "scene/scene.h"

namespace ot::test {

// Parses JSON as a scene file that lives in scenes/ (so "../assets/models/..." resolves).
Scene scene_from_json(const std::string& json);
// assets/models/<relative>; fails the test run with advice if missing. A file that
// scripts/get-assets.sh listed in assets/models/UNAVAILABLE (a model only on the web or in
// the mirror) is named with the reason on stdout, and CTest reports the test as skipped.
std::string asset(const std::string& relative);
// A scene holding just one mesh file, untransformed, and nothing else.
Scene mesh_scene(const std::string& asset_relative);
// A triangle soup with degenerate (zero-area, collinear, NaN, infinite) triangles mixed in.
Scene degenerate_soup_scene(int triangles, std::uint32_t seed);
// A scene of one mesh (its faces given the mesh's one material), untransformed.
Scene single_mesh_scene(std::shared_ptr<Mesh> mesh, const std::string& name);

// Slivers beside the octree's splitting planes: triangles whose edge nearest a plane (the
// root's, or a depth-1 node's) lies on it or 1e-9 to 4e-6 from it without reaching across,
// and small spheres whose pole lies as near; rays aimed at those edges that cross the
// plane (from the sliver's side, or into its cell), at the poles, and grazing them. Leaf,
// content-box and BVH-box faces fall where the hits are. The traversals' rounding guards
// exist for such rays: the cell margin and the t slack each cover these alone, and with
// every guard removed about 1 % of them lose their hit.
struct SliverCase {
  Scene scene;
  std::vector<gpu::RayQuery> rays;
};
SliverCase sliver_case(std::uint32_t seed);

std::vector<gpu::RayQuery> random_rays(const Aabb& bounds, std::size_t count, std::uint32_t seed);
std::vector<gpu::RayQuery> special_rays(const GpuScene& scene, const Accel& octree, std::size_t count,
                                        std::uint32_t seed);

// Compares hits: same primitive and t equal to rel_tol; returns a description of the first
// few mismatches ("" when all agree).
std::string compare_hits(const std::vector<gpu::RayQuery>& rays, const std::vector<gpu::HitRecord>& expected,
                         const std::vector<gpu::HitRecord>& actual, double rel_tol, std::size_t* mismatches = nullptr);

}  // namespace ot::test
