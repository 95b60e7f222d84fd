#pragma once
// Small helpers of the link tests: profile files and the console stand-in's JSON line.

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace clickgo::test {

inline std::string writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

/// The last line of text as JSON (a discarded value when it is not JSON).
inline nlohmann::json lastJsonLine(const std::string& text) {
  const auto end = text.find_last_not_of('\n');
  if (end == std::string::npos) {
    return nlohmann::json::value_t::discarded;
  }
  const auto start = text.rfind('\n', end);
  const std::string line =
      text.substr(start == std::string::npos ? 0 : start + 1, end + 1 - (start + 1));
  return nlohmann::json::parse(line, nullptr, false);
}

}  // namespace clickgo::test
