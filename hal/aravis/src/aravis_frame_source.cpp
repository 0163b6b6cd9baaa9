// SPDX-License-Identifier: Apache-2.0
#include "edgepose/hal/aravis/aravis_frame_source.hpp"

#include <arv.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <thread>

#include "aravis_error.hpp"
#include "camera_features.hpp"
#include "edgepose/core/buffer_pool.hpp"
#include "edgepose/hal/aravis/block_id_tracker.hpp"
#include "edgepose/hal/aravis/gvcp_client.hpp"

namespace edgepose::hal::aravis {

using core::Errc;
using core::fail;
using core::make_error;

namespace {

constexpr std::size_t kMaxBuffers = core::BufferPool::kMaxBuffers;
constexpr std::size_t kAlignment = 64;
constexpr std::uint32_t kMinSocketBuffer = 1U << 20;

ArvPixelFormat arv_format(core::PixelFormat f) noexcept {
  switch (f) {
    case core::PixelFormat::mono16: return ARV_PIXEL_FORMAT_MONO_16;
    case core::PixelFormat::rgb8: return ARV_PIXEL_FORMAT_RGB_8_PACKED;
    case core::PixelFormat::bgr8: return ARV_PIXEL_FORMAT_BGR_8_PACKED;
    case core::PixelFormat::bayer_rg8: return ARV_PIXEL_FORMAT_BAYER_RG_8;
    case core::PixelFormat::bayer_gb8: return ARV_PIXEL_FORMAT_BAYER_GB_8;
    default: return ARV_PIXEL_FORMAT_MONO_8;
  }
}

const char* status_name(ArvBufferStatus s) noexcept {
  switch (s) {
    case ARV_BUFFER_STATUS_TIMEOUT: return "frame timeout";
    case ARV_BUFFER_STATUS_MISSING_PACKETS: return "missing packets";
    case ARV_BUFFER_STATUS_WRONG_PACKET_ID: return "wrong packet id";
    case ARV_BUFFER_STATUS_SIZE_MISMATCH: return "image larger than the buffer";
    case ARV_BUFFER_STATUS_ABORTED: return "aborted";
    case ARV_BUFFER_STATUS_CLEARED: return "cleared";
    case ARV_BUFFER_STATUS_FILLING: return "still filling";
    default: return "unknown status";
  }
}

std::int64_t clock_ns(clockid_t id) noexcept {
  timespec ts{};
  ::clock_gettime(id, &ts);
  return std::int64_t{ts.tv_sec} * core::kNsPerS + ts.tv_nsec;
}

/// Aravis stamps a buffer's arrival on the wall clock (g_get_real_time); move it onto
/// CLOCK_MONOTONIC with the offset between the two clocks now.
std::int64_t arrival_on_monotonic(std::uint64_t system_ns) noexcept {
  const std::int64_t mono = core::monotonic_now_ns();
  if (system_ns == 0) return mono;
  const std::int64_t t = static_cast<std::int64_t>(system_ns) - (clock_ns(CLOCK_REALTIME) - mono);
  return t > mono ? mono : t;
}

}  // namespace

struct AravisFrameSource::Impl {
  Config config;
  // The pool: our memory, wrapped once per slot in an ArvBuffer that Aravis fills in place.
  struct FreeAligned {
    void operator()(std::byte* p) const noexcept { std::free(p); }
  };
  std::unique_ptr<std::byte, FreeAligned> storage;
  std::size_t slot_bytes = 0;
  std::size_t slots = 0;
  std::array<ArvBuffer*, kMaxBuffers> buffers{};  // one permanent reference each, ours
  std::array<bool, kMaxBuffers> lent{};
  std::size_t lent_count = 0;

  ArvCamera* camera = nullptr;  // owns the device
  ArvDevice* device = nullptr;  // borrowed from camera
  ArvStream* stream = nullptr;  // lives from start to stop
  gulong control_lost_handler = 0;
  std::atomic<bool> control_lost{false};
  GvcpClient gvcp;
  std::string address;  // resolved camera address (config or discovery)
  std::thread reaper;   // releases a lost camera's Aravis objects without blocking acquire()
  std::shared_ptr<std::atomic<bool>> reaper_done = std::make_shared<std::atomic<bool>>(true);  // shared: a detached reaper outlives us

