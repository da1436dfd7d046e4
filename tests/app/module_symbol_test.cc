#include "module_symbol.h"

#include <filesystem>

#include <gtest/gtest.h>

namespace app {
namespace {

// The commands module the program loads (app/CMakeLists.txt), found and asked for its one entry.
TEST(ModuleSymbol, FindsTheCommandsModuleAndItsEntry) {
  std::string why, found_in;
  EXPECT_NE(ModuleSymbol(MOCAPTOPO_COMMANDS_MODULE, "mocaptopo_add_commands_of", why, &found_in), nullptr) << why;
  EXPECT_TRUE(why.empty()) << why;
  // Beside the test program, which build/bin holds too: the module the build made.
  EXPECT_EQ(std::filesystem::canonical(found_in), std::filesystem::canonical(MOCAPTOPO_COMMANDS_MODULE));
}

// A module in neither place, or without the entry: NULL, and the reasons name what is missing.
TEST(ModuleSymbol, SaysWhatIsMissing) {
  std::string why;
  EXPECT_EQ(ModuleSymbol("/nonexistent/libmocaptopo_nothing.so", "entry", why), nullptr);
  EXPECT_NE(why.find("libmocaptopo_nothing.so"), std::string::npos) << why;
  why.clear();
  EXPECT_EQ(ModuleSymbol(MOCAPTOPO_COMMANDS_MODULE, "no_such_entry", why), nullptr);
  EXPECT_NE(why.find("no_such_entry"), std::string::npos) << why;
}

}  // namespace
}  // namespace app
