#include "support/test_scenes.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

namespace ot::test {

Scene scene_from_json(const std::string& json) {
  return parse_scene(json, std::filesystem::path(OCTRACE_SCENE_DIR) / "inline-test.json");
}

// Why scripts/get-assets.sh could not bring `relative` ("" when it did not say).
std::string unavailable_reason(const std::string& relative) {
  std::ifstream list(std::filesystem::path(OCTRACE_ASSET_DIR) / "UNAVAILABLE");
  for (std::string line; std::getline(list, line);)
    if (line.rfind(relative + '\t', 0) == 0) return line.substr(relative.size() + 1);
  return {};
}

std::string asset(const std::string& relative) {
  std::filesystem::path p = std::filesystem::path(OCTRACE_ASSET_DIR) / relative;
  if (!std::filesystem::exists(p)) {
    // CTest reports a test that prints this line as skipped (SKIP_REGULAR_EXPRESSION).
    const std::string why = unavailable_reason(relative);
    if (!why.empty()) std::printf("octrace-test: unavailable asset: %s: %s\n", relative.c_str(), why.c_str());
    ADD_FAILURE() << p << " is missing: run scripts/get-assets.sh first";
    throw std::runtime_error("missing asset " + p.string());
  }
  return p.string();
}

Scene mesh_scene(const std::string& asset_relative) {
  asset(asset_relative);
  return scene_from_json(fmt::format(R"({{"camera": {{"position": [0, 0, 5], "look_at": [0, 0, 0]}},
    "materials": {{"m": {{"albedo": [0.5, 0.5, 0.5]}}}},
    "objects": [{{"type": "mesh", "file": "../assets/models/{}", "material": "m"}}]}})",
                                     asset_relative));
}

Scene degenerate_soup_scene(int count, std::uint32_t seed) {
  auto mesh = std::make_shared<Mesh>();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(-1.0f, 1.0f), small(-0.05f, 0.05f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < count; ++i) {
    vec3 a(pos(rng), pos(rng), pos(rng));
    vec3 b = a + vec3(small(rng), small(rng), small(rng)) * 4.0f;
    vec3 c = a + vec3(small(rng), small(rng), small(rng)) * 4.0f;
    switch (i % 10) {
      case 0:
        c = b;
        break;  // two equal vertices
      case 1:   // collinear, exactly: on a grid where every difference is exact
        a = glm::round(a * 1024.0f) / 1024.0f;
        b = a + vec3(1.0f, 2.0f, 3.0f) / 64.0f;
        c = a + vec3(2.0f, 4.0f, 6.0f) / 64.0f;
        break;
      case 2:
        b = a;
        c = a;
        break;  // a point
      case 3:
        b.x = nan;
        break;  // NaN
      case 4:
        c.y = kInf;
        break;  // infinite
      case 5:
        b = a + vec3(1e-30f, 0, 0);
        c = a + vec3(0, 1e-30f, 0);
        break;  // area underflows
      default:
        break;
    }
    auto base = static_cast<std::uint32_t>(mesh->positions.size());
    mesh->positions.insert(mesh->positions.end(), {a, b, c});
    mesh->faces.emplace_back(base, base + 1, base + 2);
  }
  return single_mesh_scene(mesh, "soup");
}

Scene single_mesh_scene(std::shared_ptr<Mesh> mesh, const std::string& name) {
  MeshMaterial material;
  material.name = name;
  material.diffuse = vec3(0.5f);
  mesh->materials.push_back(material);
  mesh->face_material.assign(mesh->faces.size(), 0);
  Scene scene;
  Material m;
  m.name = "m";
  scene.materials.push_back(m);
  Object o;
  o.kind = Object::Kind::Mesh;
  o.mesh = std::move(mesh);
  o.material = 0;
  o.name = name;
  scene.objects.push_back(o);
  scene.build_world();
  return scene;
}

