#pragma once
/// @file resources.hpp
/// @brief Where the programs find their resources (robots, worlds, navigator, hardware and
/// link presets): the one lookup every program uses.
///
/// Order: the environment variable CLICKGO_RESOURCES when set and not empty; otherwise the
/// directory `../share/clickgo` beside the running executable (GNUInstallDirs layout):
/// `/usr/share/clickgo` for `/usr/bin/clickgo-agent` once installed, and `BUILD/share/clickgo`
/// in a build tree, where CMake links it to the source tree's `resources/`. No absolute
/// path is compiled in, so a package or an unpacked tree works wherever it lies.

#include <string>

namespace clickgo::core {

/// @brief The name of the environment variable that overrides resourceDir().
inline constexpr const char* kResourceDirEnv = "CLICKGO_RESOURCES";

/// @brief The directory of the running executable (from /proc/self/exe); empty if unknown.
std::string executableDir();

/// @brief The resources directory (see the file comment). Not checked for existence.
std::string resourceDir();

/// @brief `resourceDir() + "/" + relative`, e.g. resourcePath("nav/reactive.ini").
std::string resourcePath(const std::string& relative);

}  // namespace clickgo::core
