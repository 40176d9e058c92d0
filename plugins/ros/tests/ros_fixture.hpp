// A private master per test (tests/support/ros_master.hpp) and the peers around it.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "graspflow/testing.hpp"
#include "ros_master.hpp"
#include "ros_peer.hpp"

namespace graspflow::rostest {

using namespace std::chrono_literals;
using test_support::RosMaster;
using test_support::RosPeer;

class RosTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    ASSERT_TRUE(master_.start(why)) << why;
  }
  // Peers go first (they talk to the master while they shut down).
  void TearDown() override {
    peers_.clear();
    master_.stop();
  }

  RosPeer& peer(std::vector<std::string> argv) {
    peers_.push_back(std::make_unique<RosPeer>(std::move(argv), master_.home()));
    return *peers_.back();
  }
  // `rostopic pub -l TOPIC TYPE YAML`: latched, so a subscriber that comes later still gets it.
  RosPeer& latched(const std::string& topic, const std::string& type, const std::string& yaml) {
    return peer({"rostopic", "pub", "-l", topic, type, yaml});
  }
  static graspflow::testing::NodeRunner runner(const std::string& type) {
    return graspflow::testing::NodeRunner(type, {GRASPFLOW_PLUGIN_DIR});
  }

  RosMaster master_;
  std::vector<std::unique_ptr<RosPeer>> peers_;
};

// "[1, 2, 3]" of the bytes of a buffer, for a uint8[] field in rostopic's YAML.
inline std::string yaml_bytes(const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::string s = "[";
  for (std::size_t i = 0; i < n; ++i) s += (i ? "," : "") + std::to_string(p[i]);
  return s + "]";
}

// The number after `key: ` at or after `from` in rostopic echo's YAML (NaN when missing).
inline double yaml_number(const std::string& text, const std::string& key, std::size_t from = 0) {
  const auto at = text.find(key + ": ", from);
  if (at == std::string::npos) return std::nan("");
  return std::stod(text.substr(at + key.size() + 2));
}

}  // namespace graspflow::rostest