  bool connected = false;
  bool running = false;
  std::int64_t next_reconnect_ns = 0;
  int backoff_ms = 0;
  std::uint64_t sequence = 0;
  std::uint64_t run_delivered = 0;
  BlockIdTracker block_ids;  // fed with complete frames only
  std::uint64_t incomplete_since_complete = 0;
  std::uint64_t underruns_before = 0;  // counted by streams already destroyed
  std::uint64_t stream_frames_before = 0;
  SourceStats stats;
  AravisStats astats;
  AravisSettings settings;

  ~Impl() {
    if (camera != nullptr && !camera_answers()) {
      // Gone: Aravis would retry its goodbyes for seconds; a detached helper does that.
      lose_camera();
      if (reaper.joinable()) reaper.detach();
    }
    if (stream != nullptr && camera != nullptr) {  // destroyed while streaming: stop the camera too
      GError* error = nullptr;
      arv_camera_stop_acquisition(camera, &error);
      if (error != nullptr) g_error_free(error);
    }
    close_stream();
    close_camera();
    join_reaper();
    for (std::size_t i = 0; i < slots; ++i) {
      if (buffers[i] != nullptr) g_object_unref(buffers[i]);
    }
  }

  void join_reaper() noexcept {
    if (reaper.joinable()) reaper.join();
  }

  // --- opening -----------------------------------------------------------------------------

  core::Status resolve_address() {
    if (!config.address.empty()) {
      address = config.address;
      return {};
    }
    arv_update_device_list();  // GVCP discovery on every interface, ~1 s
    const unsigned n = arv_get_n_devices();
    for (unsigned i = 0; i < n; ++i) {
      const char* serial = arv_get_device_serial_nbr(i);
      const char* protocol = arv_get_device_protocol(i);
      const char* found = arv_get_device_address(i);
      if (serial != nullptr && config.serial == serial && protocol != nullptr &&
          std::strcmp(protocol, "GigEVision") == 0 && found != nullptr) {
        address = found;
        return {};
      }
    }
    return fail(make_error(Errc::not_found, "aravis", "no GigE Vision camera with serial '%s' among %u found",
                           config.serial.c_str(), n));
  }

  /// Opens the camera at `address` and applies every setting. Allocates (Aravis, GLib).
  core::Status open_camera() {
    EDGEPOSE_TRY(gvcp.open(address));
    // Ask first with our own deadline: Aravis would spend seconds retrying a dead address.
    if (auto alive = gvcp.read_register(GvcpClient::kVersionRegister, config.control_timeout_ms); !alive) {
      core::Error e = alive.error();
      if (e.code == Errc::timeout || e.code == Errc::disconnected) {
        return fail(make_error(Errc::disconnected, "aravis", "no GigE Vision camera answers at %s (%s)",
                               address.c_str(), to_string(e.code).data()));
      }
      return fail(e);
    }
    GInetAddress* interface_address = g_inet_address_new_from_string(gvcp.local_address());
    GInetAddress* device_address = g_inet_address_new_from_string(address.c_str());
    GError* error = nullptr;
    ArvDevice* dev = arv_gv_device_new(interface_address, device_address, &error);
    g_object_unref(interface_address);
    g_object_unref(device_address);
    if (dev == nullptr) return fail(take_error(error, "open camera"));
    camera = arv_camera_new_with_device(dev, &error);
    g_object_unref(dev);  // the camera holds its own reference
    if (camera == nullptr) return fail(take_error(error, "open camera"));
    device = arv_camera_get_device(camera);
    control_lost = false;
    control_lost_handler = g_signal_connect(device, "control-lost", G_CALLBACK(&Impl::on_control_lost), this);
    // PLATFORM.md: as root, Aravis receives through a packet socket that sees nothing under
    // qemu-user or without privileges; the plain UDP socket works everywhere.
    arv_gv_device_set_stream_options(ARV_GV_DEVICE(device), ARV_GV_STREAM_OPTION_PACKET_SOCKET_DISABLED);
    connected = true;
    return apply_settings();
  }

  static void on_control_lost(ArvDevice* /*device*/, gpointer self) {
    static_cast<Impl*>(self)->control_lost = true;  // from Aravis's heartbeat thread
  }

  core::Status check(GError* error, const char* what) {
    if (error != nullptr) return fail(take_error(error, what));
    return {};
  }

