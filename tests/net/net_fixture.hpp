#pragma once
// The fixture of the network tests: skipped (with the reason) where ImpairedNetwork cannot
// run, and checked to leave no namespace behind.

#include <gtest/gtest.h>

#include <string>

#include "impaired_network.hpp"

namespace clickgo::test {

class NetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (!ImpairedNetwork::available(&why)) {
      GTEST_SKIP() << "no impaired network here: " << why;
    }
  }
  void TearDown() override {
    if (!IsSkipped()) {
      EXPECT_TRUE(ImpairedNetwork::namespacesOf().empty()) << "namespaces left behind";
    }
  }
};

}  // namespace clickgo::test
