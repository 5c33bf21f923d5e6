#pragma once
// One exception type for every input, configuration or runtime problem bispec reports to the user.
// `where` names the file (or option) the problem is about; main() prints "bispec: where: what".
#include <stdexcept>
#include <string>

namespace bispec {

class Error : public std::runtime_error {
 public:
  Error(std::string where, const std::string& what)
      : std::runtime_error(what), where_(std::move(where)) {}
  explicit Error(const std::string& what) : std::runtime_error(what) {}
  const std::string& where() const noexcept { return where_; }
  // The one-line message shown to the user.
  std::string message() const { return where_.empty() ? what() : where_ + ": " + what(); }

 private:
  std::string where_;
};

}  // namespace bispec