  core::Status apply_settings() {
    GError* error = nullptr;
    AravisSettings& s = settings;
    s.address = address;
    auto text = [](const char* v) { return std::string(v != nullptr ? v : ""); };
    s.vendor = text(arv_camera_get_vendor_name(camera, nullptr));
    s.model = text(arv_camera_get_model_name(camera, nullptr));
    s.serial = text(arv_camera_get_device_serial_number(camera, nullptr));

    arv_camera_set_pixel_format(camera, arv_format(config.pixel_format), &error);
    EDGEPOSE_TRY(check(error, "PixelFormat"));

    gint sw = 0, sh = 0;
    arv_camera_get_sensor_size(camera, &sw, &sh, &error);
    EDGEPOSE_TRY(check(error, "sensor size"));
    s.sensor_width = static_cast<std::uint32_t>(sw);
    s.sensor_height = static_cast<std::uint32_t>(sh);
    const Roi& r = config.roi;
    if (r.x >= s.sensor_width || r.y >= s.sensor_height || r.x + r.width > s.sensor_width ||
        r.y + r.height > s.sensor_height) {
      return fail(make_error(Errc::invalid_config, "aravis", "roi %u,%u %ux%u outside the %ux%u sensor", r.x, r.y, r.width,
                             r.height, s.sensor_width, s.sensor_height));
    }
    const std::uint32_t w = r.width ? r.width : s.sensor_width - r.x;
    const std::uint32_t h = r.height ? r.height : s.sensor_height - r.y;
    arv_camera_set_region(camera, static_cast<gint>(r.x), static_cast<gint>(r.y), static_cast<gint>(w),
                          static_cast<gint>(h), &error);
    EDGEPOSE_TRY(check(error, "region (OffsetX/OffsetY/Width/Height)"));

    EDGEPOSE_TRY(apply_trigger());

    if (const char* f = first_available(device, kExposureNames)) {
      s.exposure_feature = f;
      if (config.exposure_us > 0) EDGEPOSE_TRY(set_number(device, f, config.exposure_us));
      auto v = get_number(device, f);
      EDGEPOSE_TRY(v);
      s.exposure_us = *v;
    } else if (config.exposure_us > 0) {
      return fail(make_error(Errc::unsupported, "aravis", "camera has neither ExposureTime nor ExposureTimeAbs"));
    }
    if (const char* f = first_available(device, kGainNames)) {
      s.gain_feature = f;
      if (config.gain >= 0) EDGEPOSE_TRY(set_number(device, f, config.gain));
      auto v = get_number(device, f);
      EDGEPOSE_TRY(v);
      s.gain = *v;
    } else if (config.gain >= 0) {
      return fail(make_error(Errc::unsupported, "aravis", "camera has neither Gain nor GainRaw"));
    }
    if (const char* f = first_available(device, kFrameRateNames)) {
      s.frame_rate_feature = f;
      if (config.frame_rate_hz > 0) {
        // Basler and SFNC: the rate is only honoured while AcquisitionFrameRateEnable is true.
        if (first_available(device, {"AcquisitionFrameRateEnable"}) != nullptr) {
          arv_device_set_boolean_feature_value(device, "AcquisitionFrameRateEnable", TRUE, &error);
          EDGEPOSE_TRY(check(error, "AcquisitionFrameRateEnable"));
        }
        EDGEPOSE_TRY(set_number(device, f, config.frame_rate_hz));
      }
      auto v = get_number(device, f);
      EDGEPOSE_TRY(v);
      s.frame_rate_hz = *v;
    } else if (config.frame_rate_hz > 0) {
      return fail(make_error(Errc::unsupported, "aravis", "camera has neither AcquisitionFrameRate nor AcquisitionFrameRateAbs"));
    }

    if (config.packet_size_bytes > 0) {
      arv_camera_gv_set_packet_size(camera, static_cast<gint>(config.packet_size_bytes), &error);
      EDGEPOSE_TRY(check(error, "packet size (GevSCPSPacketSize)"));
    }
    s.packet_size_bytes = arv_camera_gv_get_packet_size(camera, &error);
    EDGEPOSE_TRY(check(error, "packet size"));

    gint x = 0, y = 0, rw = 0, rh = 0;
    arv_camera_get_region(camera, &x, &y, &rw, &rh, &error);
    EDGEPOSE_TRY(check(error, "region"));
    s.x = static_cast<std::uint32_t>(x);
    s.y = static_cast<std::uint32_t>(y);
    s.width = static_cast<std::uint32_t>(rw);
    s.height = static_cast<std::uint32_t>(rh);
    s.payload_bytes = arv_camera_get_payload(camera, &error);
    EDGEPOSE_TRY(check(error, "PayloadSize"));
    return {};
  }