SliverCase sliver_case(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  auto mesh = std::make_shared<Mesh>();
  auto add = [&](vec3 a, vec3 b, vec3 c) {
    auto base = static_cast<std::uint32_t>(mesh->positions.size());
    mesh->positions.insert(mesh->positions.end(), {a, b, c});
    mesh->faces.emplace_back(base, base + 1, base + 2);
  };
  // Two anchors make the bounds [-1, 1]^3, so the planes below are the tree's.
  add(vec3(-1.0f), vec3(-0.99f, -1.0f, -1.0f), vec3(-1.0f, -0.99f, -1.0f));
  add(vec3(1.0f), vec3(0.99f, 1.0f, 1.0f), vec3(1.0f, 0.99f, 1.0f));
  const float m = accel_margin({vec3(-1.0f), vec3(1.0f)});
  const Aabb root{vec3(-1.0f - 2.0f * m), vec3(1.0f + 2.0f * m)};
  const float mid = root.center().x;
  const float planes[] = {mid, 0.5f * (root.min.x + mid), 0.5f * (mid + root.max.x)};
  const float gaps[] = {0.0f, 1e-9f, 1e-8f, 3e-8f, 1e-7f, 3e-7f, 1e-6f, 4e-6f};
  const float h = 0.05f;
  struct Edge {
    vec3 a, b, inward;
    int axis;
    float side;
  };
  struct Ball {
    vec3 center;
    float radius;
    int axis;
    float side;
  };
  std::vector<Edge> edges;
  std::vector<Ball> balls;
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    for (float p : planes) {
      for (float side : {-1.0f, 1.0f}) {
        for (float gap : gaps) {
          float e = p + side * gap;
          if (gap > 0.0f && e == p) e = std::nextafter(p, side * kInf);
          for (int copy = 0; copy < 2; ++copy) {
            vec3 v0(0.0f);
            v0[axis] = e;
            v0[a1] = -0.9f + 1.75f * u(rng);
            v0[a2] = -0.9f + 1.75f * u(rng);
            vec3 v1 = v0, v2 = v0;
            v1[a1] += h;
            v2[axis] += side * h;
            v2[a1] += 0.5f * h;
            v2[a2] += h;
            add(v0, v1, v2);
            edges.push_back({v0, v1, v2 - 0.5f * (v0 + v1), axis, side});
          }
          Ball ball{vec3(-0.9f) + 1.8f * vec3(u(rng), u(rng), u(rng)), 0.02f, axis, side};
          ball.center[axis] = e + side * ball.radius;
          balls.push_back(ball);
        }
      }
    }
  }
  SliverCase out{single_mesh_scene(mesh, "slivers"), {}};
  for (const Ball& ball : balls) {  // and spheres whose pole nearest the plane is as near
    Object o;
    o.center = ball.center;
    o.radius = ball.radius;
    o.material = 0;
    out.scene.objects.push_back(o);
  }
  out.scene.build_world();
  // Per edge: rays aimed at it (on it, or a little inside), half from the sliver's side
  // across the plane, half from the far side into the sliver's cell.
  const float inside[] = {0.0f, 0.0f, 1e-7f, 1e-6f, 1e-5f, 1e-3f};
  for (const Edge& edge : edges) {
    for (int i = 0; i < 256; ++i) {
      vec3 target = edge.a + u(rng) * (edge.b - edge.a) + inside[i % 6] * edge.inward;
      vec3 d(2.0f * u(rng) - 1.0f, 2.0f * u(rng) - 1.0f, 2.0f * u(rng) - 1.0f);
      float toward = i % 2 ? edge.side : -edge.side;  // from the sliver's side, or into it
      d[edge.axis] = toward * (0.02f + std::abs(d[edge.axis]));
      d = glm::normalize(d);
      float back = i % 16 == 0 ? 3.0f : 0.05f + 1.5f * u(rng);
      out.rays.push_back({target - back * d, 0.0f, d, kInf});
    }
  }
  // Per sphere: rays at its pole, from the far side into its cell, and grazing it (the
  // sphere test's t is least exact there).
  for (const Ball& ball : balls) {
    vec3 pole = ball.center;
    pole[ball.axis] -= ball.side * ball.radius;
    for (int i = 0; i < 256; ++i) {
      vec3 d(2.0f * u(rng) - 1.0f, 2.0f * u(rng) - 1.0f, 2.0f * u(rng) - 1.0f);
      d[ball.axis] = i % 2 ? ball.side * (0.02f + std::abs(d[ball.axis])) : 1e-3f * (2.0f * u(rng) - 1.0f);
      d = glm::normalize(d);
      vec3 target = pole + 1e-4f * ball.radius * (vec3(u(rng), u(rng), u(rng)) - 0.5f);
      out.rays.push_back({target - (0.05f + 1.5f * u(rng)) * d, 0.0f, d, kInf});
    }
  }
  return out;
}

