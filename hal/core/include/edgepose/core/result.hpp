// SPDX-License-Identifier: Apache-2.0
/// Result<T>: a value or an Error, on tl::expected; the real-time path returns these, never throws.
#pragma once

#include <tl/expected.hpp>

#include "edgepose/core/error.hpp"

namespace edgepose::core {

template <typename T>
using Result = tl::expected<T, Error>;

/// Result of an operation that returns nothing but may fail.
using Status = tl::expected<void, Error>;

/// Wraps an Error for returning from a function that yields Result<T>.
inline tl::unexpected<Error> fail(const Error& error) noexcept { return tl::unexpected<Error>(error); }

/// Returns `expr`'s error from the enclosing function if it failed.
#define EDGEPOSE_TRY(expr)                                              \
  do {                                                                  \
    if (auto edgepose_try_result_ = (expr); !edgepose_try_result_) {    \
      return ::edgepose::core::fail(edgepose_try_result_.error());      \
    }                                                                   \
  } while (false)

}  // namespace edgepose::core