  core::Status apply_trigger() {
    GError* error = nullptr;
    arv_camera_set_acquisition_mode(camera, ARV_ACQUISITION_MODE_CONTINUOUS, &error);
    EDGEPOSE_TRY(check(error, "AcquisitionMode"));
    const bool has_selector = arv_device_get_feature(device, "TriggerSelector") != nullptr;
    if (has_selector) EDGEPOSE_TRY(set_enum(device, "TriggerSelector", "FrameStart"));
    if (config.trigger == TriggerMode::free_run) {
      if (arv_device_get_feature(device, "TriggerMode") != nullptr) EDGEPOSE_TRY(set_enum(device, "TriggerMode", "Off"));
      return {};
    }
    const char* source = config.trigger == TriggerMode::software ? "Software" : config.trigger_line.c_str();
    EDGEPOSE_TRY(set_enum(device, "TriggerMode", "On"));
    EDGEPOSE_TRY(set_enum(device, "TriggerSource", source));
    if (config.trigger == TriggerMode::hardware && arv_device_get_feature(device, "TriggerActivation") != nullptr) {
      EDGEPOSE_TRY(set_enum(device, "TriggerActivation", "RisingEdge"));
    }
    return {};
  }

  // --- streaming ---------------------------------------------------------------------------

  core::Status allocate_pool() {
    slots = config.buffers;
    slot_bytes = (std::size_t{settings.payload_bytes} + kAlignment - 1) / kAlignment * kAlignment;
    storage.reset(static_cast<std::byte*>(std::aligned_alloc(kAlignment, slot_bytes * slots)));
    if (!storage) {
      return fail(make_error(Errc::invalid_config, "aravis", "cannot allocate %zu buffers of %zu bytes", slots, slot_bytes));
    }
    for (std::size_t i = 0; i < slots; ++i) {
      buffers[i] = arv_buffer_new_full(settings.payload_bytes, storage.get() + i * slot_bytes,
                                       reinterpret_cast<gpointer>(static_cast<std::uintptr_t>(i)), nullptr);
    }
    return {};
  }

  void queue(std::size_t i) noexcept {
    g_object_ref(buffers[i]);  // the stream takes this reference; ours stays
    arv_stream_push_buffer(stream, buffers[i]);
  }

  core::Status open_stream() {
    GError* error = nullptr;
    stream = arv_camera_create_stream(camera, nullptr, nullptr, &error);
    if (stream == nullptr) return fail(take_error(error, "create stream"));
    // PLATFORM.md: with the packet socket off, a socket buffer sized to the payload (AUTO)
    // lets whole frames through at rate; small payloads need a floor (Config doc).
    if (ARV_IS_GV_STREAM(stream)) {
      const std::uint32_t fixed = config.socket_buffer_bytes != 0 ? config.socket_buffer_bytes
                                  : settings.payload_bytes < kMinSocketBuffer ? kMinSocketBuffer
                                                                              : 0;
      if (fixed == 0) {
        g_object_set(stream, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_AUTO, nullptr);
      } else {
        g_object_set(stream, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_FIXED, "socket-buffer-size",
                     static_cast<gint>(fixed), nullptr);
      }
    }
    for (std::size_t i = 0; i < slots; ++i) {
      if (!lent[i]) queue(i);
    }
    block_ids.reset();
    incomplete_since_complete = 0;
    arv_camera_start_acquisition(camera, &error);
    if (error != nullptr) return fail(take_error(error, "AcquisitionStart"));
    return {};
  }

  void close_stream() noexcept {
    if (stream == nullptr) return;
    guint64 completed = 0, failures = 0, underruns = 0;
    arv_stream_get_statistics(stream, &completed, &failures, &underruns);
    underruns_before += underruns;
    stream_frames_before += completed + failures;
    g_object_unref(stream);  // joins the receive thread; drops its references to our buffers
    stream = nullptr;
  }

  void close_camera() noexcept {
    if (camera == nullptr) return;
    if (control_lost_handler != 0) g_signal_handler_disconnect(device, control_lost_handler);
    control_lost_handler = 0;
    g_object_unref(camera);  // leaves control of the camera
    camera = nullptr;
    device = nullptr;
    gvcp.close();
    connected = false;
  }

