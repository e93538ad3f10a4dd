// What the octree and BVH builders share: the top levels are built first and leave tasks
// (subtrees still to build); the tasks run on all cores, each into a Subtree of its own
// with its root at slot 0; the subtrees are then appended in order, which makes the
// result independent of the number of threads.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace ot {

template <class Node>
struct Subtree {
  std::vector<Node> nodes{Node{}};
  std::vector<std::uint32_t> indices;
};

// How many threads parallel_for uses for `count` tasks (threads 0: all cores).
inline unsigned worker_count(std::size_t count, int threads) {
  unsigned n = threads > 0 ? static_cast<unsigned>(threads) : std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(n, count)));
}

// Calls body(i, worker) for every i < count on worker_count(count, threads) threads;
// `worker` (< worker_count) lets each thread keep scratch memory of its own.
template <class Body>
void parallel_for(std::size_t count, int threads, Body&& body) {
  std::atomic<std::size_t> next{0};
  auto worker = [&](unsigned w) {
    for (std::size_t i = next++; i < count; i = next++) body(i, w);
  };
  const unsigned n = worker_count(count, threads);
  std::vector<std::thread> pool;
  for (unsigned w = 1; w < n; ++w) pool.emplace_back(worker, w);
  worker(0);
  for (auto& t : pool) t.join();
}

// Makes room in `top` for all of `subs`, so that appending them moves nothing.
template <class Node>
void reserve_for_subtrees(Subtree<Node>& top, const std::vector<Subtree<Node>>& subs) {
  std::size_t nodes = top.nodes.size(), indices = top.indices.size();
  for (const Subtree<Node>& sub : subs) {
    nodes += sub.nodes.size() - 1;
    indices += sub.indices.size();
  }
  top.nodes.reserve(nodes);
  top.indices.reserve(indices);
}

// Appends `sub` so that its root lands in top.nodes[slot]: interior nodes' child indices
// move with the nodes, leaves' primitive ranges with the indices.
template <class Node, class IsInterior>
void append_subtree(Subtree<Node>& top, std::size_t slot, const Subtree<Node>& sub, IsInterior is_interior) {
  const auto node_base = static_cast<std::uint32_t>(top.nodes.size()) - 1u;
  const auto index_base = static_cast<std::uint32_t>(top.indices.size());
  auto remap = [&](Node n) {
    n.first += is_interior(n) ? node_base : index_base;
    return n;
  };
  top.nodes[slot] = remap(sub.nodes[0]);
  for (std::size_t i = 1; i < sub.nodes.size(); ++i) top.nodes.push_back(remap(sub.nodes[i]));
  top.indices.insert(top.indices.end(), sub.indices.begin(), sub.indices.end());
}

}  // namespace ot
