#include "yaml_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace clickgo::core::detail {
namespace {

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) {
    return "nothing";
  }
  if (n.IsSequence()) {
    return "a list";
  }
  if (n.IsMap()) {
    return "a map";
  }
  return "'" + n.Scalar() + "'";
}

}  // namespace

Field rootOf(const std::string& path) {
  Field root(path, "", loadYamlFile(path));
  if (!root.node().IsMap()) {
    root.fail("the top level must be a map of keys, got " + describe(root.node()));
  }
  return root;
}

void Field::fail(const std::string& what) const {
  throw ConfigError(file_, key_, what);
}

Field Field::required(const std::string& name) const {
  Field f = optional(name);
  if (!f.node_.IsDefined()) {
    f.fail("missing key");
  }
  if (f.node_.IsNull()) {
    f.fail("missing value");
  }
  return f;
}

Field Field::optional(const std::string& name) const {
  const std::string child_key = key_.empty() ? name : key_ + "." + name;
  if (!node_.IsMap()) {
    fail("must be a map, got " + describe(node_));
  }
  return Field(file_, child_key, node_[name]);
}

Field Field::at(size_t i) const {
  return Field(file_, key_ + "[" + std::to_string(i) + "]", node_[i]);
}

void Field::expectMap() const {
  if (!node_.IsMap()) {
    fail("must be a map, got " + describe(node_));
  }
}

void Field::expectSequence() const {
  if (!node_.IsSequence()) {
    fail("must be a list, got " + describe(node_));
  }
}

std::vector<std::string> Field::mapKeys() const {
  expectMap();
  std::vector<std::string> keys;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      fail("keys must be names");
    }
    keys.push_back(kv.first.Scalar());
  }
  return keys;
}

double Field::asDouble() const {
  if (!node_.IsDefined() || node_.IsNull()) {
    fail("missing value");
  }
  if (!node_.IsScalar()) {
    fail("must be a number, got " + describe(node_));
  }
  double v = 0.0;
  if (!YAML::convert<double>::decode(node_, v)) {
    fail("must be a number, got " + describe(node_));
  }
  if (!std::isfinite(v)) {
    fail("must be a finite number, got " + describe(node_));
  }
  return v;
}

int Field::asInt() const {
  if (!node_.IsDefined() || node_.IsNull()) {
    fail("missing value");
  }
  if (!node_.IsScalar()) {
    fail("must be an integer, got " + describe(node_));
  }
  int v = 0;
  if (!YAML::convert<int>::decode(node_, v)) {
    fail("must be an integer, got " + describe(node_));
  }
  return v;
}

std::string Field::asString() const {
  if (!node_.IsDefined() || node_.IsNull()) {
    fail("missing value");
  }
  if (!node_.IsScalar()) {
    fail("must be a text value, got " + describe(node_));
  }
  return node_.Scalar();
}

}  // namespace clickgo::core::detail

namespace clickgo::core {

YAML::Node loadYamlFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError(path, "", "cannot open the file (missing or unreadable)");
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path, "",
                      "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                          std::to_string(e.mark.column + 1) + ": " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, "", std::string("cannot parse YAML: ") + e.what());
  }
  if (!root.IsDefined() || root.IsNull()) {
    throw ConfigError(path, "", "the file is empty");
  }
  return root;
}

}  // namespace clickgo::core
