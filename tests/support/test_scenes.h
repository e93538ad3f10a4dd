// Scenes and ray sets the tests share: scenes written inline as JSON, the models of
// assets/models (scripts/get-assets.sh brings them), random rays and the special rays
// that stress a traversal (axis-parallel, +0/-0 and tiny components, origins on splitting
// planes and inside nodes, rays grazing cell edges and mesh vertices, clipped t ranges).
#pragma once
#include <string>
#include <vector>

#include "accel/accel.h"
#include "scene/gpu_scene.h"
#include "scene/scene.h"

namespace ot::test {

// Parses JSON as a scene file that lives in scenes/ (so "../assets/models/..." resolves).
Scene scene_from_json(const std::string& json);
// assets/models/<relative>; fails the test run with advice if missing.
std::string asset(const std::string& relative);
// A scene holding just one mesh file, untransformed, and nothing else.
Scene mesh_scene(const std::string& asset_relative);
// A triangle soup with degenerate (zero-area, collinear, NaN, infinite) triangles mixed in.
Scene degenerate_soup_scene(int triangles, std::uint32_t seed);

std::vector<gpu::RayQuery> random_rays(const Aabb& bounds, std::size_t count, std::uint32_t seed);
std::vector<gpu::RayQuery> special_rays(const GpuScene& scene, const Accel& octree, std::size_t count,
                                        std::uint32_t seed);

// Compares hits: same primitive and t equal to rel_tol; returns a description of the first
// few mismatches ("" when all agree).
std::string compare_hits(const std::vector<gpu::RayQuery>& rays, const std::vector<gpu::HitRecord>& expected,
                         const std::vector<gpu::HitRecord>& actual, double rel_tol, std::size_t* mismatches = nullptr);

}  // namespace ot::test
