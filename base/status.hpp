// Errors as values: a small canonical code set plus a message naming the field that is wrong.
//   Result<Bundle> r = load_bundle(dir);
//   if (!r) { log(r.status().message()); return r.status(); }
// Thread safety: plain values; safe to copy between threads. Constructing a non-ok Status
// allocates its message, so the hot path reports errors through preallocated codes instead.
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <utility>

namespace curbside {

// The same codes travel in the IDL's status fields (idl/curbside.idl, StatusCode).
enum class ErrorCode {
  ok = 0,
  invalid_argument,   // the caller's input is wrong (bad field, NaN, wrong size)
  not_found,          // a file, key or tensor does not exist
  unavailable,        // a resource is temporarily missing (overload, not started)
  deadline_exceeded,  // too late to be useful
  internal,           // a bug or a corrupted invariant on our side
};

[[nodiscard]] const char* to_string(ErrorCode code) noexcept;

class [[nodiscard]] Status {
 public:
  Status() = default;  // ok
  Status(ErrorCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status ok_status() { return Status(); }
  bool ok() const noexcept { return code_ == ErrorCode::ok; }
  ErrorCode code() const noexcept { return code_; }
  const std::string& message() const noexcept { return message_; }
  // "invalid_argument: attention[3] is NaN"
  std::string to_string() const;

 private:
  ErrorCode code_ = ErrorCode::ok;
  std::string message_;
};

inline Status invalid_argument(std::string m) { return {ErrorCode::invalid_argument, std::move(m)}; }
inline Status not_found(std::string m) { return {ErrorCode::not_found, std::move(m)}; }
inline Status unavailable(std::string m) { return {ErrorCode::unavailable, std::move(m)}; }
inline Status deadline_exceeded(std::string m) { return {ErrorCode::deadline_exceeded, std::move(m)}; }
inline Status internal_error(std::string m) { return {ErrorCode::internal, std::move(m)}; }

// A value or the Status that explains why there is none.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}                                  // NOLINT: implicit by design
  Result(Status status) : status_(std::move(status)) { assert(!status_.ok()); }  // NOLINT

  bool ok() const noexcept { return value_.has_value(); }
  explicit operator bool() const noexcept { return ok(); }
  const Status& status() const noexcept { return status_; }

  T& value() & {
    assert(ok());
    return *value_;
  }
  const T& value() const& {
    assert(ok());
    return *value_;
  }
  T&& value() && {
    assert(ok());
    return std::move(*value_);
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace curbside

// Propagates a non-ok Status from an expression returning Status.
#define CURBSIDE_RETURN_IF_ERROR(expr)                   \
  do {                                                   \
    ::curbside::Status curbside_status_ = (expr);        \
    if (!curbside_status_.ok()) return curbside_status_; \
  } while (0)
