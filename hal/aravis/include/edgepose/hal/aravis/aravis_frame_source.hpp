// SPDX-License-Identifier: Apache-2.0
/// AravisFrameSource: a GigE Vision camera (Basler ace, any GenICam device) through Aravis 0.8.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "edgepose/hal/frame_source.hpp"

namespace edgepose::hal::aravis {

enum class TriggerMode : std::uint8_t {
  free_run,  ///< TriggerMode Off: the camera streams at frame_rate_hz
  software,  ///< TriggerSource Software: one frame per software_trigger()
  hardware,  ///< TriggerSource = trigger_line (Basler "Line1"), rising edge
};

/// Health beyond SourceStats.
struct AravisStats {
  std::uint64_t incomplete_buffers = 0;  ///< buffers Aravis finished with missing packets / timeout
  std::uint64_t block_id_gaps = 0;       ///< frames never seen: skipped GVSP block ids (16-bit wrap)
  std::uint64_t block_id_resyncs = 0;    ///< ids that went backwards (camera restarted)
  std::uint64_t underruns = 0;           ///< Aravis: a frame arrived while no buffer was queued
  std::uint64_t stream_frames = 0;       ///< Aravis: frames its receive thread finished, complete or not
  std::uint64_t triggers = 0;            ///< software triggers sent
  std::uint64_t liveness_probes = 0;     ///< GVCP reads made because acquire() saw no frame
};

/// What the camera reports after configure() applied the settings (cameras round values).
struct AravisSettings {
  std::uint32_t sensor_width = 0, sensor_height = 0;
  std::uint32_t x = 0, y = 0, width = 0, height = 0;  ///< the ROI in effect
  double exposure_us = 0;
  double gain = 0;  ///< in the camera's unit: dB for SFNC Gain, raw counts for Basler GainRaw
  double frame_rate_hz = 0;
  std::uint32_t packet_size_bytes = 0;
  std::uint32_t payload_bytes = 0;
  const char* exposure_feature = "";    ///< which name the camera took: ExposureTime or ExposureTimeAbs
  const char* gain_feature = "";        ///< Gain or GainRaw
  const char* frame_rate_feature = "";  ///< AcquisitionFrameRate or AcquisitionFrameRateAbs
  std::string serial, model, vendor, address;
};

/// Frames are handed out without copying: each pool slot is wrapped once in an ArvBuffer
/// (arv_buffer_new_full with our memory), Aravis writes the image there, acquire() lends
/// that slot as the ImageView, and release() queues it back to the stream. A frame held
/// by the consumer is a buffer the camera cannot fill: hold more than `buffers` - 1 and the
/// camera's frames are lost (counted in underruns and block_id_gaps).
///
/// Disconnects: when acquire() sees no frame within its deadline it reads the camera's
/// Version register over GVCP (GvcpClient, control_timeout_ms); no answer means
/// `disconnected`. Later acquire() calls try to reopen the camera, waiting
/// reconnect_backoff_min_ms, doubling to reconnect_backoff_max_ms, between tries; success
/// counts a reconnect and re-applies every setting. Only configure(), start(), the liveness
/// probe and reconnects allocate (Aravis and GLib inside; see docs/aravis.md).
class AravisFrameSource final : public FrameSource {
 public:
  struct Roi {
    std::uint32_t x = 0;
    std::uint32_t y = 0;
    std::uint32_t width = 0;   ///< 0: the whole sensor width from x
    std::uint32_t height = 0;  ///< 0: the whole sensor height from y
  };
  struct Config {
    std::string address;  ///< camera IPv4; opened directly when given (fast: no discovery)
    std::string serial;   ///< else: discovered on every interface (~1 s) and matched by serial
    core::PixelFormat pixel_format = core::PixelFormat::mono8;  ///< mono8, mono16, rgb8, bgr8, bayer_rg8, bayer_gb8
    double exposure_us = 0;     ///< 0: keep the camera's value
    double gain = -1;           ///< < 0: keep; else in the camera's unit (see AravisSettings::gain)
    Roi roi;
    double frame_rate_hz = 0;   ///< 0: keep; free-run only
    TriggerMode trigger = TriggerMode::free_run;
    std::string trigger_line = "Line1";  ///< TriggerSource for TriggerMode::hardware
    std::uint32_t packet_size_bytes = 0; ///< GVSP packet size; 0: keep the camera's
    /// Receive socket buffer. 0: Aravis's AUTO (one payload, PLATFORM.md) for payloads of
    /// 1 MiB and more, else a FIXED 1 MiB: AUTO's one-payload buffer loses packets of small
    /// frames at high rates (measured: 64x48 at 500 fps). > 0: FIXED at that many bytes. The
    /// kernel caps both at net.core.rmem_max.
    std::uint32_t socket_buffer_bytes = 0;
    std::size_t buffers = 4;             ///< pool slots, 2 .. 64
    std::uint64_t frame_count = 0;       ///< 0: stream forever; N: end_of_stream after N frames per start()
    int control_timeout_ms = 200;        ///< GVCP liveness probe deadline
    int reconnect_backoff_min_ms = 100;
    int reconnect_backoff_max_ms = 2000;
  };

  explicit AravisFrameSource(Config config);
  ~AravisFrameSource() override;

  std::string_view backend() const noexcept override { return "aravis"; }
  SourceStats stats() const noexcept override;
  AravisStats aravis_stats() const noexcept;
  /// Valid after configure(); refreshed on each reconnect.
  const AravisSettings& settings() const noexcept;

  /// Asks the camera for one frame (TriggerSoftware). Errors: invalid_state (not running, or
  /// trigger is not TriggerMode::software), disconnected, io_error (the camera refused).
  core::Status software_trigger() noexcept;

 private:
  /// Errors: invalid_config (a field out of range, a pixel format or trigger line the camera
  /// lacks), not_found (no camera at that address / with that serial), unsupported (the
  /// camera has none of the names for a setting that was asked for), io_error.
  core::Status on_configure() override;
  /// Errors: disconnected, io_error.
  core::Status on_start() override;
  void on_stop() noexcept override;
  /// Errors: invalid_state, timeout (counted), disconnected (counted once per loss; also
  /// while the camera stays away), corrupt_data (an incomplete buffer: counted, requeued; the
  /// next call may succeed), busy (every buffer lent), end_of_stream (frame_count reached).
  /// Returns within timeout_ns + control_timeout_ms, except that a reconnect's reopen takes
  /// what Aravis needs to open the camera (tens of ms on a LAN).
  core::Result<Frame> on_acquire(std::int64_t timeout_ns) noexcept override;
  core::Status on_release(const Frame& frame) noexcept override;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace edgepose::hal::aravis