  bool camera_answers() noexcept {
    ++astats.liveness_probes;
    if (control_lost) return false;
    auto r = gvcp.read_register(GvcpClient::kVersionRegister, config.control_timeout_ms);
    return r.has_value();
  }

  /// The camera is gone: count it, and let a helper thread release the Aravis objects, whose
  /// finalizers retry GVCP writes to the lost camera for seconds.
  void lose_camera() noexcept {
    ++stats.disconnects;
    if (stream != nullptr) {
      guint64 completed = 0, failures = 0, underruns = 0;
      arv_stream_get_statistics(stream, &completed, &failures, &underruns);
      underruns_before += underruns;
      stream_frames_before += completed + failures;
    }
    if (control_lost_handler != 0) g_signal_handler_disconnect(device, control_lost_handler);
    control_lost_handler = 0;
    ArvStream* old_stream = stream;
    ArvCamera* old_camera = camera;
    stream = nullptr;
    camera = nullptr;
    device = nullptr;
    gvcp.close();
    connected = false;
    join_reaper();
    // The old stream's receive thread may still hold our buffers, and its finalizer writes
    // "stop streaming" to the camera's address: reconnect() waits for reaper_done so neither
    // can touch the new connection.
    try {
      reaper_done = std::make_shared<std::atomic<bool>>(false);
      reaper = std::thread([old_stream, old_camera, done = reaper_done] {
        if (old_stream != nullptr) g_object_unref(old_stream);
        if (old_camera != nullptr) g_object_unref(old_camera);
        *done = true;
      });
    } catch (...) {  // no thread: release here, slowly
      if (old_stream != nullptr) g_object_unref(old_stream);
      if (old_camera != nullptr) g_object_unref(old_camera);
      *reaper_done = true;
    }
    backoff_ms = config.reconnect_backoff_min_ms;
    next_reconnect_ns = core::monotonic_now_ns() + std::int64_t{backoff_ms} * core::kNsPerMs;
  }

  /// While disconnected: tries to reopen once the backoff has passed, within the deadline.
  core::Status reconnect(std::int64_t deadline_ns) noexcept {
    while (!*reaper_done && core::monotonic_now_ns() < deadline_ns) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!*reaper_done) {
      return fail(make_error(Errc::disconnected, "aravis", "camera %s lost; still releasing the old connection",
                             address.c_str()));
    }
    join_reaper();
    std::int64_t now = core::monotonic_now_ns();
    if (now < next_reconnect_ns) {
      if (next_reconnect_ns > deadline_ns) {
        const std::int64_t wait = deadline_ns - now;
        if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
        return fail(make_error(Errc::disconnected, "aravis", "camera %s lost; next reconnect in %lld ms", address.c_str(),
                               static_cast<long long>((next_reconnect_ns - deadline_ns) / core::kNsPerMs)));
      }
      std::this_thread::sleep_for(std::chrono::nanoseconds(next_reconnect_ns - now));
    }
    core::Status opened;
    try {
      opened = open_camera();
      if (opened && settings.payload_bytes > slot_bytes) {
        opened = fail(make_error(Errc::invalid_config, "aravis", "payload grew to %u bytes on reconnect",
                                 settings.payload_bytes));
      }
      if (opened && running) opened = open_stream();
    } catch (...) {  // std::string, GLib: out of memory
      opened = fail(make_error(Errc::io_error, "aravis", "reconnect: out of memory"));
    }
    if (!opened) {
      close_stream();
      close_camera();
      backoff_ms = std::min(backoff_ms * 2, config.reconnect_backoff_max_ms);
      next_reconnect_ns = core::monotonic_now_ns() + std::int64_t{backoff_ms} * core::kNsPerMs;
      core::Error e = opened.error();
      if (e.code == Errc::disconnected || e.code == Errc::timeout) e.code = Errc::disconnected;
      return fail(e);
    }
    ++stats.reconnects;
    return {};
  }

