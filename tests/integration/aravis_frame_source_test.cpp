// SPDX-License-Identifier: Apache-2.0
// AravisFrameSource against Aravis's real GigE Vision simulator (arv-fake-gv-camera-0.8) on
// loopback inside this binary's private network namespace (aravis_netns_main.cpp). Settings are
// checked by reading the camera's registers over GVCP with a second client, at the addresses
// the fake device documents (tests/data/aravis/basler_ace_names.xml lists them), not through
// the source under test.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "aravis_sim.hpp"
#include "edgepose/hal/aravis/aravis_frame_source.hpp"
#include "edgepose/hal/aravis/gvcp_client.hpp"
#include "test_files.hpp"

namespace edgepose::test::aravis {
namespace {

using core::Errc;
using hal::aravis::AravisFrameSource;
using hal::aravis::TriggerMode;

constexpr std::int64_t kSecond = core::kNsPerS;

// The fake device's registers (Aravis arvfakecamera.h register map).
constexpr std::uint32_t kRegWidth = 0x100, kRegHeight = 0x104, kRegGain = 0x110, kRegSensorWidth = 0x11c,
                        kRegExposureUs = 0x120, kRegOffsetX = 0x130, kRegOffsetY = 0x134, kRegFramePeriodUs = 0x138,
                        kRegSpare = 0x1f0;

std::string basler_xml() { return EDGEPOSE_TEST_DATA_DIR "/aravis/basler_ace_names.xml"; }

// The same description with the SFNC names: a rename of the three Basler features.
std::string sfnc_xml() {
  std::string text = read_bytes(basler_xml());
  auto rename = [&text](const std::string& from, const std::string& to) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
      text.replace(at, from.size(), to);
    }
  };
  rename("\"ExposureTimeAbs\"", "\"ExposureTime\"");
  rename(">ExposureTimeAbs<", ">ExposureTime<");
  rename("\"GainRaw\"", "\"Gain\"");
  rename(">GainRaw<", ">Gain<");
  rename("\"AcquisitionFrameRateAbs\"", "\"AcquisitionFrameRate\"");
  rename(">AcquisitionFrameRateAbs<", ">AcquisitionFrameRate<");
  return write_scratch_file("sfnc_names.xml", text);
}

AravisFrameSource::Config small(double fps) {
  AravisFrameSource::Config c;
  c.address = kCameraAddress;
  c.roi = {0, 0, 64, 48};
  c.frame_rate_hz = fps;
  c.buffers = 4;
  return c;
}

class AravisFrameSourceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!skip_reason().empty()) GTEST_SKIP() << skip_reason();
  }
  void start_camera(FakeCameraOptions options = {}) {
    camera_ = std::make_unique<FakeCamera>(std::move(options));
    ASSERT_TRUE(camera_->start()) << "arv-fake-gv-camera-0.8 did not answer GVCP";
  }
  std::unique_ptr<FakeCamera> camera_;
};

TEST_F(AravisFrameSourceTest, GvcpClientReadsTheSimulatorsSensorWidth) {
  start_camera();
  // PLATFORM.md: the simulator's sensor is 2048 x 2048.
  EXPECT_EQ(read_camera_register(kRegSensorWidth), 2048);
  hal::aravis::GvcpClient client;
  ASSERT_TRUE(client.open(kCameraAddress));
  EXPECT_STREQ(client.local_address(), "127.0.0.1");
  camera_->kill_hard();
  auto gone = client.read_register(kRegSensorWidth, 200);
  ASSERT_FALSE(gone);
  EXPECT_TRUE(gone.error().code == Errc::disconnected || gone.error().code == Errc::timeout);
}

