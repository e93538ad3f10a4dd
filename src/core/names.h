// One table of names beside an enum whose enumerators are 0, 1, 2, ...: what the parsers
// accept, the messages list, the viewer's panel offers and the help prints.
#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace ot {

template <class Enum, std::size_t N>
struct NameTable {
  std::array<const char*, N> names;  // names[i] spells the enumerator of value i

  std::string_view name(Enum e) const { return names[static_cast<std::size_t>(e)]; }
  std::optional<Enum> find(std::string_view s) const {
    for (std::size_t i = 0; i < N; ++i)
      if (s == names[i]) return static_cast<Enum>(i);
    return std::nullopt;
  }
  // "a, b or c"
  std::string list() const {
    std::string out;
    for (std::size_t i = 0; i < N; ++i) {
      if (i > 0) out += i + 1 == N ? " or " : ", ";
      out += names[i];
    }
    return out;
  }
};

}  // namespace ot
