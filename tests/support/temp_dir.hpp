#pragma once
// A scratch directory of a test, removed (with everything in it) at destruction.

#include <string>

namespace clickgo::test_support {

class TempDir {
 public:
  /// Creates a fresh directory under the system's temp directory, named prefix_XXXXXX.
  explicit TempDir(const std::string& prefix = "clickgo_test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  /// path()/name (nothing is created).
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  /// Writes text to path()/name and returns the full path.
  std::string write(const std::string& name, const std::string& text) const;

 private:
  std::string path_;
};

}  // namespace clickgo::test_support
