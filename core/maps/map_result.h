#pragma once
// MapResult<T>: a value or a message a person can act on. File readers, the plan tools
// and the planner return it instead of throwing, so a bad file or an unreachable goal
// never takes the console down (GUIDE habit 7).

#include <optional>
#include <string>
#include <utility>

namespace cairn::maps {

template <class T>
class MapResult {
 public:
  MapResult(T value) : value_(std::move(value)) {}  // NOLINT: implicit on purpose, `return grid;`
  static MapResult failure(std::string message) {
    MapResult r;
    r.error_ = std::move(message);
    return r;
  }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  const T &value() const & { return *value_; }
  T &value() & { return *value_; }
  T &&value() && { return std::move(*value_); }
  const T *operator->() const { return &*value_; }
  T *operator->() { return &*value_; }
  /// Empty when ok(); otherwise e.g. "map.xml: line 3: GRIDSIZE: expected two numbers".
  const std::string &error() const { return error_; }

 private:
  MapResult() = default;
  std::optional<T> value_;
  std::string error_;
};

/// For operations that produce nothing but may fail (writers).
struct MapStatus {
  std::string error;  ///< empty on success
  bool ok() const { return error.empty(); }
  explicit operator bool() const { return ok(); }
  static MapStatus success() { return {}; }
  static MapStatus failure(std::string message) { return {std::move(message)}; }
};

}  // namespace cairn::maps
