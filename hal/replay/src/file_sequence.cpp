// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/replay/file_sequence.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "edgepose/core/time.hpp"
#include "edgepose/hal/clock.hpp"

namespace edgepose::hal::replay {

using core::Errc;
using core::fail;
using core::make_error;
namespace fs = std::filesystem;

namespace {
bool has_extension(const fs::path& p, std::span<const std::string_view> extensions) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return std::find(extensions.begin(), extensions.end(), ext) != extensions.end();
}

std::string join(std::span<const std::string_view> extensions) {
  std::string out;
  for (std::string_view e : extensions) out.append(out.empty() ? "" : " ").append(e);
  return out;
}
}  // namespace

core::Status FileSequence::open(const std::string& path, std::span<const std::string_view> extensions) {
  files_.clear();
  position_ = 0;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    return fail(make_error(Errc::not_found, "replay", "%s: no such file or folder", path.c_str()));
  }
  if (fs::is_directory(st)) {
    for (const auto& entry : fs::directory_iterator(path, ec)) {
      if (entry.is_regular_file() && has_extension(entry.path(), extensions)) files_.push_back(entry.path().string());
    }
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) {
      return fail(make_error(Errc::invalid_config, "replay", "%s: folder holds no %s files", path.c_str(),
                             join(extensions).c_str()));
    }
    return {};
  }
  if (!has_extension(path, extensions)) {
    return fail(make_error(Errc::invalid_config, "replay", "%s: expected a folder or a %s file", path.c_str(),
                           join(extensions).c_str()));
  }
  files_.push_back(path);
  return {};
}

const char* FileSequence::next() noexcept {
  if (position_ == files_.size()) {
    if (!loop_ || files_.empty()) return nullptr;
    position_ = 0;
  }
  return files_[position_++].c_str();
}

core::Status ReplayPacer::wait(std::int64_t timeout_ns) noexcept {
  if (period_ns_ == 0) return {};
  SteadyClock clock;
  const std::int64_t now = clock.now_ns();
  if (next_due_ns_ == 0) next_due_ns_ = now;
  if (next_due_ns_ - now > timeout_ns) {
    clock.sleep_until_ns(now + timeout_ns);
    return fail(make_error(Errc::timeout, "replay", "next sample due in %lld ms",
                           static_cast<long long>((next_due_ns_ - now) / core::kNsPerMs)));
  }
  clock.sleep_until_ns(next_due_ns_);
  // Keep the grid; after a long stall, restart from now instead of bursting to catch up.
  next_due_ns_ = std::max(next_due_ns_ + period_ns_, clock.now_ns());
  return {};
}

}  // namespace edgepose::hal::replay