TEST_F(AravisFrameSourceTest, FramesArriveAtTheSetRateAndSize) {
  start_camera();
  AravisFrameSource::Config c;
  c.address = kCameraAddress;
  c.roi = {0, 0, 640, 480};
  c.frame_rate_hz = 50;
  AravisFrameSource source(c);
  ASSERT_TRUE(source.configure());
  EXPECT_EQ(source.settings().width, 640U);
  EXPECT_EQ(source.settings().payload_bytes, 640U * 480U);
  ASSERT_TRUE(source.start());
  constexpr int kFrames = 26;
  std::int64_t first_sample = 0, last_sample = 0, first_host = 0, last_host = 0;
  int incomplete = 0;  // after the first frame: camera frames between first and last
  std::uint64_t dropped_at_first = 0;
  for (int i = 0; i < kFrames; ++i) {
    int skipped = 0;
    auto f = next_complete(source, kSecond, &skipped);
    ASSERT_TRUE(f) << f.error().message();
    if (i > 0) incomplete += skipped;
    if (i == 0) dropped_at_first = source.stats().dropped;
    EXPECT_EQ(f->image.width, 640U);
    EXPECT_EQ(f->image.height, 480U);
    EXPECT_EQ(f->image.stride_bytes, 640U);
    EXPECT_EQ(f->image.format, core::PixelFormat::mono8);
    const core::Stamp& s = f->image.meta.stamp;
    EXPECT_EQ(s.base, core::TimeBase::sensor);
    EXPECT_LE(s.t_host_ns, core::monotonic_now_ns());
    if (i > 0) {
      EXPECT_GT(s.t_host_ns, last_host);
      EXPECT_GT(s.t_sample_ns, last_sample);
    }
    if (i == 0) {
      first_sample = s.t_sample_ns;
      first_host = s.t_host_ns;
    }
    last_sample = s.t_sample_ns;
    last_host = s.t_host_ns;
    ASSERT_TRUE(source.release(*f));
  }
  // 50 fps: 20 ms apart on the camera's clock and, within scheduling noise, on ours. Frames the
  // camera sent in between that we did not deliver (incomplete, block-id gaps) still count.
  const hal::SourceStats st = source.stats();
  const double intervals = kFrames - 1 + incomplete + static_cast<double>(st.dropped - dropped_at_first);
  const double camera_period_ms = static_cast<double>(last_sample - first_sample) / intervals / 1e6;
  const double host_period_ms = static_cast<double>(last_host - first_host) / intervals / 1e6;
  EXPECT_NEAR(camera_period_ms, 20.0, 2.0);  // 50 fps +- 10 %
  EXPECT_NEAR(host_period_ms, 20.0, 4.0);
  EXPECT_LE(st.corrupt, 3U) << "the odd frame lost to CPU load, not a pattern";
  std::printf("[ measured ] 640x480 Mono8 @ 50 fps: %.2f ms apart (camera clock), %.2f ms (host), %llu dropped, %llu incomplete\n",
              camera_period_ms, host_period_ms, static_cast<unsigned long long>(st.dropped),
              static_cast<unsigned long long>(st.corrupt));
  EXPECT_EQ(st.delivered, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(st.dropped, 0U);
  EXPECT_TRUE(source.stop());
}

TEST_F(AravisFrameSourceTest, EveryPixelFormatTheSimulatorHasArrivesAsSet) {
  start_camera();
  struct Case {
    core::PixelFormat format;
    std::uint32_t bytes_per_pixel;
  };
  // GigE Vision pixel formats: Mono16 2 bytes, RGB8 3, Bayer 1 (PFNC bits-per-pixel field).
  for (const Case& k : {Case{core::PixelFormat::mono16, 2}, Case{core::PixelFormat::rgb8, 3},
                        Case{core::PixelFormat::bayer_rg8, 1}, Case{core::PixelFormat::bayer_gb8, 1}}) {
    AravisFrameSource::Config c = small(100);
    c.pixel_format = k.format;
    AravisFrameSource source(c);
    ASSERT_TRUE(source.configure() && source.start());
    EXPECT_EQ(source.settings().payload_bytes, 64U * 48U * k.bytes_per_pixel);
    auto f = next_complete(source, kSecond);
    ASSERT_TRUE(f) << f.error().message();
    EXPECT_EQ(f->image.format, k.format);
    EXPECT_EQ(f->image.stride_bytes, 64U * k.bytes_per_pixel);
  }
  AravisFrameSource::Config c = small(0);
  c.pixel_format = core::PixelFormat::bgr8;  // not in the simulator's PixelFormat list
  auto r = AravisFrameSource(c).configure();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_config) << r.error().message();
}