std::vector<gpu::RayQuery> random_rays(const Aabb& bounds, std::size_t count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const vec3 c = bounds.center(), e = bounds.extent() * 0.75f;
  std::vector<gpu::RayQuery> rays;
  rays.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    vec3 o = c + e * vec3(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1);
    float z = 2 * u(rng) - 1, phi = 2 * kPi * u(rng), r = std::sqrt(std::max(0.0f, 1 - z * z));
    vec3 d(r * std::cos(phi), r * std::sin(phi), z);
    // Some rays aim at the scene so that many hit; the rest go anywhere.
    if (i % 2 == 0)
      d = glm::normalize(c + bounds.extent() * 0.4f * vec3(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1) - o);
    rays.push_back({o, 0.0f, d, kInf});
  }
  return rays;
}

namespace {

// The boxes of the octree's interior nodes, found by walking it from the root.
std::vector<Aabb> interior_boxes(const Accel& octree) {
  std::vector<Aabb> boxes;
  if (octree.octree_nodes.empty()) return boxes;
  std::vector<std::pair<std::uint32_t, Aabb>> stack{{0u, octree.bounds}};
  while (!stack.empty()) {
    auto [index, box] = stack.back();
    stack.pop_back();
    const gpu::OctreeNode& n = octree.octree_nodes[index];
    if (n.count < OT_OCTREE_INTERIOR) continue;
    boxes.push_back(box);
    vec3 mid = box.center();
    for (unsigned c = 0; c < 8; ++c) {
      Aabb b;
      b.min = vec3(c & 4u ? mid.x : box.min.x, c & 2u ? mid.y : box.min.y, c & 1u ? mid.z : box.min.z);
      b.max = vec3(c & 4u ? box.max.x : mid.x, c & 2u ? box.max.y : mid.y, c & 1u ? box.max.z : mid.z);
      stack.push_back({n.first + c, b});
    }
  }
  return boxes;
}

}  // namespace

