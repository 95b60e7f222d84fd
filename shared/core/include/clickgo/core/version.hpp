#pragma once
/// @file version.hpp
/// @brief The version of ClickGo (CMake's project version), for every program's --version.

#include <string>

namespace clickgo::core {

/// "0.1.0"
const char* versionString();
/// "clickgo-agent 0.1.0 (ClickGo, BSD-3-Clause)"
std::string versionLine(const std::string& program);

}  // namespace clickgo::core
