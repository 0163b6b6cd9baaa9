// SPDX-License-Identifier: Apache-2.0
/// YAML field readers for configuration files (board files, estimator configs): typed reads
/// with ranges, unknown-key detection, and messages that name the key path.
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <stdexcept>
#include <string>

namespace edgepose::tools {

/// Thrown inside the loader only, turned into one Error at its edge.
struct SchemaError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline std::string shown(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

/// Reads one YAML mapping, remembering its key path for messages and which keys were used,
/// so that unknown (misspelt) keys are reported instead of silently ignored.
class Fields {
 public:
  Fields(const YAML::Node& node, std::string where) : node_(node), where_(std::move(where)) {
    if (!node_.IsMap()) fail_at(where_, "expected a mapping, got " + shown(node_));
  }

  [[noreturn]] static void fail_at(const std::string& key, const std::string& what) {
    throw SchemaError(key + ": " + what);
  }

  std::string key(const std::string& name) const { return where_.empty() ? name : where_ + "." + name; }

  YAML::Node get(const std::string& name, bool required) {
    used_.insert(name);
    const YAML::Node n = node_[name];
    if (!n && required) fail_at(key(name), "missing (required)");
    return n;
  }

  std::string string(const std::string& name, bool required, const std::string& fallback = "") {
    const YAML::Node n = get(name, required);
    if (!n) return fallback;
    if (!n.IsScalar()) fail_at(key(name), "expected a string, got " + shown(n));
    return n.Scalar();
  }

  std::string one_of(const std::string& name, const std::set<std::string>& allowed, bool required,
                     const std::string& fallback = "") {
    const std::string v = string(name, required, fallback);
    if (!n_present(name) && !required) return fallback;
    if (!allowed.contains(v)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : "|") + a;
      fail_at(key(name), "expected one of " + list + ", got '" + v + "'");
    }
    return v;
  }

  double number(const std::string& name, double min, double max, double fallback) {
    const YAML::Node n = get(name, false);
    if (!n) return fallback;
    double v = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !(v >= min && v <= max)) {
      fail_at(key(name), "expected a number in [" + format(min) + ", " + format(max) + "], got " + shown(n));
    }
    return v;
  }

  std::size_t count(const std::string& name, std::size_t min, std::size_t max, std::size_t fallback) {
    const YAML::Node n = get(name, false);
    if (!n) return fallback;
    long long v = 0;
    if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v) || v < static_cast<long long>(min) ||
        v > static_cast<long long>(max)) {
      fail_at(key(name), "expected a whole number in [" + std::to_string(min) + ", " + std::to_string(max) +
                             "], got " + shown(n));
    }
    return static_cast<std::size_t>(v);
  }

  bool boolean(const std::string& name, bool fallback) {
    const YAML::Node n = get(name, false);
    if (!n) return fallback;
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) fail_at(key(name), "expected true or false, got " + shown(n));
    return v;
  }

  /// Call last: any key not read is a mistake in the file.
  void reject_unknown() const {
    for (const auto& kv : node_) {
      const std::string k = kv.first.Scalar();
      if (!used_.contains(k)) fail_at(key(k), "unknown field (misspelt?)");
    }
  }

 private:
  bool n_present(const std::string& name) const { return static_cast<bool>(node_[name]); }
  static std::string format(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
  }

  YAML::Node node_;
  std::string where_;
  std::set<std::string> used_;
};


}  // namespace edgepose::tools
