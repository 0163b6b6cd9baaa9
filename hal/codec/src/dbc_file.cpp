// SPDX-License-Identifier: Apache-2.0
#include "edgepose/codec/dbc_file.hpp"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace edgepose::codec {

namespace {

using core::Errc;
using core::fail;
using core::make_error;

/// A cursor over one line: skips blanks, reads words, numbers and quoted strings.
class LineReader {
 public:
  explicit LineReader(std::string_view line) : s_(line) {}
  void skip_space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
  }
  bool literal(char c) {
    skip_space();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  /// A word: letters, digits, '_' (identifiers and unsigned integers).
  std::string_view word() {
    skip_space();
    const std::size_t b = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) != 0 || s_[i_] == '_')) ++i_;
    return s_.substr(b, i_ - b);
  }
  bool number(double& out) { return parse(out); }
  bool integer(std::int64_t& out) { return parse(out); }
  template <typename T>
  bool parse(T& out) {
    skip_space();
    const char* b = s_.data() + i_;
    const auto r = std::from_chars(b, s_.data() + s_.size(), out);
    if (r.ec != std::errc()) return false;
    i_ += static_cast<std::size_t>(r.ptr - b);
    return true;
  }
  bool quoted(std::string& out) {
    if (!literal('"')) return false;
    const std::size_t end = s_.find('"', i_);
    if (end == std::string_view::npos) return false;
    out.assign(s_.substr(i_, end - i_));
    i_ = end + 1;
    return true;
  }
  bool at_end() {
    skip_space();
    return i_ >= s_.size();
  }

 private:
  std::string_view s_;
  std::size_t i_ = 0;
};

bool to_u32(std::string_view w, std::uint32_t& out) {
  const auto r = std::from_chars(w.data(), w.data() + w.size(), out);
  return r.ec == std::errc() && r.ptr == w.data() + w.size() && !w.empty();
}

constexpr std::uint32_t kExtendedFlag = 0x80000000U;

// BO_ <id> <name>: <dlc> <transmitter>
bool parse_message(LineReader& r, DbcMessage& m) {
  std::uint32_t id = 0;
  std::uint32_t dlc = 0;
  if (!to_u32(r.word(), id)) return false;
  m.name = std::string(r.word());
  if (m.name.empty() || !r.literal(':') || !to_u32(r.word(), dlc) || dlc > 8) return false;
  m.extended = (id & kExtendedFlag) != 0;
  m.id = id & ~kExtendedFlag;
  m.dlc = dlc;
  return true;
}

// SG_ <name> [M|m<n>] : <start>|<length>@<1|0><+|-> (<factor>,<offset>) [<min>|<max>] "<unit>" <receivers>
bool parse_signal(LineReader& r, DbcSignal& s) {
  s.name = std::string(r.word());
  if (s.name.empty()) return false;
  if (!r.literal(':')) return false;  // multiplexor indicators are not supported
  std::uint32_t start = 0;
  std::uint32_t length = 0;
  if (!to_u32(r.word(), start) || !r.literal('|') || !to_u32(r.word(), length) || !r.literal('@')) return false;
  if (r.literal('1')) {
    s.little_endian = true;
  } else if (r.literal('0')) {
    s.little_endian = false;
  } else {
    return false;
  }
  if (r.literal('-')) {
    s.is_signed = true;
  } else if (r.literal('+')) {
    s.is_signed = false;
  } else {
    return false;
  }
  s.start_bit = start;
  s.length = length;
  if (!r.literal('(') || !r.number(s.factor) || !r.literal(',') || !r.number(s.offset) || !r.literal(')')) return false;
  if (!r.literal('[') || !r.number(s.minimum) || !r.literal('|') || !r.number(s.maximum) || !r.literal(']')) return false;
  return r.quoted(s.unit);
}

/// Bits of a signal, in order from least to most significant, as payload bit indices (byte*8 + bit).
/// Returns false when the signal does not fit in 8 bytes.
template <typename F>
bool for_each_bit(const DbcSignal& s, F&& f) {
  if (s.length == 0 || s.length > 64) return false;
  if (s.little_endian) {
    if (s.start_bit + s.length > 64) return false;
    for (unsigned i = 0; i < s.length; ++i) f(i, s.start_bit + i);
    return true;
  }
  // Motorola: start bit is the MSB; walk towards the LSB: down within a byte, then to bit 7 of
  // the next byte (Vector DBC "sawtooth" numbering).
  unsigned pos = s.start_bit;
  for (unsigned i = 0; i < s.length; ++i) {
    if (pos >= 64) return false;
    f(s.length - 1 - i, pos);
    if (i + 1 < s.length) pos = (pos % 8 == 0) ? pos + 15 : pos - 1;
  }
  return true;
}

}  // namespace

