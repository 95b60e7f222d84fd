#pragma once
/// @file yaml_file.hpp
/// @brief Reading one YAML configuration file, with the refusals every ClickGo file shares.
/// (Include only where yaml-cpp is linked: the robot, camera and world loaders.)

#include <yaml-cpp/yaml.h>

#include <string>

namespace clickgo::core {

/// @brief Reads one YAML file. Throws ConfigError naming the file for a missing or unreadable
/// file, a syntax error (with its line and column) and an empty document.
YAML::Node loadYamlFile(const std::string& path);

}  // namespace clickgo::core
