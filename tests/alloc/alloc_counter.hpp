// SPDX-License-Identifier: Apache-2.0
// Allocation counting for the fixed-memory tests. Linking alloc_counter.cpp into a test binary
// replaces the global operator new/new[] and interposes malloc/calloc/realloc/aligned allocs
// (which also catches Eigen and C libraries, which do not use operator new). Eigen's own check
// (EIGEN_RUNTIME_NO_MALLOC) is switched off inside a scope as well, so a dynamic Eigen
// temporary aborts with Eigen's message, pointing at the line.
#pragma once

#include <cstdint>

namespace edgepose::test {

struct AllocationCounts {
  std::uint64_t news = 0;     ///< operator new / new[] calls
  std::uint64_t mallocs = 0;  ///< malloc, calloc, realloc, posix_memalign, aligned_alloc, memalign
  std::uint64_t total() const { return news + mallocs; }
};

/// Counts since the program started (all threads).
AllocationCounts allocation_counts() noexcept;

/// Counts the allocations made while it lives. With forbid_eigen, Eigen asserts on any heap
/// allocation it makes in that time (the binary must define EIGEN_RUNTIME_NO_MALLOC).
class AllocationScope {
 public:
  explicit AllocationScope(bool forbid_eigen = true) noexcept;
  ~AllocationScope();
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;

  /// Allocations so far in this scope.
  AllocationCounts counted() const noexcept;

 private:
  AllocationCounts start_;
  bool forbid_eigen_;
};

}  // namespace edgepose::test
