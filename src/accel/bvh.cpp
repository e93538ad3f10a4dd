// BVH build by binned SAH (Wald 2007): at each node the primitives' centroids are binned
// along each axis and the split with the lowest surface-area cost is taken; a node
// becomes a leaf when no split is cheaper than intersecting all of its primitives (and it
// holds at most leaf_size). The top levels are built first; their subtrees are built on
// all cores and appended in order. Children of a node are stored as a pair. Primitive
// boxes are widened by accel_margin so that box tests never lose a hit at a vertex.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "accel/accel.h"
#include "accel/build_tasks.h"

namespace ot {
namespace {

constexpr int kTaskDepth = 3;
constexpr int kMaxDepth = 60;
static_assert(kMaxDepth + 1 <= OT_BVH_STACK_WORDS, "trace_bvh.glsl's stack holds height + 1 words");
constexpr float kTraversalCost = 1.0f;

struct Prim {
  Aabb box;
  vec3 centroid;
  std::uint32_t id;
};

using Subtree = ot::Subtree<gpu::BvhNode>;

struct Task {
  std::size_t slot;
  std::size_t begin, end;
};

struct Split {
  int axis = -1;
  float position = 0.0f;
  float cost = kInf;
};

class BvhBuilder {
public:
  BvhBuilder(const GpuScene& scene, const BvhParams& params) : scene_(scene), params_(params) {}

  Accel build() {
    Accel accel;
    accel.kind = AccelKind::Bvh;
    Aabb bounds;
    for (std::uint32_t i = 0; i < scene_.prim_count(); ++i) {
      if (!scene_.valid_prim(i)) continue;
      Aabb b = scene_.prim_bounds(i);
      bounds.grow(b);
      prims_.push_back({b, b.center(), i});
    }
    const vec3 margin(accel_margin(bounds));
    for (Prim& p : prims_) p.box = {p.box.min - margin, p.box.max + margin};
    accel.stats.skipped_degenerate = scene_.prim_count() - static_cast<std::uint32_t>(prims_.size());
    Subtree top;
    std::vector<Task> tasks;
    build_node(top, 0, 0, prims_.size(), 0, &tasks);
    std::vector<Subtree> subtrees(tasks.size());
    run_tasks(tasks, subtrees);
    reserve_for_subtrees(top, subtrees);
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      append_subtree(top, tasks[i].slot, subtrees[i], [](const gpu::BvhNode& n) { return n.count == OT_BVH_INTERIOR; });
    }
    accel.bvh_nodes = std::move(top.nodes);
    accel.prim_indices = std::move(top.indices);
    accel.bounds =
        prims_.empty() ? Aabb{vec3(0.0f), vec3(0.0f)} : Aabb{accel.bvh_nodes[0].bmin, accel.bvh_nodes[0].bmax};
    return accel;
  }

private:
  // One pass over the node's primitives bins their centroids along all three axes at
  // once; then a sweep per axis prices each of the bins - 1 planes by SAH. Small nodes
  // use fewer bins (no more than they have primitives). An axis is binned only where
  // bins / extent is finite (a tiny extent overflows it), and bin indices are clamped.
  Split find_split(std::size_t begin, std::size_t end, const Aabb& centroids) const {
    constexpr int kMaxBins = 64;
    const std::size_t count_all = end - begin;
    const int bins = static_cast<int>(
        std::clamp<std::size_t>(std::min<std::size_t>(count_all, static_cast<std::size_t>(params_.bins)), 2, kMaxBins));
    struct Bin {  // no default member initialisers: only `bins` of them are set up
      vec3 lo, hi;
      std::uint32_t count;
    };
    std::array<std::array<Bin, kMaxBins>, 3> bin;
    for (auto& axis_bins : bin) {
      for (int b = 0; b < bins; ++b) axis_bins[b] = {vec3(kInf), vec3(-kInf), 0u};
    }
    vec3 scale(0.0f);  // bins per unit of each axis; 0: the axis is not split
    for (int axis = 0; axis < 3; ++axis) {
      const float extent = centroids.max[axis] - centroids.min[axis];
      const float s = static_cast<float>(bins) / extent;
      scale[axis] = extent > 0.0f && std::isfinite(extent) && std::isfinite(s) ? s : 0.0f;
    }
    const auto bin_of = [&](const vec3& c, int axis) {
      const float f = (c[axis] - centroids.min[axis]) * scale[axis];
      return static_cast<int>(std::clamp(f, 0.0f, static_cast<float>(bins - 1)));
    };
    for (std::size_t i = begin; i < end; ++i) {
      const Prim& p = prims_[i];
      for (int axis = 0; axis < 3; ++axis) {
        int b = bin_of(p.centroid, axis);
        Bin& target = bin[axis][b];
        target.lo = glm::min(target.lo, p.box.min);
        target.hi = glm::max(target.hi, p.box.max);
        ++target.count;
      }
    }
    Split best;
    for (int axis = 0; axis < 3; ++axis) {
      if (scale[axis] == 0.0f) continue;
      // Sweep from the right for the cost of the right side of each plane.
      std::array<float, kMaxBins> right_cost;
      Aabb acc;
      std::uint32_t count = 0;
      for (int b = bins - 1; b > 0; --b) {
        acc.grow(Aabb{bin[axis][b].lo, bin[axis][b].hi});
        count += bin[axis][b].count;
        right_cost[b] = count ? acc.surface_area() * static_cast<float>(count) : 0.0f;
      }
      acc = Aabb{};
      count = 0;
      for (int b = 0; b < bins - 1; ++b) {
        acc.grow(Aabb{bin[axis][b].lo, bin[axis][b].hi});
        count += bin[axis][b].count;
        float cost = (count ? acc.surface_area() * static_cast<float>(count) : 0.0f) + right_cost[b + 1];
        if (count > 0 && count < count_all && cost < best.cost) {
          best = {axis, centroids.min[axis] + static_cast<float>(b + 1) / scale[axis], cost};
        }
      }
    }
    return best;
  }