TEST_F(AravisFrameSourceTest, BaslerFeatureNamesAreUsedAndTakeEffect) {
  start_camera({basler_xml(), 0, ""});
  AravisFrameSource::Config c;
  c.address = kCameraAddress;
  c.exposure_us = 1234;
  c.gain = 7;
  c.roi = {16, 8, 320, 240};
  c.frame_rate_hz = 25;
  c.packet_size_bytes = 1400;
  AravisFrameSource source(c);
  ASSERT_TRUE(source.configure()) << source.configure().error().message();
  const auto& s = source.settings();
  EXPECT_STREQ(s.exposure_feature, "ExposureTimeAbs");
  EXPECT_STREQ(s.gain_feature, "GainRaw");
  EXPECT_STREQ(s.frame_rate_feature, "AcquisitionFrameRateAbs");
  EXPECT_DOUBLE_EQ(s.exposure_us, 1234.0);
  EXPECT_DOUBLE_EQ(s.gain, 7.0);
  EXPECT_EQ(s.packet_size_bytes, 1400U);
  // What the camera holds, read over GVCP by another client.
  EXPECT_EQ(read_camera_register(kRegExposureUs), 1234);
  EXPECT_EQ(read_camera_register(kRegGain), 7);
  EXPECT_EQ(read_camera_register(kRegOffsetX), 16);
  EXPECT_EQ(read_camera_register(kRegOffsetY), 8);
  EXPECT_EQ(read_camera_register(kRegWidth), 320);
  EXPECT_EQ(read_camera_register(kRegHeight), 240);
  EXPECT_EQ(read_camera_register(kRegFramePeriodUs), 40000) << "25 Hz is a 40 ms period";
  EXPECT_EQ(read_camera_register(kRegSpare), 1) << "AcquisitionFrameRateEnable set before the rate";
  ASSERT_TRUE(source.start());
  auto f = next_complete(source, kSecond);
  ASSERT_TRUE(f) << f.error().message();
  EXPECT_EQ(f->image.width, 320U);
  EXPECT_EQ(f->image.height, 240U);
}

TEST_F(AravisFrameSourceTest, SfncFeatureNamesAreUsedAndTakeEffect) {
  start_camera({sfnc_xml(), 0, ""});
  AravisFrameSource::Config c = small(40);
  c.exposure_us = 2500;
  c.gain = 3;
  AravisFrameSource source(c);
  ASSERT_TRUE(source.configure());
  EXPECT_STREQ(source.settings().exposure_feature, "ExposureTime");
  EXPECT_STREQ(source.settings().gain_feature, "Gain");
  EXPECT_STREQ(source.settings().frame_rate_feature, "AcquisitionFrameRate");
  EXPECT_EQ(read_camera_register(kRegExposureUs), 2500);
  EXPECT_EQ(read_camera_register(kRegGain), 3);
  EXPECT_EQ(read_camera_register(kRegFramePeriodUs), 25000);
}

TEST_F(AravisFrameSourceTest, SettingsTheCameraLacksAreClearErrors) {
  start_camera({basler_xml(), 0, ""});
  AravisFrameSource::Config c = small(0);
  c.trigger = TriggerMode::hardware;
  c.trigger_line = "Line7";
  auto r = AravisFrameSource(c).configure();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_config);
  EXPECT_NE(r.error().message().find("Line7"), std::string_view::npos) << r.error().message();

  c = small(0);
  c.roi = {0, 0, 4096, 48};
  r = AravisFrameSource(c).configure();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::invalid_config);

  c = small(0);
  c.trigger = TriggerMode::hardware;
  c.trigger_line = "Line1";  // Basler's opto-coupled input: present
  EXPECT_TRUE(AravisFrameSource(c).configure());
}

TEST_F(AravisFrameSourceTest, NoCameraAtTheAddressIsNotFoundQuickly) {
  AravisFrameSource::Config c = small(0);
  const auto t0 = core::monotonic_now_ns();
  auto r = AravisFrameSource(c).configure();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::not_found);
  EXPECT_LT(core::monotonic_now_ns() - t0, kSecond / 2);
  c.address = "camera.local";
  EXPECT_EQ(AravisFrameSource(c).configure().error().code, Errc::invalid_config);
  c.address.clear();
  EXPECT_EQ(AravisFrameSource(c).configure().error().code, Errc::invalid_config) << "neither address nor serial";
}

TEST_F(AravisFrameSourceTest, OpensBySerialThroughDiscovery) {
  start_camera({"", 0, "EP42"});
  AravisFrameSource::Config c = small(0);
  c.address.clear();
  c.serial = "EP42";
  AravisFrameSource source(c);
  ASSERT_TRUE(source.configure()) << source.configure().error().message();
  EXPECT_EQ(source.settings().serial, "EP42");
  EXPECT_EQ(source.settings().address, kCameraAddress);
  c.serial = "NOPE";
  auto r = AravisFrameSource(c).configure();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::not_found);
  EXPECT_NE(r.error().message().find("NOPE"), std::string_view::npos);
}

