// SPDX-License-Identifier: Apache-2.0
// The on-board linear pose predictor in fixed memory: after loading the model, predict()
// allocates nothing, for good input and for refused input alike.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "edgepose/est/bin_picking/linear_pose_model.hpp"

namespace edgepose::test {
namespace {

TEST(BinpickAllocations, PredictIsAllocationFree) {
  // A model through the file format (the loader may allocate; predict may not).
  est::binpick::LinearPoseModel source;
  for (std::size_t a = 0; a < est::binpick::kAxisCount; ++a) {
    auto& eq = source.axes[a];
    eq.intercept = static_cast<double>(a);
    eq.term_count = est::binpick::kFeatureCount;  // every term: the longest evaluation
    for (std::size_t i = 0; i < eq.term_count; ++i) {
      eq.terms[i] = static_cast<std::uint8_t>(i);
      eq.coef[i] = 0.1 * static_cast<double>(i + a);
    }
  }
  auto model = est::binpick::LinearPoseModel::from_json(source.to_json(), "memory");
  ASSERT_TRUE(model);
  est::binpick::FeatureVector f{};
  f.fill(1.0);
  ASSERT_TRUE(model->predict(f));  // warm-up
  double sum = 0;
  {
    AllocationScope scope;
    for (int i = 0; i < 1000; ++i) {
      f[0] = 0.001 * i;
      auto p = model->predict(f);
      if (p) sum += (*p)[0];
    }
    f[5] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(model->predict(f));  // the error path formats into a fixed buffer
    EXPECT_EQ(scope.counted().total(), 0U);
  }
  EXPECT_GT(sum, 0.0);
  EXPECT_EQ(model->stats().predictions, 1001U);
  EXPECT_EQ(model->stats().rejected_inputs, 1U);
}

}  // namespace
}  // namespace edgepose::test