  void make_leaf(Subtree& st, std::size_t slot, const Aabb& box, std::size_t begin, std::size_t end) const {
    st.nodes[slot] = {box.min, static_cast<std::uint32_t>(st.indices.size()), box.max,
                      static_cast<std::uint32_t>(end - begin)};
    const auto first = static_cast<std::ptrdiff_t>(st.indices.size());
    for (std::size_t i = begin; i < end; ++i) st.indices.push_back(prims_[i].id);
    // Ascending, so that a leaf's triangles come before its spheres (leaf.glsl).
    std::sort(st.indices.begin() + first, st.indices.end());
  }

  void build_node(Subtree& st, std::size_t slot, std::size_t begin, std::size_t end, int depth,
                  std::vector<Task>* tasks) {
    Aabb box, centroids;
    for (std::size_t i = begin; i < end; ++i) {
      box.grow(prims_[i].box);
      centroids.grow(prims_[i].centroid);
    }
    if (end == begin) box = {vec3(0.0f), vec3(0.0f)};
    const std::size_t count = end - begin;
    if (tasks && depth == kTaskDepth && count > 1) {
      st.nodes[slot] = {box.min, 0u, box.max, OT_BVH_INTERIOR};
      tasks->push_back({slot, begin, end});
      return;
    }
    if (count <= 1 || depth >= kMaxDepth) {
      make_leaf(st, slot, box, begin, end);
      return;
    }
    Split split = find_split(begin, end, centroids);
    float leaf_cost = static_cast<float>(count) * box.surface_area();
    float split_cost = kTraversalCost * box.surface_area() + split.cost;
    std::size_t mid;
    if (split.axis < 0) {
      // All centroids coincide: halve by order, unless few enough for one leaf.
      if (count <= static_cast<std::size_t>(params_.leaf_size)) {
        make_leaf(st, slot, box, begin, end);
        return;
      }
      mid = begin + count / 2;
    } else {
      if (count <= static_cast<std::size_t>(params_.leaf_size) && leaf_cost <= split_cost) {
        make_leaf(st, slot, box, begin, end);
        return;
      }
      auto it = std::partition(prims_.begin() + begin, prims_.begin() + end,
                               [&](const Prim& p) { return p.centroid[split.axis] < split.position; });
      mid = static_cast<std::size_t>(it - prims_.begin());
      if (mid == begin || mid == end) mid = begin + count / 2;
    }
    const auto base = static_cast<std::uint32_t>(st.nodes.size());
    st.nodes.resize(base + 2);
    st.nodes[slot] = {box.min, base, box.max, OT_BVH_INTERIOR};
    build_node(st, base, begin, mid, depth + 1, tasks);
    build_node(st, base + 1, mid, end, depth + 1, tasks);
  }

  void run_tasks(const std::vector<Task>& tasks, std::vector<Subtree>& out) {
    parallel_for(tasks.size(), params_.threads, [&](std::size_t i, unsigned) {
      build_node(out[i], 0, tasks[i].begin, tasks[i].end, kTaskDepth, nullptr);
    });
  }

  const GpuScene& scene_;
  const BvhParams& params_;
  std::vector<Prim> prims_;
};

void fill_bvh_stats(Accel& accel) {
  AccelStats& s = accel.stats;
  const auto& nodes = accel.bvh_nodes;
  std::vector<std::uint32_t> depth(nodes.size(), 0);
  s.nodes = nodes.size();
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const gpu::BvhNode& n = nodes[i];
    if (n.count == OT_BVH_INTERIOR) {
      depth[n.first] = depth[n.first + 1] = depth[i] + 1;
      continue;
    }
    ++s.leaves;
    s.empty_leaves += n.count == 0;
    s.references += n.count;
    s.max_leaf = std::max<std::uint64_t>(s.max_leaf, n.count);
    s.height = std::max(s.height, depth[i]);
  }
  s.bytes = nodes.size() * sizeof(gpu::BvhNode) + accel.prim_indices.size() * sizeof(std::uint32_t);
}

}  // namespace

Accel build_bvh(const GpuScene& scene, const BvhParams& params) {
  auto start = std::chrono::steady_clock::now();
  BvhParams p = params;
  p.leaf_size = std::max(p.leaf_size, 1);
  Accel accel = BvhBuilder(scene, p).build();
  accel.stats.kind = AccelKind::Bvh;
  fill_bvh_stats(accel);
  accel.stats.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return accel;
}

}  // namespace ot
