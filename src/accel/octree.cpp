// Octree build (thesis ch. 3): the few primitives that span much of the scene go to the
// root list (accel.h), which every ray tests first; the root is the bounding box of the
// rest. A node holding more than leaf_size primitives (and shallower than max_depth)
// splits into 8 equal children, and only the parent's primitives are tested against them,
// exactly (overlap.h) against child boxes widened by a small margin, so that rounding in
// the traversal can never lose a primitive. Interior nodes keep no primitive lists. Every
// node gets a content box (layout.h): a leaf's bounds its primitives clipped to its cell,
// an interior node's the union of its children's, so that the traversal can pass over the
// empty part of a cell. The top two levels are built first; their 64 subtrees are built
// on all cores and appended in order.
#include <algorithm>
#include <array>
#include <chrono>
#include <memory>
#include <optional>
#include <tuple>

#include "accel/accel.h"
#include "accel/build_tasks.h"
#include "accel/overlap.h"

namespace ot {
namespace {

constexpr int kTaskDepth = 2;
static_assert(kOctreeMaxDepth + 1 <= OT_OCTREE_STACK_WORDS, "trace_octree.glsl's stack holds height + 1 words");
// The traversal's stack words keep a child group (first / 8) in 24 bits: 2^27 nodes, less
// a margin for the nodes that threads add after the limit is seen.
constexpr std::size_t kMaxNodes = (std::size_t(1) << 27) - (std::size_t(1) << 16);

using Subtree = ot::Subtree<gpu::OctreeNode>;

struct Task {
  std::size_t slot;
  Aabb box;
  std::vector<std::uint32_t> prims;
  int stalled;  // levels above it in a row whose split left every primitive in every child that got any
};

// Splits in a row that leave every primitive in every child that gets one before a node
// stops splitting: coplanar overlapping triangles would otherwise fill their plane with
// cells down to the depth limit. (A split or two like that can still pay, the children's
// content boxes being tighter: three in a row leave the trees of the thesis's scenes as
// they were without the rule.)
constexpr int kMaxStalledSplits = 3;

Aabb child_box(const Aabb& box, unsigned c) {
  vec3 mid = box.center();
  Aabb b;
  b.min = vec3(c & 4u ? mid.x : box.min.x, c & 2u ? mid.y : box.min.y, c & 1u ? mid.z : box.min.z);
  b.max = vec3(c & 4u ? box.max.x : mid.x, c & 2u ? box.max.y : mid.y, c & 1u ? box.max.z : mid.z);
  return b;
}

constexpr float kBoxSteps = float(1u << OT_OCTREE_BOX_BITS);

// A content box on its cell's grid (layout.h), rounded outwards and one step wider on
// each side, so that rounding here never shrinks it.
std::pair<std::uint32_t, std::uint32_t> encode_box(const Aabb& cell, const Aabb& content) {
  const vec3 scale = kBoxSteps / cell.extent();
  auto pack = [&](vec3 k) {
    glm::uvec3 q(glm::clamp(k, vec3(0.0f), vec3(kBoxSteps - 1.0f)));
    return q.x | q.y << OT_OCTREE_BOX_BITS | q.z << (2u * OT_OCTREE_BOX_BITS);
  };
  return {pack(glm::floor((content.min - cell.min) * scale) - 1.0f), pack(glm::ceil((content.max - cell.min) * scale))};
}

class OctreeBuilder {
public:
  OctreeBuilder(const GpuScene& scene, const OctreeParams& params) : scene_(scene), params_(params) {}

  Accel build() {
    Accel accel;
    accel.kind = AccelKind::Octree;
    std::vector<std::uint32_t> prims = collect_prims(accel);
    Subtree top;
    accel.root_list = take_root_list(prims);
    accel.bounds = root_box(prims);
    std::vector<Task> tasks;
    auto scratch = std::make_unique<Scratch>();
    build_node(top, 0, accel.bounds, prims, 0, 0, &tasks, *scratch);
    std::vector<Subtree> subtrees(tasks.size());
    std::vector<Aabb> task_content(tasks.size());
    run_tasks(tasks, subtrees, task_content);
    std::vector<int> task_at(top.nodes.size(), -1);  // the task whose subtree lands in a slot
    for (std::size_t i = 0; i < tasks.size(); ++i) task_at[tasks[i].slot] = static_cast<int>(i);
    top_content(top, 0, accel.bounds, task_at, task_content);
    reserve_for_subtrees(top, subtrees);
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      append_subtree(top, tasks[i].slot, subtrees[i],
                     [](const gpu::OctreeNode& n) { return n.count >= OT_OCTREE_INTERIOR; });
    }
    accel.octree_nodes = std::move(top.nodes);
    accel.prim_indices = std::move(top.indices);
    return accel;
  }

private:
  // The content boxes of the top levels' interior nodes, once the tasks below them are
  // built: as in build_node, the union of their children's.
  Aabb top_content(Subtree& top, std::size_t slot, const Aabb& cell, const std::vector<int>& task_at,
                   const std::vector<Aabb>& task_content) const {
    if (task_at[slot] >= 0) return task_content[static_cast<std::size_t>(task_at[slot])];
    gpu::OctreeNode& n = top.nodes[slot];
    if (n.count < OT_OCTREE_INTERIOR) return n.count > 0 ? octree_content_box(cell, n) : Aabb{};
    Aabb content;
    for (unsigned c = 0; c < 8; ++c)
      content.grow(top_content(top, n.first + c, child_box(cell, c), task_at, task_content));
    std::tie(n.box_lo, n.box_hi) = encode_box(cell, content);
    return content;
  }

