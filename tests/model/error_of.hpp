#pragma once
// The message of the exception f throws, or "(no error)": for tests of exact error texts.
// Shared by the model, control, guidance and scenario tests (header only).

#include <exception>
#include <functional>
#include <string>

namespace lfc::test {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace lfc::test
