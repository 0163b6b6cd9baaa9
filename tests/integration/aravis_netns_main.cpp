// SPDX-License-Identifier: Apache-2.0
// main() of the Aravis test binaries: enter a private network namespace before anything else
// runs (no thread exists yet, so every later thread, and the simulator, inherits it), then run
// the tests; each skips, saying why, when that was not possible.
#include <gtest/gtest.h>

#include <cstdio>

#include "aravis_sim.hpp"

namespace {
class SkipWithoutSimulator : public ::testing::Environment {
 public:
  void SetUp() override {
    const std::string& why = edgepose::test::aravis::skip_reason();
    if (!why.empty()) {
      std::fprintf(stderr, "SKIPPING the Aravis simulator tests: %s\n", why.c_str());
      GTEST_SKIP() << why;
    }
  }
};
}  // namespace

int main(int argc, char** argv) {
  edgepose::test::aravis::enter_private_network();
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::AddGlobalTestEnvironment(new SkipWithoutSimulator);
  return RUN_ALL_TESTS();
}
