// SPDX-License-Identifier: Apache-2.0
/// Named, ready-made roadways: "features", "featureless" and "mixed", all with a VLP-16.
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include "edgepose/tunnel_sim/tunnel_simulator.hpp"

namespace edgepose::tunnel_sim {

/// About 150.6 m of arched roadway (5.0 m wide, 4.5 m crown, 3.5 m segmental roof) at a 1 %
/// grade: straight 30 m, 45 deg left bend (R 25 m), straight 35 m, 40 deg right bend (R 30 m),
/// straight 45 m. Steel sets every 1.5 m (15 cm flange, 12 cm proud), a 0.8 m vent duct high on
/// the left wall, a 0.2 m air pipe low on the right, cross-cuts at stations 15 (left), 70
/// (right) and 128 (left), 5 cm rough rock, faces closing both ends.
SimConfig features_preset();

/// A 60 m straight, smooth, rectangular (5.0 x 4.0 m) roadway with open ends and nothing in it:
/// every return lies on the section, so a scan matcher cannot observe motion along the axis.
SimConfig featureless_preset();

/// Features, then a smooth featureless straight of `featureless_length_m`, then features again.
/// Same arched section throughout; straight 30 m, 45 deg left bend (R 25 m), a straight of
/// featureless_length_m + 10 m whose middle featureless_length_m (starting 5 m in) is the
/// smooth stretch, 40 deg right bend (R 30 m), straight 30 m. The stretch's station range is
/// config.tunnel.smooth_ranges[0].
SimConfig mixed_preset(double featureless_length_m = 40.0);

/// Names accepted by preset().
inline constexpr std::array<std::string_view, 3> kPresetNames{"features", "featureless", "mixed"};

/// The preset of that name, or nothing for an unknown name.
std::optional<SimConfig> preset(std::string_view name);

}  // namespace edgepose::tunnel_sim
