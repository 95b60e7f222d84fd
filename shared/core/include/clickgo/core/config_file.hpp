#pragma once
/// @file config_file.hpp
/// @brief Reading one configuration file safely: only a regular file, at most 1 MB, never
/// blocking (a FIFO or a device named as a configuration file is refused before it is read).

#include <cstddef>
#include <string>

namespace clickgo::core {

/// @brief The largest configuration file any ClickGo reader accepts (1 MiB).
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{1} << 20;

/// @brief The whole text of the configuration file at path.
///
/// Refuses, with a ConfigError naming the file, before reading a byte: a path that does not
/// exist, a dangling symbolic link, anything that is not a regular file (a directory, a FIFO,
/// a socket, a character or block device such as /dev/zero) and a file larger than max_bytes.
/// The file is opened with O_NONBLOCK, checked again on the open descriptor (it may have been
/// swapped between the check and the open) and read with the cap, so no call can hang or
/// allocate more than max_bytes.
std::string readConfigFile(const std::string& path, std::size_t max_bytes = kMaxConfigFileBytes);

}  // namespace clickgo::core
