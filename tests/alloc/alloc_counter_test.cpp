// SPDX-License-Identifier: Apache-2.0
// The harness itself: it must see an allocation when there is one, or the zero-count tests
// prove nothing.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdlib>
#include <memory>
#include <vector>

#include "alloc_counter.hpp"

namespace edgepose::test {
namespace {

TEST(AllocationHarness, CountsOperatorNew) {
  AllocationScope scope;
  auto p = std::make_unique<int>(42);
  EXPECT_GE(scope.counted().news, 1U);
}

TEST(AllocationHarness, CountsAGrowingVector) {
  std::vector<int> v;
  AllocationScope scope;
  for (int i = 0; i < 100; ++i) v.push_back(i);
  EXPECT_GE(scope.counted().total(), 1U);
}

TEST(AllocationHarness, CountsMallocThatBypassesOperatorNew) {
  AllocationScope scope(false);
  void* volatile p = std::malloc(64);
  std::free(p);
  EXPECT_EQ(scope.counted().mallocs, 1U);
}

TEST(AllocationHarness, EigenHeapAllocationAbortsInsideAScope) {
  EXPECT_DEATH(
      {
        AllocationScope scope;
        Eigen::MatrixXd m(50, 50);
        m.setZero();
      },
      "is_malloc_allowed");
}

TEST(AllocationHarness, FixedSizeEigenAndStackWorkAreFree) {
  AllocationScope scope;
  Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Ones();
  const Eigen::Matrix<double, 6, 1> x = h.ldlt().solve(b);
  EXPECT_DOUBLE_EQ(x(0), 1.0);
  EXPECT_EQ(scope.counted().total(), 0U);
}

}  // namespace
}  // namespace edgepose::test