  core::Result<Frame> acquire(std::int64_t timeout_ns) noexcept {
    const std::int64_t deadline = core::monotonic_now_ns() + (timeout_ns > 0 ? timeout_ns : 0);
    if (!connected) EDGEPOSE_TRY(reconnect(deadline));
    if (config.frame_count != 0 && run_delivered >= config.frame_count) {
      return fail(make_error(Errc::end_of_stream, "aravis", "frame_count %llu reached",
                             static_cast<unsigned long long>(config.frame_count)));
    }
    if (lent_count == slots) {
      ++stats.busy;
      return fail(make_error(Errc::busy, "aravis", "all %zu buffers are lent: release one", slots));
    }
    const std::int64_t left = deadline - core::monotonic_now_ns();
    ArvBuffer* buffer = arv_stream_timeout_pop_buffer(stream, left > 0 ? static_cast<guint64>(left / 1000) : 0);
    if (buffer == nullptr) {
      if (!camera_answers()) {
        lose_camera();
        return fail(make_error(Errc::disconnected, "aravis", "camera %s stopped answering", address.c_str()));
      }
      ++stats.timeouts;
      return fail(make_error(Errc::timeout, "aravis", "no frame within %lld ms",
                             static_cast<long long>(timeout_ns / core::kNsPerMs)));
    }
    g_object_unref(buffer);  // the stream's reference came back with it; ours remains
    const auto index = static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(arv_buffer_get_user_data(buffer)));
    const ArvBufferStatus status = arv_buffer_get_status(buffer);
    if (status != ARV_BUFFER_STATUS_SUCCESS) {
      // Its frame id is not trusted: when a frame's leader packet is lost Aravis leaves a
      // reused buffer's old id in place (seen: 65427 between 65434 and 65436 with 8 buffers).
      ++incomplete_since_complete;
      ++astats.incomplete_buffers;
      ++stats.corrupt;
      queue(index);
      return fail(make_error(Errc::corrupt_data, "aravis", "incomplete frame %llu: %s",
                             static_cast<unsigned long long>(arv_buffer_get_frame_id(buffer)), status_name(status)));
    }
    // Ids skipped since the last complete frame, less the incomplete ones we did see: lost.
    const std::uint64_t gap = block_ids.observe(arv_buffer_get_frame_id(buffer));
    const std::uint64_t lost = gap > incomplete_since_complete ? gap - incomplete_since_complete : 0;
    incomplete_since_complete = 0;
    astats.block_id_gaps += lost;
    stats.dropped += lost;
    const auto width = static_cast<std::uint32_t>(arv_buffer_get_image_width(buffer));
    const auto height = static_cast<std::uint32_t>(arv_buffer_get_image_height(buffer));
    gint x_padding = 0, y_padding = 0;
    arv_buffer_get_image_padding(buffer, &x_padding, &y_padding);
    size_t size = 0;
    const void* data = arv_buffer_get_image_data(buffer, &size);
    const std::size_t bpp = core::bytes_per_pixel(config.pixel_format);
    const std::size_t stride = std::size_t{width} * bpp + static_cast<std::size_t>(x_padding);
    if (arv_buffer_get_image_pixel_format(buffer) != arv_format(config.pixel_format) || data == nullptr ||
        size < stride * height) {
      ++astats.incomplete_buffers;
      ++stats.corrupt;
      queue(index);
      return fail(make_error(Errc::corrupt_data, "aravis", "frame of %ux%u, format 0x%x, %zu bytes does not match the settings",
                             width, height, unsigned{arv_buffer_get_image_pixel_format(buffer)}, size));
    }
    lent[index] = true;
    ++lent_count;
    ++stats.delivered;
    ++run_delivered;

    Frame frame;
    frame.buffer_id = static_cast<std::uint32_t>(index);
    frame.image = {static_cast<const std::byte*>(data), width, height, static_cast<std::uint32_t>(stride),
                   config.pixel_format, {}};
    frame.image.meta.sequence = sequence++;
    core::Stamp& stamp = frame.image.meta.stamp;
    stamp.t_host_ns = arrival_on_monotonic(arv_buffer_get_system_timestamp(buffer));
    const std::uint64_t device_ns = arv_buffer_get_timestamp(buffer);
    if (device_ns != 0) {
      stamp.t_sample_ns = static_cast<std::int64_t>(device_ns);  // the camera's clock, converted to ns by Aravis
      stamp.base = core::TimeBase::sensor;
    } else {
      stamp.t_sample_ns = stamp.t_host_ns;
      stamp.base = core::TimeBase::host_monotonic;
    }
    return frame;
  }
};

AravisFrameSource::AravisFrameSource(Config config) : impl_(std::make_unique<Impl>()) {
  impl_->config = std::move(config);
}

AravisFrameSource::~AravisFrameSource() = default;

SourceStats AravisFrameSource::stats() const noexcept { return impl_->stats; }

