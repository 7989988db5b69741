// Errors raised by headforge: one exception type whose message names the op, tensor, file or key at fault.
#pragma once
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace hf {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
template <typename... Args>
std::string concat(Args&&... args) {
  std::ostringstream os;
  (os << ... << std::forward<Args>(args));
  return os.str();
}
}  // namespace detail

}  // namespace hf

// HF_CHECK(cond, parts...): throws hf::Error with the parts streamed together when cond is false.
#define HF_CHECK(cond, ...)                                         \
  do {                                                              \
    if (!(cond)) throw ::hf::Error(::hf::detail::concat(__VA_ARGS__)); \
  } while (0)

#define HF_FAIL(...) throw ::hf::Error(::hf::detail::concat(__VA_ARGS__))
