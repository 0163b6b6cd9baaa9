// SPDX-License-Identifier: Apache-2.0
/// JsonLine: builds one JSON object on one line, for --json outputs (machine-read, so exact).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace edgepose::tools {

class JsonLine {
 public:
  JsonLine& add(std::string_view key, std::string_view value);
  JsonLine& add(std::string_view key, const char* value) { return add(key, std::string_view(value)); }
  JsonLine& add(std::string_view key, double value);
  JsonLine& add(std::string_view key, std::uint64_t value);
  JsonLine& add(std::string_view key, bool value);
  /// A value already in JSON (a nested object or list).
  JsonLine& add_raw(std::string_view key, std::string_view json);
  std::string str() const { return "{" + body_ + "}"; }

  static std::string quote(std::string_view s);

 private:
  void key(std::string_view k);
  std::string body_;
};

}  // namespace edgepose::tools
