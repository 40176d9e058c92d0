// Plugin registry: broken libraries are refused with messages that name the file and the reason.
#include <gtest/gtest.h>

#include "graspflow/runtime.hpp"

namespace graspflow::test {
namespace {

const std::string kTestPlugin = std::string(GRASPFLOW_TEST_PLUGIN_DIR) + "/libgraspflow_test_nodes.so";
const std::string kBroken = GRASPFLOW_BROKEN_PLUGIN_DIR;

std::string joined(const std::vector<std::string>& errors) {
  std::string out;
  for (const auto& e : errors) out += "  " + e + "\n";
  return out;
}

TEST(Registry, LoadsTheTestPlugins) {
  PluginRegistry r;
  std::vector<std::string> errors;
  r.load_directories({GRASPFLOW_TEST_PLUGIN_DIR}, errors);
  EXPECT_TRUE(errors.empty()) << joined(errors);
  for (const char* type : {"counter", "affine", "sum", "accumulate", "record", "fail", "configurable", "image_source",
                           "image_sink", "passthrough", "wrong_type", "maybe"}) {
    const auto* e = r.find(type);
    ASSERT_NE(e, nullptr) << type;
    EXPECT_EQ(e->origin, kTestPlugin);
    EXPECT_EQ(e->plugin, "test_nodes");
  }
  EXPECT_EQ(r.libraries(), std::vector<std::string>{kTestPlugin});
  // A second pass over the same directory loads nothing twice (and so reports no duplicates).
  r.load_directories({GRASPFLOW_TEST_PLUGIN_DIR}, errors);
  EXPECT_TRUE(errors.empty()) << joined(errors);
  EXPECT_EQ(r.libraries().size(), 1u);
}

TEST(Registry, RefusesAnAbiMismatchNamingBothVersionsAndThePath) {
  PluginRegistry r;
  std::vector<std::string> errors;
  const std::string path = kBroken + "/abi/libgraspflow_bad_abi.so";
  EXPECT_FALSE(r.load_library(path, errors));
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_EQ(errors[0], path + ": plugin ABI version 999, but this graspflow expects ABI version " +
                           std::to_string(GRASPFLOW_ABI_VERSION) + "; rebuild the plugin against this SDK");
  EXPECT_EQ(r.find("never_loaded"), nullptr) << "nothing of a refused library is registered";
}

TEST(Registry, DuplicateNodeTypeNamesBothFiles) {
  PluginRegistry r;
  std::vector<std::string> errors;
  r.load_directories({GRASPFLOW_TEST_PLUGIN_DIR, kBroken + "/duplicate"}, errors);
  const std::string dup = kBroken + "/duplicate/libgraspflow_duplicate.so";
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_EQ(errors[0], "node type 'counter' is registered twice: by " + kTestPlugin + " and by " + dup);
  // The first registration stays.
  ASSERT_NE(r.find("counter"), nullptr);
  EXPECT_EQ(r.find("counter")->origin, kTestPlugin);
}

TEST(Registry, ASecondCopyOfAPluginIsShadowedByTheFirstInSearchOrder) {
  const std::string dir = ::testing::TempDir() + "registry_copy";
  ASSERT_EQ(std::system(("mkdir -p " + dir + " && cp " + kTestPlugin + " " + dir + "/").c_str()), 0);
  PluginRegistry r;
  std::vector<std::string> errors;
  r.load_directories({dir, GRASPFLOW_TEST_PLUGIN_DIR}, errors);
  EXPECT_TRUE(errors.empty()) << joined(errors);
  ASSERT_NE(r.find("counter"), nullptr);
  EXPECT_EQ(r.find("counter")->origin, dir + "/libgraspflow_test_nodes.so") << "the first directory wins";
  ASSERT_EQ(r.shadowed().size(), 1u);
  EXPECT_EQ(r.shadowed()[0], kTestPlugin + " (plugin 'test_nodes' already loaded from " + dir +
                                 "/libgraspflow_test_nodes.so)");
}

TEST(Registry, RefusesALibraryWithoutDescriptor) {
  PluginRegistry r;
  std::vector<std::string> errors;
  const std::string path = kBroken + "/none/libgraspflow_not_a_plugin.so";
  EXPECT_FALSE(r.load_library(path, errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], path + ": not a graspflow plugin (no GRASPFLOW_PLUGIN descriptor)");
}

TEST(Registry, ReportsAFileThatDoesNotExist) {
  PluginRegistry r;
  std::vector<std::string> errors;
  const std::string path = kBroken + "/no_such_dir/libgraspflow_missing.so";
  EXPECT_FALSE(r.load_library(path, errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].rfind(path + ": cannot load plugin: ", 0), 0u) << errors[0];
  EXPECT_NE(errors[0].find("No such file"), std::string::npos) << "the reason from dlerror(): " << errors[0];
}

TEST(Registry, SkipsDirectoriesThatDoNotExist) {
  PluginRegistry r;
  std::vector<std::string> errors;
  r.load_directories({kBroken + "/no_such_dir"}, errors);
  EXPECT_TRUE(errors.empty()) << joined(errors);
  EXPECT_TRUE(r.type_names().empty());
}

}  // namespace
}  // namespace graspflow::test
