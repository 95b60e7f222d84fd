#include "clickgo/core/resources.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

#ifndef CLICKGO_RESOURCE_RELDIR
#error "CLICKGO_RESOURCE_RELDIR (the resources relative to the programs' directory) is unset"
#endif

namespace clickgo::core {

std::string executableDir() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec || self.empty()) {
    return {};
  }
  return self.parent_path().string();
}

std::string resourceDir() {
  if (const char* env = std::getenv(kResourceDirEnv); env != nullptr && *env != '\0') {
    return env;
  }
  const std::string dir = executableDir();
  const std::filesystem::path base =
      dir.empty() ? std::filesystem::path(".") : std::filesystem::path(dir);
  return (base / CLICKGO_RESOURCE_RELDIR).lexically_normal().string();
}

std::string resourcePath(const std::string& relative) {
  return (std::filesystem::path(resourceDir()) / relative).string();
}

}  // namespace clickgo::core
