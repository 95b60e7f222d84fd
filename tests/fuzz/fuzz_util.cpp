#include "fuzz_util.hpp"

#include <stdlib.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace clickgo::fuzz {

const std::string& scratchDir() {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/clickgo-fuzz-XXXXXX";
    if (::mkdtemp(tmpl) == nullptr) {
      std::perror("mkdtemp");
      std::abort();
    }
    std::ifstream cam(std::string(CLICKGO_FUZZ_RESOURCES) + "/robots/webot_camera.yaml");
    std::stringstream text;
    text << cam.rdbuf();
    std::ofstream(std::string(tmpl) + "/cam.yaml") << text.str();
    return std::string(tmpl);
  }();
  return dir;
}

std::string writeInput(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = scratchDir() + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    std::perror("fopen");
    std::abort();
  }
  if (size > 0 && std::fwrite(data, 1, size, f) != size) {
    std::abort();
  }
  std::fclose(f);
  return path;
}

}  // namespace clickgo::fuzz