TEST_F(AravisFrameSourceTest, SoftwareTriggerGivesExactlyOneFramePerTrigger) {
  start_camera();
  AravisFrameSource::Config c = small(0);
  c.trigger = TriggerMode::software;
  AravisFrameSource source(c);
  ASSERT_TRUE(source.configure());
  EXPECT_EQ(source.software_trigger().error().code, Errc::invalid_state) << "not running yet";
  ASSERT_TRUE(source.start());
  auto none = source.acquire(300 * core::kNsPerMs);
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().code, Errc::timeout) << "no trigger, no frame";
  std::uint64_t incomplete = 0;
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(source.software_trigger());
    auto f = source.acquire(kSecond);
    if (!f && f.error().code == Errc::corrupt_data) {  // lost to load: still one frame for the trigger
      ++incomplete;
      continue;
    }
    ASSERT_TRUE(f) << "trigger " << i << ": " << f.error().message();
    EXPECT_EQ(f->image.width, 64U);
    ASSERT_TRUE(source.release(*f));
    auto extra = source.acquire(150 * core::kNsPerMs);
    ASSERT_FALSE(extra) << "a second frame after trigger " << i;
    EXPECT_EQ(extra.error().code, Errc::timeout);
  }
  EXPECT_EQ(source.stats().delivered + incomplete, 5U) << "one frame, complete or not, per trigger";
  EXPECT_EQ(source.stats().corrupt, incomplete);
  EXPECT_LE(incomplete, 1U);
  EXPECT_EQ(source.stats().timeouts, 6U);
  EXPECT_EQ(source.aravis_stats().triggers, 5U);
  EXPECT_EQ(source.stats().disconnects, 0U) << "a quiet camera that answers GVCP is not lost";
}

TEST_F(AravisFrameSourceTest, FreeRunSourceRefusesSoftwareTrigger) {
  start_camera();
  AravisFrameSource source(small(50));
  ASSERT_TRUE(source.configure() && source.start());
  EXPECT_EQ(source.software_trigger().error().code, Errc::invalid_state);
}

TEST_F(AravisFrameSourceTest, KilledCameraIsDisconnectedAndARestartIsSurvived) {
  start_camera();
  AravisFrameSource::Config c = small(50);
  c.reconnect_backoff_min_ms = 50;
  AravisFrameSource source(c);
  ASSERT_TRUE(source.configure() && source.start());
  auto f = next_complete(source, kSecond);
  ASSERT_TRUE(f) << f.error().message();
  ASSERT_TRUE(source.release(*f));

  camera_->kill_hard();
  // Frames already queued may still come out; then, within one timeout plus the GVCP probe,
  // `disconnected`.
  constexpr std::int64_t kTimeout = 300 * core::kNsPerMs;
  core::Errc code = Errc::ok;
  const auto t_kill = core::monotonic_now_ns();
  for (int i = 0; i < 10 && code != Errc::disconnected; ++i) {
    auto r = source.acquire(kTimeout);
    if (r) {
      ASSERT_TRUE(source.release(*r));
      continue;
    }
    code = r.error().code;
    if (code == Errc::corrupt_data) continue;  // the frame cut short by the kill
  }
  EXPECT_EQ(code, Errc::disconnected);
  EXPECT_LT(core::monotonic_now_ns() - t_kill, 2 * (kTimeout + 200 * core::kNsPerMs));
  EXPECT_EQ(source.stats().disconnects, 1U);

  // Still gone: each call answers `disconnected` within its timeout, and is not a new loss.
  const auto t0 = core::monotonic_now_ns();
  auto again = source.acquire(kTimeout);
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().code, Errc::disconnected);
  EXPECT_LT(core::monotonic_now_ns() - t0, kTimeout + 300 * core::kNsPerMs);
  EXPECT_EQ(source.stats().disconnects, 1U);

  start_camera();
  const auto t_restart = core::monotonic_now_ns();
  bool back = false;
  for (int i = 0; i < 20 && !back; ++i) {
    auto r = source.acquire(kTimeout);
    if (r) {
      back = true;
      EXPECT_EQ(r->image.width, 64U);
      EXPECT_EQ(r->image.height, 48U);
      ASSERT_TRUE(source.release(*r));
    }
  }
  ASSERT_TRUE(back) << "no frame after the simulator came back";
  std::printf("[ measured ] first frame %.0f ms after the simulator answered again\n",
              static_cast<double>(core::monotonic_now_ns() - t_restart) / 1e6);
  EXPECT_EQ(source.stats().reconnects, 1U);
  EXPECT_EQ(read_camera_register(kRegWidth), 64) << "settings re-applied to the restarted camera";
  for (int i = 0; i < 5; ++i) {
    auto r = next_complete(source, kSecond);
    ASSERT_TRUE(r) << r.error().message();
    ASSERT_TRUE(source.release(*r));
  }
  EXPECT_TRUE(source.stop());
}