AravisStats AravisFrameSource::aravis_stats() const noexcept {
  AravisStats s = impl_->astats;
  s.block_id_resyncs = impl_->block_ids.resyncs();
  s.underruns = impl_->underruns_before;
  s.stream_frames = impl_->stream_frames_before;
  if (impl_->stream != nullptr) {
    guint64 completed = 0, failures = 0, underruns = 0;
    arv_stream_get_statistics(impl_->stream, &completed, &failures, &underruns);
    s.underruns += underruns;
    s.stream_frames += completed + failures;
  }
  return s;
}

const AravisSettings& AravisFrameSource::settings() const noexcept { return impl_->settings; }

core::Status AravisFrameSource::on_configure() {
  Impl& m = *impl_;
  const Config& c = m.config;
  if (c.address.empty() == c.serial.empty()) {
    return fail(make_error(Errc::invalid_config, "aravis", "give exactly one of address and serial"));
  }
  if (c.buffers < 2 || c.buffers > kMaxBuffers) {
    return fail(make_error(Errc::invalid_config, "aravis", "buffers %zu outside [2, %zu]", c.buffers, kMaxBuffers));
  }
  if (c.control_timeout_ms <= 0 || c.reconnect_backoff_min_ms <= 0 ||
      c.reconnect_backoff_max_ms < c.reconnect_backoff_min_ms) {
    return fail(make_error(Errc::invalid_config, "aravis", "control_timeout_ms and reconnect backoffs must be > 0, min <= max"));
  }
  if (c.trigger == TriggerMode::hardware && c.trigger_line.empty()) {
    return fail(make_error(Errc::invalid_config, "aravis", "hardware trigger needs trigger_line (e.g. Line1)"));
  }
  if (c.trigger != TriggerMode::free_run && c.frame_rate_hz > 0) {
    return fail(make_error(Errc::invalid_config, "aravis", "frame_rate_hz applies to free-run only"));
  }
  EDGEPOSE_TRY(m.resolve_address());
  if (auto opened = m.open_camera(); !opened) {
    m.close_camera();
    core::Error e = opened.error();
    if (e.code == Errc::disconnected) e.code = Errc::not_found;  // never seen: nothing to reconnect to
    return fail(e);
  }
  return m.allocate_pool();
}

core::Status AravisFrameSource::on_start() {
  Impl& m = *impl_;
  m.running = true;
  m.run_delivered = 0;
  if (!m.connected) return {};  // lost while stopped: the first acquire() reconnects
  if (auto s = m.open_stream(); !s) {
    m.close_stream();
    m.running = false;
    return s;
  }
  return {};
}

void AravisFrameSource::on_stop() noexcept {
  Impl& m = *impl_;
  m.running = false;
  if (m.stream == nullptr) return;
  if (m.camera_answers()) {
    GError* error = nullptr;
    arv_camera_stop_acquisition(m.camera, &error);
    if (error != nullptr) g_error_free(error);
    m.close_stream();
  } else {
    m.lose_camera();
  }
}

core::Result<Frame> AravisFrameSource::on_acquire(std::int64_t timeout_ns) noexcept { return impl_->acquire(timeout_ns); }

core::Status AravisFrameSource::on_release(const Frame& frame) noexcept {
  Impl& m = *impl_;
  const std::uint32_t i = frame.buffer_id;
  if (i >= m.slots || !m.lent[i]) {
    return fail(make_error(Errc::invalid_argument, "aravis", "buffer %u is not lent", i));
  }
  m.lent[i] = false;
  --m.lent_count;
  if (m.stream != nullptr) m.queue(i);  // else the next open_stream() queues it
  return {};
}

core::Status AravisFrameSource::software_trigger() noexcept {
  Impl& m = *impl_;
  EDGEPOSE_TRY(require_running("AravisFrameSource::software_trigger"));
  if (m.config.trigger != TriggerMode::software) {
    return fail(make_error(Errc::invalid_state, "aravis", "software_trigger needs trigger mode software"));
  }
  if (!m.connected) return fail(make_error(Errc::disconnected, "aravis", "camera %s lost", m.address.c_str()));
  GError* error = nullptr;
  arv_camera_software_trigger(m.camera, &error);
  if (error != nullptr) return fail(take_error(error, "TriggerSoftware"));
  ++m.astats.triggers;
  return {};
}

}  // namespace edgepose::hal::aravis
