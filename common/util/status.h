// The one error convention of cfsnav: anything that parses input or touches disk, network or a
// GPU returns a Status (no value) or an Expected<T> (a value or the Status explaining its absence).
// Programmer errors are assertions; exceptions never cross a module boundary.
//
// A Status is an immutable value: a code and a one-line message that already names the place and
// the offending value (e.g. `env.num_uavs = 0: must be in [1, 64]`). Context is added on the way
// up with WithContext(), never by re-wording. Thread-compatible (a value type).
#pragma once

#include <cassert>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace cfsnav {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     // bad input: config, flag, sample, file contents
  kNotFound,            // a file, topic or checkpoint that is not there
  kAlreadyExists,       // e.g. a run directory locked by another learner
  kFailedPrecondition,  // the system is not in a state to do this
  kOutOfRange,          // an index or count past its bound
  kResourceExhausted,   // memory, disk, queue capacity
  kDeadlineExceeded,    // a blocking call ran past its timeout
  kCancelled,           // closed while waiting
  kDataLoss,            // a corrupt file or sample (CRC, truncation)
  kUnavailable,         // a peer or service not reachable
  kInternal,            // a library call failed (DDS, EGL, GL, Bullet, OS)
};

std::string_view StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;  // OK
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return {}; }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

  // "context: message", keeping the code.
  Status WithContext(std::string_view context) const;
  // "CODE_NAME: message", or "OK".
  std::string ToString() const;

  bool operator==(const Status&) const = default;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status InvalidArgument(std::string m) { return {StatusCode::kInvalidArgument, std::move(m)}; }
inline Status NotFound(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
inline Status AlreadyExists(std::string m) { return {StatusCode::kAlreadyExists, std::move(m)}; }
inline Status FailedPrecondition(std::string m) { return {StatusCode::kFailedPrecondition, std::move(m)}; }
inline Status OutOfRange(std::string m) { return {StatusCode::kOutOfRange, std::move(m)}; }
inline Status ResourceExhausted(std::string m) { return {StatusCode::kResourceExhausted, std::move(m)}; }
inline Status DeadlineExceeded(std::string m) { return {StatusCode::kDeadlineExceeded, std::move(m)}; }
inline Status Cancelled(std::string m) { return {StatusCode::kCancelled, std::move(m)}; }
inline Status DataLoss(std::string m) { return {StatusCode::kDataLoss, std::move(m)}; }
inline Status Unavailable(std::string m) { return {StatusCode::kUnavailable, std::move(m)}; }
inline Status Internal(std::string m) { return {StatusCode::kInternal, std::move(m)}; }

// A T, or the Status saying why there is none. Accessing value() of an error is a programmer
// error (asserted).
template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : state_(std::in_place_index<0>, std::move(value)) {}        // NOLINT: implicit
  Expected(Status status) : state_(std::in_place_index<1>, std::move(status)) {  // NOLINT
    assert(!std::get<1>(state_).ok() && "Expected<T> built from an OK status");
  }

  bool ok() const { return state_.index() == 0; }
  explicit operator bool() const { return ok(); }

  const Status& status() const {
    static const Status kOk;
    return ok() ? kOk : std::get<1>(state_);
  }

  T& value() & {
    assert(ok());
    return std::get<0>(state_);
  }
  const T& value() const& {
    assert(ok());
    return std::get<0>(state_);
  }
  T&& value() && {
    assert(ok());
    return std::get<0>(std::move(state_));
  }

  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

 private:
  std::variant<T, Status> state_;
};

}  // namespace cfsnav

#define CFSNAV_CONCAT_INNER_(a, b) a##b
#define CFSNAV_CONCAT_(a, b) CFSNAV_CONCAT_INNER_(a, b)

// Returns the Status of `expr` from the enclosing function when it is not OK.
#define CFSNAV_RETURN_IF_ERROR(expr)                 \
  do {                                               \
    ::cfsnav::Status cfsnav_status_ = (expr);        \
    if (!cfsnav_status_.ok()) return cfsnav_status_; \
  } while (false)

// `lhs = value of expr` or return its Status. `lhs` may be a declaration (`auto x`).
#define CFSNAV_ASSIGN_OR_RETURN(lhs, expr) \
  CFSNAV_ASSIGN_OR_RETURN_IMPL_(CFSNAV_CONCAT_(cfsnav_expected_, __LINE__), lhs, expr)
#define CFSNAV_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                                  \
  if (!tmp.ok()) return tmp.status();                 \
  lhs = std::move(tmp).value()