  // The valid primitives and their boxes.
  std::vector<std::uint32_t> collect_prims(Accel& accel) {
    std::vector<std::uint32_t> prims;
    boxes_.resize(scene_.prim_count());
    for (std::uint32_t i = 0; i < scene_.prim_count(); ++i) {
      if (!scene_.valid_prim(i)) continue;
      boxes_[i] = scene_.prim_bounds(i);
      prims.push_back(i);
    }
    accel.stats.skipped_degenerate = scene_.prim_count() - static_cast<std::uint32_t>(prims.size());
    return prims;
  }

  // Moves the root list out of prims and returns it, ascending (triangles first, as in a
  // leaf): the primitives whose box spans at least half the scene's box on two axes, the
  // root_list largest of them (by box area; ties by id).
  std::vector<std::uint32_t> take_root_list(std::vector<std::uint32_t>& prims) const {
    Aabb scene_box;
    for (std::uint32_t prim : prims) scene_box.grow(boxes_[prim]);
    const vec3 half = 0.5f * scene_box.extent();
    std::vector<std::uint32_t> list;
    for (std::uint32_t prim : prims) {
      const vec3 e = boxes_[prim].extent();
      if (int(e.x >= half.x) + int(e.y >= half.y) + int(e.z >= half.z) >= 2) list.push_back(prim);
    }
    std::stable_sort(list.begin(), list.end(), [&](std::uint32_t a, std::uint32_t b) {
      return boxes_[a].surface_area() > boxes_[b].surface_area();
    });
    list.resize(std::min(list.size(), static_cast<std::size_t>(params_.root_list)));
    std::sort(list.begin(), list.end());
    std::erase_if(prims, [&](std::uint32_t prim) { return std::binary_search(list.begin(), list.end(), prim); });
    return list;
  }

  // The root box: the primitives' bounds widened by two margins (and sets the margin).
  Aabb root_box(const std::vector<std::uint32_t>& prims) {
    Aabb bounds;
    for (std::uint32_t prim : prims) bounds.grow(boxes_[prim]);
    if (prims.empty()) bounds = {vec3(0.0f), vec3(0.0f)};
    margin_ = accel_margin(bounds);
    return {bounds.min - vec3(2.0f * margin_), bounds.max + vec3(2.0f * margin_)};
  }

  // Distributes a node's primitives over its children. A primitive whose box reaches only
  // one child's half on every axis belongs to that child alone; the others are tested
  // exactly against the children their box reaches (boxes widened by the margin).
  void split(const Aabb& box, const std::vector<std::uint32_t>& prims,
             std::array<std::vector<std::uint32_t>, 8>& out) const {
    const vec3 mid = box.center();
    const vec3 half = 0.25f * box.extent() + vec3(margin_);  // children's half extents, widened
    for (std::uint32_t prim : prims) {
      const Aabb& b = boxes_[prim];
      glm::uvec3 lo, hi;
      for (int k = 0; k < 3; ++k) {
        lo[k] = b.min[k] <= mid[k] + margin_ ? 0u : 1u;
        hi[k] = b.max[k] >= mid[k] - margin_ ? 1u : 0u;
      }
      if (lo == hi) {
        out[lo.x * 4u + lo.y * 2u + lo.z].push_back(prim);
        continue;
      }
      if (prim < scene_.triangles.size()) {
        const gpu::Triangle& t = scene_.triangles[prim];
        const vec3 v[3] = {t.v0, t.v0 + t.e1, t.v0 + t.e2};
        // A vertex inside a child proves the overlap; the separating-axis test (built once,
        // and only if needed) decides the rest.
        std::optional<TriangleSat> sat;
        float radii[13];
        for_children(box, lo, hi, [&](unsigned c, const Aabb& cell) {
          const Aabb wide{cell.min - vec3(margin_), cell.max + vec3(margin_)};
          bool hit = wide.contains(v[0]) || wide.contains(v[1]) || wide.contains(v[2]);
          if (!hit) {
            if (!sat) {
              sat.emplace(v[0], v[1], v[2]);
              sat->radii(half, radii);
            }
            hit = sat->overlaps(cell.center(), radii);
          }
          if (hit) out[c].push_back(prim);
        });
      } else {
        const gpu::Sphere& sp = scene_.spheres[prim - scene_.triangles.size()];
        for_children(box, lo, hi, [&](unsigned c, const Aabb& cell) {
          if (sphere_overlaps_box(sp.center, sp.radius, {cell.min - vec3(margin_), cell.max + vec3(margin_)})) {
            out[c].push_back(prim);
          }
        });
      }
    }
  }

