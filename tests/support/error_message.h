// The message of the ot::Error a call throws, or "(no error)": for tests that check what
// a bad input's one-line error names.
#pragma once
#include <functional>
#include <string>

#include "core/error.h"

namespace ot::test {

inline std::string error_message(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace ot::test
