// SPDX-License-Identifier: Apache-2.0
/// Borrowed, non-owning views of sensor data: images, depth maps and point sets.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "edgepose/core/time.hpp"

namespace edgepose::core {

enum class PixelFormat : std::uint8_t { mono8, mono16, rgb8, bgr8, bayer_rg8, bayer_gb8 };

/// Bytes per pixel of a packed format.
constexpr std::size_t bytes_per_pixel(PixelFormat f) noexcept {
  switch (f) {
    case PixelFormat::mono16: return 2;
    case PixelFormat::rgb8:
    case PixelFormat::bgr8: return 3;
    default: return 1;
  }
}

/// A 2D image in a buffer someone else owns; valid until that buffer is released.
struct ImageView {
  const std::byte* data = nullptr;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t stride_bytes = 0;  ///< bytes from one row to the next (>= width * bpp)
  PixelFormat format = PixelFormat::mono8;
  FrameMeta meta;

  bool empty() const noexcept { return data == nullptr || width == 0 || height == 0; }
  const std::byte* row(std::uint32_t y) const noexcept { return data + std::size_t{y} * stride_bytes; }
};

/// A depth map of 16-bit samples; metres = raw * depth_scale_m, raw 0 means "no return".
struct DepthView {
  const std::uint16_t* data = nullptr;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t stride_bytes = 0;
  float depth_scale_m = 0.001f;  ///< metres per raw unit (PrimeSense/RealSense: 1 mm)
  FrameMeta meta;

  bool empty() const noexcept { return data == nullptr || width == 0 || height == 0; }
  std::uint16_t at(std::uint32_t x, std::uint32_t y) const noexcept {
    return reinterpret_cast<const std::uint16_t*>(reinterpret_cast<const std::byte*>(data) +
                                                  std::size_t{y} * stride_bytes)[x];
  }
};

/// One lidar or depth point. Relative time lets estimators deskew a sweep.
struct Point {
  float x_m = 0;
  float y_m = 0;
  float z_m = 0;
  float intensity = 0;   ///< sensor units (reflectivity 0..255 on most lidars)
  float t_rel_s = 0;     ///< seconds since the scan's t_sample_ns; 0 when unknown
  std::uint16_t ring = 0;  ///< laser / beam index; 0 when unknown
};

/// What a scan's points actually carry (a PCD with x y z only has neither time nor ring).
enum PointFields : std::uint8_t {
  kFieldXyz = 1U << 0,
  kFieldIntensity = 1U << 1,
  kFieldTime = 1U << 2,
  kFieldRing = 1U << 3,
};

/// A set of points (one sweep) in a buffer someone else owns.
struct PointsView {
  std::span<const Point> points;
  std::uint8_t fields = kFieldXyz;  ///< PointFields bits
  FrameMeta meta;

  std::size_t size() const noexcept { return points.size(); }
  bool has(PointFields f) const noexcept { return (fields & f) != 0; }
};

}  // namespace edgepose::core
