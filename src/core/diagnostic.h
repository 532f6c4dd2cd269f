#pragma once
/// \file Diagnostics that read like compiler output, and Result<T> that carries one on failure.

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace tocsim::core {

/// What kind of failure a diagnostic reports; it decides the process exit code.
enum class ErrorKind {
  kBadInput,  ///< the user's file or command line is wrong: exit code 2
  kInternal,  ///< the simulation failed or a bug was hit: exit code 1
};

/// One error, located in a user's file where possible:
/// `worlds/six.yaml:14: error: graph.edges[2]: robot 7 does not exist (the world has 6 robots)`.
struct Diagnostic {
  ErrorKind kind = ErrorKind::kBadInput;
  std::string file;  ///< path as the user gave it; empty when there is no file
  int line = 0;      ///< 1-based; 0 when unknown
  std::string key;   ///< dotted key path, such as `graph.edges[2]`; may be empty
  std::string message;

  /// The one-line form `file:line: error: key: message`, omitting empty parts.
  std::string ToString() const;
  /// Exit code for this kind: 2 for bad input, 1 for internal failure.
  int exit_code() const { return kind == ErrorKind::kBadInput ? 2 : 1; }
};

/// Builds a bad-input diagnostic.
Diagnostic BadInput(std::string file, int line, std::string key, std::string message);
/// Builds an internal-failure diagnostic (simulation anomaly, I/O failure).
Diagnostic Internal(std::string message);

/// A value or a diagnostic. Returned across module boundaries where input is untrusted.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::move(value)) {}           // NOLINT: implicit by design
  Result(Diagnostic error) : data_(std::move(error)) {}  // NOLINT: implicit by design

  bool ok() const { return std::holds_alternative<T>(data_); }
  explicit operator bool() const { return ok(); }
  T& value() & { return std::get<T>(data_); }
  const T& value() const& { return std::get<T>(data_); }
  T&& value() && { return std::get<T>(std::move(data_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() { return value(); }
  const Diagnostic& error() const { return std::get<Diagnostic>(data_); }

 private:
  std::variant<T, Diagnostic> data_;
};

/// Result for operations with no value.
struct Ok {};
using Status = Result<Ok>;

}  // namespace tocsim::core
