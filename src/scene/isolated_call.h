// Isolated calls: a function run in a forked child process under a time limit (and, by
// the child's own set-up, an address-space limit), whose answer comes back as bytes through
// a pipe. A crash, a hang or an exhausted memory budget in the child becomes an ot::Error
// naming the input, so that code which may abort or loop on malformed input (assimp) cannot
// take the caller down with it.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

namespace ot {

// How errors describe the child: "the mesh importer process", "the mesh importer (assimp)".
struct IsolatedTask {
  std::string name;           // the input the errors name first (a file)
  std::string process;        // "the mesh importer process"
  std::string worker;         // "the mesh importer (assimp)"
  std::string doing;          // "importing the mesh" (for running out of memory)
  double limit_seconds = 60;  // the child is killed after this long
};

// Runs `child_setup` and then `work` in a child process and returns the bytes `work`
// returned. An ot::Error thrown in the child is thrown again here with its message; any
// other exception, a crash, a non-zero exit or the time limit is an ot::Error naming
// task.name.
std::string run_isolated(const IsolatedTask& task, const std::function<void()>& child_setup,
                         const std::function<std::string()>& work);

// Limits the calling process's address space to what it uses now plus 2 GiB plus
// `per_byte` bytes per byte of input, so an allocation beyond it fails (std::bad_alloc).
// Does nothing under AddressSanitizer, whose shadow memory rules out such a limit.
void limit_address_space(std::uintmax_t input_bytes, std::uintmax_t per_byte);

}  // namespace ot
