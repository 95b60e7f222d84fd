#pragma once
/// @file yaml_reader.hpp
/// @brief Internal helpers: typed, validated reads from yaml-cpp nodes that throw
/// ConfigError naming the file and the dotted key.

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "clickgo/core/robot_config.hpp"
#include "clickgo/core/yaml_file.hpp"

namespace clickgo::core::detail {

using core::loadYamlFile;

/// @brief A node plus the file and dotted key it came from.
class Field {
 public:
  Field(std::string file, std::string key, YAML::Node node)
      : file_(std::move(file)), key_(std::move(key)), node_(std::move(node)) {}

  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const YAML::Node& node() const { return node_; }
  /// @brief The key is written in the file (even with an empty value, which reads refuse).
  bool present() const { return node_.IsDefined(); }

  /// @brief The child `name` (a map entry); throws "missing key" when absent.
  Field required(const std::string& name) const;
  /// @brief The child `name` or an absent field.
  Field optional(const std::string& name) const;
  /// @brief Element i of a sequence.
  Field at(size_t i) const;

  void expectMap() const;
  void expectSequence() const;
  size_t size() const { return node_.size(); }
  std::vector<std::string> mapKeys() const;
  /// @brief Refuses (naming the key and the known ones) a key of this map not in known: a
  /// misspelt or invented key would otherwise be ignored without a word.
  void refuseUnknownKeys(const std::vector<std::string>& known) const;

  double asDouble() const;  ///< finite number
  int asInt() const;        ///< integer
  std::string asString() const;

  [[noreturn]] void fail(const std::string& what) const;

 private:
  std::string file_;
  std::string key_;
  YAML::Node node_;
};

/// @brief Root of a file, which must be a map.
Field rootOf(const std::string& path);

}  // namespace clickgo::core::detail
