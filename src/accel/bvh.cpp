// BVH build by binned SAH (Wald 2007): at each node the primitives' centroids are binned
// along each axis and the split with the lowest surface-area cost is taken; a node
// becomes a leaf when no split is cheaper than intersecting all of its primitives (and it
// holds at most leaf_size). The top levels are built first; their subtrees are built on
// all cores and appended in order. Children of a node are stored as a pair. Primitive
// boxes are widened by accel_margin so that box tests never lose a hit at a vertex.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

#include "accel/accel.h"

namespace ot {
namespace {

constexpr int kTaskDepth = 3;
constexpr int kMaxDepth = 60;  // trace_bvh.glsl's stack holds 64
constexpr float kTraversalCost = 1.0f;

struct Prim {
  Aabb box;
  vec3 centroid;
  std::uint32_t id;
};

struct Subtree {
  std::vector<gpu::BvhNode> nodes{gpu::BvhNode{}};
  std::vector<std::uint32_t> indices;
};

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
    for (std::size_t i = 0; i < tasks.size(); ++i) append(top, tasks[i].slot, subtrees[i]);
    accel.bvh_nodes = std::move(top.nodes);
    accel.prim_indices = std::move(top.indices);
    accel.bounds =
        prims_.empty() ? Aabb{vec3(0.0f), vec3(0.0f)} : Aabb{accel.bvh_nodes[0].bmin, accel.bvh_nodes[0].bmax};
    return accel;
  }

private:
  Split find_split(std::size_t begin, std::size_t end, const Aabb& centroids) const {
    const int bins = std::clamp(params_.bins, 2, 64);
    Split best;
    for (int axis = 0; axis < 3; ++axis) {
      float lo = centroids.min[axis], hi = centroids.max[axis];
      if (!(hi > lo)) continue;
      std::vector<Aabb> bin_box(bins);
      std::vector<std::size_t> bin_count(bins, 0);
      float scale = static_cast<float>(bins) / (hi - lo);
      for (std::size_t i = begin; i < end; ++i) {
        int b = std::min(bins - 1, static_cast<int>((prims_[i].centroid[axis] - lo) * scale));
        bin_box[b].grow(prims_[i].box);
        ++bin_count[b];
      }
      // Sweep from the right to get the cost of the right side of each plane.
      std::vector<float> right_cost(bins, 0.0f);
      Aabb acc;
      std::size_t count = 0;
      for (int b = bins - 1; b > 0; --b) {
        acc.grow(bin_box[b]);
        count += bin_count[b];
        right_cost[b] = count ? acc.surface_area() * static_cast<float>(count) : 0.0f;
      }
      acc = Aabb{};
      count = 0;
      for (int b = 0; b < bins - 1; ++b) {
        acc.grow(bin_box[b]);
        count += bin_count[b];
        float cost = (count ? acc.surface_area() * static_cast<float>(count) : 0.0f) + right_cost[b + 1];
        if (count > 0 && count < end - begin && cost < best.cost) {
          best = {axis, lo + static_cast<float>(b + 1) / scale, cost};
        }
      }
    }
    return best;
  }

  void make_leaf(Subtree& st, std::size_t slot, const Aabb& box, std::size_t begin, std::size_t end) const {
    st.nodes[slot] = {box.min, static_cast<std::uint32_t>(st.indices.size()), box.max,
                      static_cast<std::uint32_t>(end - begin)};
    for (std::size_t i = begin; i < end; ++i) st.indices.push_back(prims_[i].id);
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
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      for (std::size_t i = next++; i < tasks.size(); i = next++) {
        build_node(out[i], 0, tasks[i].begin, tasks[i].end, kTaskDepth, nullptr);
      }
    };
    unsigned n = params_.threads > 0 ? static_cast<unsigned>(params_.threads)
                                     : std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> threads;
    for (unsigned i = 1; i < n; ++i) threads.emplace_back(worker);
    worker();
    for (auto& t : threads) t.join();
  }

  static void append(Subtree& top, std::size_t slot, const Subtree& sub) {
    const auto node_base = static_cast<std::uint32_t>(top.nodes.size()) - 1u;
    const auto index_base = static_cast<std::uint32_t>(top.indices.size());
    auto remap = [&](gpu::BvhNode n) {
      n.first += n.count == OT_BVH_INTERIOR ? node_base : index_base;
      return n;
    };
    top.nodes[slot] = remap(sub.nodes[0]);
    for (std::size_t i = 1; i < sub.nodes.size(); ++i) top.nodes.push_back(remap(sub.nodes[i]));
    top.indices.insert(top.indices.end(), sub.indices.begin(), sub.indices.end());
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
