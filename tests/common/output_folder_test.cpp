// The default output folder out/<scenario name>: only safe names (A-Z a-z 0-9 . _ -, not
// starting with '.' or '-', no "..", at most 64 characters) are used; any other name is a
// ScenarioError naming the file and the key `name` that tells to pass --out. A symbolic
// link out/<name> leading out of out/ is refused too.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "common/output_folder.hpp"
#include "common/scenario.hpp"

namespace swarm {
namespace {
namespace fs = std::filesystem;

Scenario named(const std::string& name, const std::string& source = "hostile.yaml") {
  Scenario s;
  s.name = name;
  s.source = source;
  return s;
}

TEST(OutputFolder, SafeNames) {
  for (const char* ok : {"paper_fig5", "a", "A-b.c_9", "x.y", "v1.2-rc_3", "9lives"}) {
    EXPECT_TRUE(is_safe_output_name(ok)) << ok;
  }
  EXPECT_TRUE(is_safe_output_name(std::string(kMaxOutputNameLength, 'a')));
  EXPECT_FALSE(is_safe_output_name(std::string(kMaxOutputNameLength + 1, 'a')));
  for (const char* bad : {"", ".", "..", "...", ".hidden", "-rf", "a..b", "../../x", "/abs/dir",
                          "a/b", "a\\b", "x'$(touch PWNED)'y", "a b", "a\tb", "a\nb", "$HOME",
                          "`id`", "a;b", "a|b", "a&b", "a*", "a?", "~", "a:b", "\xc3\xa9t\xc3\xa9"}) {
    EXPECT_FALSE(is_safe_output_name(bad)) << bad;
  }
}

TEST(OutputFolder, EveryBuiltinScenarioHasASafeName) {
  for (const std::string& name : builtin_scenario_names()) {
    EXPECT_TRUE(is_safe_output_name(load_scenario(name).name)) << name;
    EXPECT_EQ(default_output_folder(load_scenario(name)), fs::path("out") / load_scenario(name).name);
  }
}

TEST(OutputFolder, AnUnsafeNameIsAnErrorNamingTheKeyAndTheFile) {
  for (const char* bad : {"x'$(touch PWNED)'y", "..", "../../x", "/abs/dir", ".hidden", "a\nb"}) {
    SCOPED_TRACE(bad);
    try {
      default_output_folder(named(bad));
      ADD_FAILURE() << "no error";
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.file(), "hostile.yaml");
      EXPECT_EQ(e.key(), "name");
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("hostile.yaml:0: name: ", 0), 0u) << what;
      EXPECT_NE(what.find("--out"), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << "control characters are escaped: " << what;
    }
  }
}

class InTempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    old_ = fs::current_path();
    dir_ = fs::temp_directory_path() / ("output_folder_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "work" / "out");
    fs::create_directories(dir_ / "elsewhere");
    fs::current_path(dir_ / "work");
  }
  void TearDown() override {
    fs::current_path(old_);
    fs::remove_all(dir_);
  }
  fs::path old_, dir_;
};

TEST_F(InTempDir, ALinkOutOfOutIsRefused) {
  fs::create_directory_symlink(dir_ / "elsewhere", dir_ / "work" / "out" / "evil");
  EXPECT_THROW(default_output_folder(named("evil")), ScenarioError);
  // A link that stays inside out/ is fine; so is a plain folder or none yet.
  fs::create_directories(dir_ / "work" / "out" / "real");
  fs::create_directory_symlink(dir_ / "work" / "out" / "real", dir_ / "work" / "out" / "alias");
  EXPECT_EQ(default_output_folder(named("alias")), fs::path("out/alias"));
  EXPECT_EQ(default_output_folder(named("real")), fs::path("out/real"));
  EXPECT_EQ(default_output_folder(named("new")), fs::path("out/new"));
}

TEST_F(InTempDir, OutItselfMayBeALink) {
  fs::remove(dir_ / "work" / "out");
  fs::create_directory_symlink(dir_ / "elsewhere", dir_ / "work" / "out");
  EXPECT_EQ(default_output_folder(named("paper_fig5")), fs::path("out/paper_fig5"));
}

}  // namespace
}  // namespace swarm
