// SPDX-License-Identifier: MIT
// airdock::Expected<T, E>: a value or an error, in the manner of C++23 std::expected, for C++20
// code on Linux and on the MCU (no heap, no exceptions, no RTTI). E is normally a small enum.
// Contract: value() on an error, or error() on a value, is a contract violation (assert in debug;
// on the MCU the caller must check has_value() first). T and E must be default-constructible.
#pragma once

#include <cassert>
#include <type_traits>
#include <utility>

namespace airdock {

template <typename E>
struct Unexpected {
  E error;
};

template <typename E>
constexpr Unexpected<E> unexpected(E e) {
  return Unexpected<E>{e};
}

template <typename T, typename E>
class Expected {
 public:
  constexpr Expected(const T& v) : value_(v), ok_(true) {}        // NOLINT: implicit by design
  constexpr Expected(T&& v) : value_(std::move(v)), ok_(true) {}  // NOLINT
  constexpr Expected(Unexpected<E> u) : error_(u.error), ok_(false) {}  // NOLINT

  [[nodiscard]] constexpr bool has_value() const { return ok_; }
  constexpr explicit operator bool() const { return ok_; }
  constexpr const T& value() const& {
    assert(ok_);
    return value_;
  }
  constexpr T& value() & {
    assert(ok_);
    return value_;
  }
  constexpr T&& value() && {
    assert(ok_);
    return std::move(value_);
  }
  constexpr const T& operator*() const& { return value(); }
  constexpr T& operator*() & { return value(); }
  constexpr const T* operator->() const { return &value(); }
  constexpr T* operator->() { return &value(); }
  constexpr E error() const {
    assert(!ok_);
    return error_;
  }
  constexpr T value_or(T fallback) const { return ok_ ? value_ : fallback; }

 private:
  T value_{};
  E error_{};
  bool ok_;
};

// Expected<void, E>: success or an error.
template <typename E>
class Expected<void, E> {
 public:
  constexpr Expected() : ok_(true) {}
  constexpr Expected(Unexpected<E> u) : error_(u.error), ok_(false) {}  // NOLINT
  [[nodiscard]] constexpr bool has_value() const { return ok_; }
  constexpr explicit operator bool() const { return ok_; }
  constexpr E error() const {
    assert(!ok_);
    return error_;
  }

 private:
  E error_{};
  bool ok_;
};

}  // namespace airdock