const DbcSignal* DbcMessage::signal(std::string_view n) const noexcept {
  for (const DbcSignal& s : signals) {
    if (s.name == n) return &s;
  }
  return nullptr;
}

const DbcMessage* DbcFile::message(std::uint32_t id, bool extended) const noexcept {
  for (const DbcMessage& m : messages) {
    if (m.id == id && m.extended == extended) return &m;
  }
  return nullptr;
}

const DbcMessage* DbcFile::message(std::string_view n) const noexcept {
  for (const DbcMessage& m : messages) {
    if (m.name == n) return &m;
  }
  return nullptr;
}

core::Result<DbcFile> parse_dbc(std::string_view text) {
  DbcFile file;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    LineReader r(line);
    const std::string_view keyword = r.word();
    bool ok = true;
    if (keyword == "BO_") {
      DbcMessage m;
      ok = parse_message(r, m);
      if (ok) file.messages.push_back(std::move(m));
    } else if (keyword == "SG_") {
      DbcSignal s;
      ok = !file.messages.empty() && parse_signal(r, s) && for_each_bit(s, [](unsigned, unsigned) {});
      if (ok) file.messages.back().signals.push_back(std::move(s));
    } else if (keyword == "VAL_") {
      // VAL_ <id> <signal> <value> "<text>" ... ; (a bare "VAL_" is the NS_ section's list)
      std::uint32_t id = 0;
      const std::string_view id_word = r.word();
      if (id_word.empty() && r.at_end()) continue;
      ok = to_u32(id_word, id);
      const std::string_view name = r.word();
      DbcSignal* target = nullptr;
      for (DbcMessage& m : file.messages) {
        if (m.id == (id & ~kExtendedFlag) && m.extended == ((id & kExtendedFlag) != 0)) {
          for (DbcSignal& s : m.signals) {
            if (s.name == name) target = &s;
          }
        }
      }
      ok = ok && target != nullptr;
      while (ok && !r.literal(';')) {
        std::int64_t v = 0;
        std::string label;
        ok = r.integer(v) && r.quoted(label);
        if (ok) target->values.emplace_back(v, std::move(label));
      }
    }
    if (!ok) {
      return fail(make_error(Errc::corrupt_data, "dbc", "line %zu: cannot parse '%.*s'", line_no,
                             static_cast<int>(line.size() > 80 ? 80 : line.size()), line.data()));
    }
  }
  return file;
}

core::Result<DbcFile> load_dbc(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    return fail(core::make_sys_error(err == ENOENT ? Errc::not_found : Errc::io_error, err, "dbc", "cannot open %s", path.c_str()));
  }
  std::ostringstream text;
  text << in.rdbuf();
  auto file = parse_dbc(text.str());
  if (!file) {
    return fail(make_error(file.error().code, "dbc", "%s: %s", path.c_str(), file.error().message().data()));
  }
  return file;
}

std::int64_t raw_value(const DbcSignal& s, const std::array<std::uint8_t, 8>& data) noexcept {
  std::uint64_t v = 0;
  (void)for_each_bit(s, [&](unsigned value_bit, unsigned payload_bit) {
    v |= static_cast<std::uint64_t>((data[payload_bit / 8] >> (payload_bit % 8)) & 1U) << value_bit;
  });
  if (s.is_signed && s.length < 64 && ((v >> (s.length - 1)) & 1U) != 0) {
    v |= ~std::uint64_t{0} << s.length;  // sign-extend
  }
  return static_cast<std::int64_t>(v);
}

double physical_value(const DbcSignal& s, const std::array<std::uint8_t, 8>& data) noexcept {
  const std::int64_t raw = raw_value(s, data);
  const double r = s.is_signed ? static_cast<double>(raw) : static_cast<double>(static_cast<std::uint64_t>(raw));
  return r * s.factor + s.offset;
}

}  // namespace edgepose::codec
