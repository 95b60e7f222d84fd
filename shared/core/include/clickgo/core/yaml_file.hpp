#pragma once
/// @file yaml_file.hpp
/// @brief Reading one YAML configuration file, with the refusals every ClickGo file shares.
/// (Include only where yaml-cpp is linked: the robot, camera and world loaders.)

#include <yaml-cpp/yaml.h>

#include <string>

namespace clickgo::core {

/// @brief Reads one YAML file. Throws ConfigError naming the file for a missing or unreadable
/// file, anything but a regular file of at most 1 MB (readConfigFile), a syntax error (with its
/// line and column), an empty document, and a key given twice in one map (naming the key and
/// both lines) or a document nested too deep or expanding (through aliases) to too many nodes.
YAML::Node loadYamlFile(const std::string& path);

}  // namespace clickgo::core
