// Errors as values: a Status is "ok" or a list of problems, each a sentence an operator can act on;
// a Result<T> is a T or the Status that says why there is none. Used where every problem should be
// reported at once (parameter loading collects all of them instead of stopping at the first).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace sar_slam::core {

/// Thrown by Result<T>::value() when the result holds an error; what() is Status::message().
class StatusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Status {
 public:
  /// An ok status.
  Status() = default;
  static Status Ok() { return {}; }
  /// A failed status with one problem.
  static Status Error(std::string problem) {
    Status status;
    status.Add(std::move(problem));
    return status;
  }

  bool ok() const { return problems_.empty(); }
  /// Every problem, in the order found.
  const std::vector<std::string>& problems() const { return problems_; }
  /// The problems, one per line; "" when ok.
  std::string message() const {
    std::string text;
    for (const std::string& problem : problems_) {
      if (!text.empty()) text += '\n';
      text += problem;
    }
    return text;
  }

  void Add(std::string problem) { problems_.push_back(std::move(problem)); }
  void Add(const Status& other) { problems_.insert(problems_.end(), other.problems_.begin(), other.problems_.end()); }

 private:
  std::vector<std::string> problems_;
};

template <typename T>
class Result {
 public:
  /// A successful result.
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit, so `return options;` reads naturally
  /// A failed result. @throws std::invalid_argument if `status` is ok (a failure needs a reason).
  Result(Status status) : status_(std::move(status)) {  // NOLINT: implicit, so `return status;` works
    if (status_.ok()) throw std::invalid_argument("Result built from an ok Status without a value");
  }

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  /// The problems, one per line; "" when ok.
  std::string error() const { return status_.message(); }

  /// The value. @throws StatusError carrying error() when the result failed.
  const T& value() const& {
    if (!ok()) throw StatusError(status_.message());
    return *value_;
  }
  T& value() & {
    if (!ok()) throw StatusError(status_.message());
    return *value_;
  }
  T&& value() && {
    if (!ok()) throw StatusError(status_.message());
    return std::move(*value_);
  }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace sar_slam::core
