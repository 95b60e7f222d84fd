// The configuration file reader every loader shares (readConfigFile, loadYamlFile) and the
// user's cache directory: hostile files refused at once naming the file, a cache directory
// others could write refused.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "clickgo/core/config_file.hpp"
#include "clickgo/core/robot_config.hpp"
#include "clickgo/core/user_cache.hpp"
#include "test_support.hpp"

namespace clickgo::test {
namespace {

using core::ConfigError;

/// The ConfigError message of reading path, or "" when it was read.
std::string refusal(const std::string& path, std::size_t max_bytes = core::kMaxConfigFileBytes) {
  try {
    (void)core::readConfigFile(path, max_bytes);
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    return e.what();
  }
  return "";
}

TEST(ConfigFile, ReadsARegularFileAndALinkToOne) {
  TempDir dir;
  const std::string p = dir.write("a.yaml", "key: 1\n");
  EXPECT_EQ(core::readConfigFile(p), "key: 1\n");
  ASSERT_EQ(::symlink(p.c_str(), dir.file("l.yaml").c_str()), 0);
  EXPECT_EQ(core::readConfigFile(dir.file("l.yaml")), "key: 1\n");
  EXPECT_EQ(core::readConfigFile(dir.write("e.yaml", "")), "");
}

TEST(ConfigFile, RefusesWhatIsNotARegularFile) {
  TempDir dir;
  const std::string fifo = dir.file("fifo.yaml");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(refusal(fifo).find("a FIFO"), std::string::npos) << refusal(fifo);
  EXPECT_NE(refusal("/dev/zero").find("a character device"), std::string::npos);
  EXPECT_NE(refusal("/dev/null").find("a character device"), std::string::npos);
  EXPECT_NE(refusal(dir.path()).find("a directory"), std::string::npos);
  ASSERT_EQ(::symlink(dir.file("none").c_str(), dir.file("dangling").c_str()), 0);
  EXPECT_NE(refusal(dir.file("dangling")).find("dangling symbolic link"), std::string::npos);
  EXPECT_NE(refusal(dir.file("absent.yaml")).find("does not exist"), std::string::npos);
  EXPECT_NE(refusal(dir.file("absent/x.yaml")).find("does not exist"), std::string::npos);
  EXPECT_NE(refusal("").find("no file name"), std::string::npos);
}

TEST(ConfigFile, RefusesAFileOverTheCap) {
  TempDir dir;
  const std::string big = dir.write("big.yaml", std::string(core::kMaxConfigFileBytes + 1, '#'));
  EXPECT_NE(refusal(big).find("over the 1 MB limit"), std::string::npos) << refusal(big);
  const std::string exact = dir.write("exact.yaml", std::string(core::kMaxConfigFileBytes, '#'));
  EXPECT_EQ(core::readConfigFile(exact).size(), core::kMaxConfigFileBytes);
  EXPECT_NE(refusal(dir.write("small.yaml", "0123456789"), 9).find("10 bytes, over"),
            std::string::npos);
}

TEST(ConfigFile, YamlAliasBombAndDeepNestingAreRefused) {
  TempDir dir;
  // "Billion laughs": 9 levels of 10 aliases each expand to 10^9 values.
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int j = 0; j < 10; ++j) {
      bomb += (j ? ", " : "") + prev;
    }
    bomb += "]\n";
  }
  try {
    (void)core::loadCameraInfo(dir.write("bomb.yaml", bomb));
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("aliases expanded"), std::string::npos) << e.what();
  }
  try {
    (void)core::loadCameraInfo(
        dir.write("deep.yaml", "a: " + std::string(100, '[') + "1" + std::string(100, ']') + "\n"));
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nested deeper"), std::string::npos) << e.what();
  }
}

/// Sets an environment variable for one test, restoring it after.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) {
      old_ = old;
      had_ = true;
    }
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (had_) {
      ::setenv(name_, old_.c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

int modeOf(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 ? static_cast<int>(st.st_mode & 0777) : -1;
}

TEST(UserCache, IsMadePrivateUnderXdgCacheHomeOrHome) {
  TempDir dir;
  {
    const ScopedEnv xdg("XDG_CACHE_HOME", dir.file("xdg/cache"));
    const core::UserCacheDir c = core::userCacheDir();
    EXPECT_TRUE(c.usable) << c.refusal;
    EXPECT_EQ(c.path, dir.file("xdg/cache/clickgo"));
    EXPECT_EQ(modeOf(c.path), 0700);
    EXPECT_EQ(modeOf(dir.file("xdg/cache")), 0700);  // made by us: private too
  }
  {
    const ScopedEnv xdg("XDG_CACHE_HOME", "relative/cache");  // ignored (XDG spec)
    const ScopedEnv home("HOME", dir.file("home"));
    const core::UserCacheDir c = core::userCacheDir();
    EXPECT_TRUE(c.usable) << c.refusal;
    EXPECT_EQ(c.path, dir.file("home/.cache/clickgo"));
    EXPECT_EQ(modeOf(c.path), 0700);
  }
}

TEST(UserCache, ADirectoryOthersCanWriteOrALinkIsRefused) {
  TempDir dir;
  const ScopedEnv xdg("XDG_CACHE_HOME", dir.path());
  ASSERT_EQ(::mkdir(dir.file("clickgo").c_str(), 0700), 0);
  ASSERT_EQ(::chmod(dir.file("clickgo").c_str(), 0777), 0);
  core::UserCacheDir c = core::userCacheDir();
  EXPECT_FALSE(c.usable);
  EXPECT_NE(c.refusal.find("writable by others (mode 777)"), std::string::npos) << c.refusal;

  ASSERT_EQ(::rmdir(dir.file("clickgo").c_str()), 0);
  ASSERT_EQ(::mkdir(dir.file("elsewhere").c_str(), 0700), 0);
  ASSERT_EQ(::symlink(dir.file("elsewhere").c_str(), dir.file("clickgo").c_str()), 0);
  c = core::userCacheDir();
  EXPECT_FALSE(c.usable);
  EXPECT_NE(c.refusal.find("symbolic link"), std::string::npos) << c.refusal;

  ASSERT_EQ(::unlink(dir.file("clickgo").c_str()), 0);
  if (::geteuid() == 0) {  // root can hand the directory to another user
    ASSERT_EQ(::mkdir(dir.file("clickgo").c_str(), 0700), 0);
    ASSERT_EQ(::chown(dir.file("clickgo").c_str(), 65534, 65534), 0);
    c = core::userCacheDir();
    EXPECT_FALSE(c.usable);
    EXPECT_NE(c.refusal.find("owned by uid 65534"), std::string::npos) << c.refusal;
    ASSERT_EQ(::rmdir(dir.file("clickgo").c_str()), 0);
  }
  // Under a world-writable parent without the sticky bit, our directory could be replaced.
  ASSERT_EQ(::chmod(dir.path().c_str(), 0777), 0);
  c = core::userCacheDir();
  EXPECT_FALSE(c.usable);
  EXPECT_NE(c.refusal.find("without the sticky bit"), std::string::npos) << c.refusal;
  ASSERT_EQ(::chmod(dir.path().c_str(), 0700), 0);
  c = core::userCacheDir();
  EXPECT_TRUE(c.usable) << c.refusal;
}

}  // namespace
}  // namespace clickgo::test