std::vector<gpu::RayQuery> special_rays(const GpuScene& scene, const Accel& octree, std::size_t count,
                                        std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<Aabb> boxes = interior_boxes(octree);
  if (boxes.empty()) boxes.push_back(octree.bounds);
  const Aabb root = octree.bounds;
  auto pick_box = [&] { return boxes[std::uniform_int_distribution<std::size_t>(0, boxes.size() - 1)(rng)]; };
  auto random_dir = [&] {
    float z = 2 * u(rng) - 1, phi = 2 * kPi * u(rng), r = std::sqrt(std::max(0.0f, 1 - z * z));
    return vec3(r * std::cos(phi), r * std::sin(phi), z);
  };
  auto point_in = [&](const Aabb& b) { return b.min + b.extent() * vec3(u(rng), u(rng), u(rng)); };
  auto signed_zero = [&] { return u(rng) < 0.5f ? 0.0f : -0.0f; };
  auto random_triangle = [&] {
    return scene.triangles[std::uniform_int_distribution<std::size_t>(0, scene.triangles.size() - 1)(rng)];
  };
  const float zeros[] = {0.0f, -0.0f, 1e-30f, -1e-30f, 1e-45f, -1e-45f, 1e-7f};
  std::vector<gpu::RayQuery> rays;
  rays.reserve(count);
  for (std::size_t i = 0; rays.size() < count; ++i) {
    Aabb box = pick_box();
    vec3 mid = box.center();
    vec3 o = point_in(box);
    vec3 d = random_dir();
    float tmin = 0.0f, tmax = kInf;
    int axis = static_cast<int>(i / 8 % 3);
    switch (i % 8) {
      case 0:  // origin on a splitting plane, direction in that plane (+0 or -0 across it)
        o[axis] = mid[axis];
        d[axis] = zeros[i / 24 % 7];
        break;
      case 1:  // axis-parallel ray, +0 or -0 elsewhere (each sign on its own), origin outside the root
        d = vec3(signed_zero(), signed_zero(), signed_zero());
        d[axis] = u(rng) < 0.5f ? 1.0f : -1.0f;
        o[axis] = d[axis] > 0 ? root.min[axis] - 1.0f : root.max[axis] + 1.0f;
        break;
      case 2: {  // along an edge of a node's cell (two coordinates on planes)
        int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        o[a1] = u(rng) < 0.5f ? box.min[a1] : mid[a1];
        o[a2] = u(rng) < 0.5f ? box.max[a2] : mid[a2];
        d = vec3(signed_zero(), signed_zero(), signed_zero());
        d[axis] = u(rng) < 0.5f ? 1.0f : -1.0f;
        o[axis] = d[axis] > 0 ? root.min[axis] - 0.5f : root.max[axis] + 0.5f;
        break;
      }
      case 3: {  // through a mesh vertex
        const gpu::Triangle& t = random_triangle();
        vec3 target = i / 8 % 2 ? t.v0 : t.v0 + t.e1;
        o = point_in(root);
        d = glm::normalize(target - o);
        break;
      }
      case 4: {  // through a point of a mesh edge, grazing the triangles that share it
        const gpu::Triangle& t = random_triangle();
        vec3 corners[] = {t.v0, t.v0 + t.e1, t.v0 + t.e2};
        int edge = static_cast<int>(i / 8 % 3);
        vec3 target = glm::mix(corners[edge], corners[(edge + 1) % 3], u(rng));
        o = point_in(root);
        d = glm::normalize(target - o);
        break;
      }
      case 5:  // a clipped t range
        tmin = u(rng) * glm::length(root.extent()) * 0.3f;
        tmax = tmin + u(rng) * glm::length(root.extent()) * 0.5f;
        break;
      case 6:  // tiny direction components, not renormalised so that they survive; every
               // other such ray's whole direction 2^-60 or 2^60 long
        d[axis] = zeros[2 + i / 24 % 5];
        if (i / 8 % 2) d *= i / 16 % 2 ? 0x1p-60f : 0x1p60f;
        break;
      default:  // origin at a cell corner, pointing anywhere
        o = vec3(i / 8 % 2 ? box.min.x : mid.x, i / 8 % 3 ? box.min.y : mid.y, i / 8 % 5 ? mid.z : box.max.z);
        break;
    }
    if (glm::length(d) == 0.0f || !finite(d)) continue;
    rays.push_back({o, tmin, d, tmax});
  }
  return rays;
}

std::string compare_hits(const std::vector<gpu::RayQuery>& rays, const std::vector<gpu::HitRecord>& expected,
                         const std::vector<gpu::HitRecord>& actual, double rel_tol, std::size_t* mismatches) {
  std::string report;
  std::size_t bad = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const gpu::HitRecord &e = expected[i], &a = actual[i];
    bool same = e.prim == a.prim && (e.prim == OT_NO_PRIM || std::abs(double(e.t) - double(a.t)) <=
                                                                 rel_tol * std::max(1e-30, std::abs(double(e.t))));
    if (same) continue;
    if (++bad <= 5) {
      const gpu::RayQuery& r = rays[i];
      report += fmt::format(
          "\n  ray {}: o=({:.9g},{:.9g},{:.9g}) d=({:.9g},{:.9g},{:.9g}) [{:g},{:g}]: expected prim {} t={:.9g}, got "
          "prim {} t={:.9g}",
          i, r.origin.x, r.origin.y, r.origin.z, r.dir.x, r.dir.y, r.dir.z, r.tmin, r.tmax, e.prim, e.t, a.prim, a.t);
    }
  }
  if (mismatches) *mismatches = bad;
  return bad ? fmt::format("{} of {} rays differ:{}", bad, rays.size(), report) : "";
}

}  // namespace ot::test