  template <class F>
  static void for_children(const Aabb& box, glm::uvec3 lo, glm::uvec3 hi, F&& f) {
    for (unsigned x = lo.x; x <= hi.x; ++x) {
      for (unsigned y = lo.y; y <= hi.y; ++y) {
        for (unsigned z = lo.z; z <= hi.z; ++z) {
          unsigned c = x * 4u + y * 2u + z;
          f(c, child_box(box, c));
        }
      }
    }
  }

  // Returns the leaf's content box as the traversal decodes it (empty for an empty leaf).
  Aabb make_leaf(Subtree& st, std::size_t slot, const Aabb& cell, const std::vector<std::uint32_t>& prims) const {
    auto [lo, hi] = leaf_box(cell, prims);
    gpu::OctreeNode& n = st.nodes[slot];
    n = {static_cast<std::uint32_t>(st.indices.size()), static_cast<std::uint32_t>(prims.size()), lo, hi};
    st.indices.insert(st.indices.end(), prims.begin(), prims.end());
    return prims.empty() ? Aabb{} : octree_content_box(cell, n);
  }

  // A leaf's content box (layout.h): its primitives clipped to its cell, widened by two
  // margins (the traversal's rounding, as for the cells) and rounded outwards to the
  // 1/1024 grid of the cell, one more step on each side. Primitives inside the cell come
  // first (their bounds are their part in it); one that reaches out of the cell is clipped
  // only if its bounds cut to the cell would widen the box (clipping is most of the cost).
  std::pair<std::uint32_t, std::uint32_t> leaf_box(const Aabb& cell, const std::vector<std::uint32_t>& prims) const {
    const Aabb wide{cell.min - vec3(margin_), cell.max + vec3(margin_)};
    auto cut = [&](std::uint32_t prim) {
      return Aabb{glm::max(boxes_[prim].min, wide.min), glm::min(boxes_[prim].max, wide.max)};
    };
    auto inside = [&](std::uint32_t prim) { return wide.contains(boxes_[prim]); };
    Aabb content;
    for (std::uint32_t prim : prims) {
      if (inside(prim)) content.grow(boxes_[prim]);
    }
    for (std::uint32_t prim : prims) {
      if (inside(prim) || content.contains(cut(prim))) continue;
      if (prim < scene_.triangles.size()) {
        const gpu::Triangle& t = scene_.triangles[prim];
        content.grow(clipped_triangle_bounds(t.v0, t.v0 + t.e1, t.v0 + t.e2, wide));
      } else {
        content.grow(cut(prim));
      }
    }
    if (content.empty()) content = cell;
    return encode_box(cell, {content.min - vec3(2.0f * margin_), content.max + vec3(2.0f * margin_)});
  }

  // Children's primitive lists, one set per depth, reused from node to node (depth first:
  // a node's lists stay intact while its children use the next depth's). Sized once, so
  // that references into it stay valid.
  struct Scratch {
    std::array<std::array<std::vector<std::uint32_t>, 8>, kOctreeMaxDepth + 1> levels;
  };

