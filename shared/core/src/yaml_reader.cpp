#include "yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "clickgo/core/config_file.hpp"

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

void Field::refuseUnknownKeys(const std::vector<std::string>& known) const {
  for (const auto& name : mapKeys()) {
    if (std::find(known.begin(), known.end(), name) != known.end()) {
      continue;
    }
    std::string list;
    for (const auto& k : known) {
      list += (list.empty() ? "" : ", ") + k;
    }
    Field(file_, key_.empty() ? name : key_ + "." + name, node_[name])
        .fail("unknown key (known here: " + list + ")");
  }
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

namespace {

// A document may not nest deeper than this, nor hold more nodes once aliases are expanded
// (a "billion laughs" file of a few hundred bytes expands to 10^9 nodes).
constexpr int kMaxDepth = 64;
constexpr std::size_t kMaxNodes = 200000;

std::string childKey(const std::string& parent, const std::string& name) {
  return parent.empty() ? name : parent + "." + name;
}

/// Refuses a key given twice in one map, anywhere in the document (yaml-cpp keeps both and
/// reads the first, so the second would be silently ignored).
void refuseDuplicateKeys(const YAML::Node& n, const std::string& path, const std::string& key,
                         int depth, std::size_t& nodes) {
  if (++nodes > kMaxNodes) {
    throw ConfigError(path, key,
                      "the document holds over " + std::to_string(kMaxNodes) +
                          " values (aliases expanded): not a configuration file");
  }
  if (depth > kMaxDepth) {
    throw ConfigError(path, key, "nested deeper than " + std::to_string(kMaxDepth) + " levels");
  }
  if (n.IsMap()) {
    std::map<std::string, int> seen;  // key -> line (1-based)
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) {
        refuseDuplicateKeys(kv.second, path, key, depth + 1, nodes);
        continue;
      }
      const std::string& name = kv.first.Scalar();
      const int line = kv.first.Mark().line + 1;
      const auto [it, fresh] = seen.emplace(name, line);
      if (!fresh) {
        throw ConfigError(path, childKey(key, name),
                          "the key is given twice (line " + std::to_string(it->second) +
                              " and line " + std::to_string(line) + "): give it once");
      }
      refuseDuplicateKeys(kv.second, path, childKey(key, name), depth + 1, nodes);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      refuseDuplicateKeys(n[i], path, key + "[" + std::to_string(i) + "]", depth + 1, nodes);
    }
  }
}

}  // namespace

YAML::Node loadYamlFile(const std::string& path) {
  // Regular file, at most 1 MB, never blocking: ConfigError naming the file otherwise.
  const std::string text = readConfigFile(path);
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
  std::size_t nodes = 0;
  refuseDuplicateKeys(root, path, "", 0, nodes);
  return root;
}

}  // namespace clickgo::core