TEST_F(AravisFrameSourceTest, LostPacketsAreCountedAsIncompleteNotACrash) {
  start_camera({"", 30, ""});  // -r 30: 3 % of stream packets never sent, and never resent
  AravisFrameSource::Config c;
  c.address = kCameraAddress;
  c.roi = {0, 0, 256, 192};  // 48 KiB: ~35 packets, so most frames lose one
  c.frame_rate_hz = 50;
  c.buffers = 8;
  AravisFrameSource source(c);
  ASSERT_TRUE(source.configure() && source.start());
  std::uint64_t complete = 0, incomplete = 0;
  const auto begin = core::monotonic_now_ns();
  const auto end = begin + 2 * kSecond;
  while (core::monotonic_now_ns() < end) {
    auto r = source.acquire(kSecond);
    if (r) {
      ++complete;
      EXPECT_EQ(r->image.width, 256U);
      ASSERT_TRUE(source.release(*r));
      continue;
    }
    ASSERT_EQ(r.error().code, Errc::corrupt_data) << r.error().message();
    ++incomplete;
  }
  EXPECT_GT(incomplete, 0U);
  EXPECT_GT(complete, 0U);
  const hal::SourceStats st = source.stats();
  EXPECT_EQ(st.corrupt, incomplete);
  EXPECT_EQ(source.aravis_stats().incomplete_buffers, incomplete);
  EXPECT_EQ(st.delivered, complete);
  EXPECT_EQ(st.disconnects, 0U);
  // Nothing is counted twice: delivered + incomplete + lost cannot exceed what 50 fps sent.
  const double sent = 50.0 * static_cast<double>(core::monotonic_now_ns() - begin) / 1e9 + 3;
  EXPECT_LE(static_cast<double>(st.delivered + st.corrupt + st.dropped), sent);
  std::printf("[ measured ] -r 30, 256x192 @ 50 fps, 2 s: %llu complete, %llu incomplete, %llu block-id gaps\n",
              static_cast<unsigned long long>(complete), static_cast<unsigned long long>(incomplete),
              static_cast<unsigned long long>(st.dropped));
}

TEST_F(AravisFrameSourceTest, BlockIdsWrapWithoutFalseDrops) {
  start_camera();
  // The simulator's first block id is 65400 (seen on this machine): 200 frames cross 65535 -> 1.
  AravisFrameSource source(small(500));
  ASSERT_TRUE(source.configure() && source.start());
  for (int i = 0; i < 200; ++i) {
    auto f = next_complete(source, kSecond);
    ASSERT_TRUE(f) << i << ": " << f.error().message();
    ASSERT_TRUE(source.release(*f));
  }
  // Every drop is a frame Aravis had no buffer for; a false drop at the wrap would exceed them.
  // Not equal: an underrun after the last frame delivered leaves no gap yet (5 against 1 once
  // under qemu on a loaded machine).
  EXPECT_LE(source.stats().dropped, source.aravis_stats().underruns) << "only frames Aravis had no buffer for";
  EXPECT_EQ(source.aravis_stats().block_id_resyncs, 0U) << "the wrap is not a camera restart";
}

TEST_F(AravisFrameSourceTest, HoldingBuffersCostsFramesAndIsCounted) {
  start_camera();
  AravisFrameSource::Config c = small(200);
  c.buffers = 2;
  AravisFrameSource source(c);
  ASSERT_TRUE(source.configure() && source.start());
  auto a = next_complete(source, kSecond);
  auto b = next_complete(source, kSecond);
  ASSERT_TRUE(a && b);
  auto busy = source.acquire(kSecond);
  ASSERT_FALSE(busy);
  EXPECT_EQ(busy.error().code, Errc::busy);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // ~20 frames with nowhere to go
  ASSERT_TRUE(source.release(*a));
  ASSERT_TRUE(source.release(*b));
  for (int i = 0; i < 3; ++i) {
    auto f = next_complete(source, kSecond);
    ASSERT_TRUE(f) << f.error().message();
    ASSERT_TRUE(source.release(*f));
  }
  EXPECT_GT(source.stats().dropped, 5U) << "block-id gaps";
  EXPECT_GT(source.aravis_stats().underruns, 5U);
}

}  // namespace
}  // namespace edgepose::test::aravis