  // Builds the node in st.nodes[slot] and returns its content box: a leaf's as decoded,
  // an interior node's the union of its children's, encoded into it (layout.h). A node
  // left to a task, and the top-level nodes above it, get their boxes once the tasks are
  // built (top_content).
  Aabb build_node(Subtree& st, std::size_t slot, const Aabb& box, std::vector<std::uint32_t>& prims, int depth,
                  int stalled, std::vector<Task>* tasks, Scratch& scratch) {
    if (prims.size() <= static_cast<std::size_t>(params_.leaf_size) || depth >= params_.max_depth ||
        node_count_.load(std::memory_order_relaxed) > kMaxNodes) {
      return make_leaf(st, slot, box, prims);
    }
    if (tasks && depth == kTaskDepth) {
      tasks->push_back({slot, box, std::move(prims), stalled});
      return {};
    }
    std::array<std::vector<std::uint32_t>, 8>& children = scratch.levels[static_cast<std::size_t>(depth)];
    for (auto& c : children) c.clear();
    split(box, prims, children);
    std::size_t total = 0;
    for (const auto& c : children) total += c.size();
    // Splitting that copies (nearly) every primitive into every child does not help.
    if (total > 4 * prims.size()) return make_leaf(st, slot, box, prims);
    const bool progress = std::any_of(children.begin(), children.end(),
                                      [&](const auto& c) { return !c.empty() && c.size() < prims.size(); });
    stalled = progress ? 0 : stalled + 1;
    if (stalled >= kMaxStalledSplits) return make_leaf(st, slot, box, prims);
    const auto base = static_cast<std::uint32_t>(st.nodes.size());
    st.nodes.resize(base + 8);
    node_count_.fetch_add(8, std::memory_order_relaxed);
    std::uint32_t mask = 0;
    for (unsigned c = 0; c < 8; ++c) mask |= children[c].empty() ? 0u : 1u << c;
    Aabb content;
    for (unsigned c = 0; c < 8; ++c) {
      content.grow(build_node(st, base + c, child_box(box, c), children[c], depth + 1, stalled, tasks, scratch));
    }
    auto [lo, hi] = encode_box(box, content);  // above tasks: redone by top_content
    st.nodes[slot] = {base, OT_OCTREE_INTERIOR | mask, lo, hi};
    return content;
  }

  void run_tasks(std::vector<Task>& tasks, std::vector<Subtree>& out, std::vector<Aabb>& content) {
    std::vector<std::unique_ptr<Scratch>> scratch(worker_count(tasks.size(), params_.threads));
    for (auto& s : scratch) s = std::make_unique<Scratch>();
    parallel_for(tasks.size(), params_.threads, [&](std::size_t i, unsigned worker) {
      content[i] =
          build_node(out[i], 0, tasks[i].box, tasks[i].prims, kTaskDepth, tasks[i].stalled, nullptr, *scratch[worker]);
    });
  }

  const GpuScene& scene_;
  const OctreeParams& params_;
  std::vector<Aabb> boxes_;
  float margin_ = 0.0f;
  std::atomic<std::size_t> node_count_{1};
};

void fill_octree_stats(Accel& accel) {
  AccelStats& s = accel.stats;
  const auto& nodes = accel.octree_nodes;
  std::vector<std::uint32_t> depth(nodes.size(), 0);
  s.nodes = nodes.size();
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const gpu::OctreeNode& n = nodes[i];
    if (n.count >= OT_OCTREE_INTERIOR) {
      for (unsigned c = 0; c < 8; ++c) depth[n.first + c] = depth[i] + 1;
      continue;
    }
    ++s.leaves;
    s.empty_leaves += n.count == 0;
    s.references += n.count;
    s.max_leaf = std::max<std::uint64_t>(s.max_leaf, n.count);
    s.height = std::max(s.height, depth[i]);
  }
  s.root_list = accel.root_list.size();
  s.bytes = nodes.size() * sizeof(gpu::OctreeNode) +
            (accel.prim_indices.size() + accel.root_list.size()) * sizeof(std::uint32_t);
}

}  // namespace

Aabb octree_content_box(const Aabb& cell, const gpu::OctreeNode& node) {
  auto unpack = [](std::uint32_t bits, float offset) {
    glm::uvec3 k(bits, bits >> OT_OCTREE_BOX_BITS, bits >> (2u * OT_OCTREE_BOX_BITS));
    return (vec3(k & glm::uvec3((1u << OT_OCTREE_BOX_BITS) - 1u)) + offset) / kBoxSteps;
  };
  return {cell.min + cell.extent() * unpack(node.box_lo, 0.0f), cell.min + cell.extent() * unpack(node.box_hi, 1.0f)};
}

Accel build_octree(const GpuScene& scene, const OctreeParams& params) {
  auto start = std::chrono::steady_clock::now();
  OctreeParams p = params;
  p.max_depth = std::clamp(p.max_depth, 0, kOctreeMaxDepth);
  p.leaf_size = std::max(p.leaf_size, 1);
  p.root_list = std::clamp(p.root_list, 0, OT_ROOT_LIST_MAX);
  Accel accel = OctreeBuilder(scene, p).build();
  accel.stats.kind = AccelKind::Octree;
  fill_octree_stats(accel);
  accel.stats.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return accel;
}

}  // namespace ot
