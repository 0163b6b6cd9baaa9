// SPDX-License-Identifier: Apache-2.0
/// GenICam feature access by a list of names: SFNC first, then vendor (Basler) spellings.
#pragma once

#include <arv.h>

#include <initializer_list>

#include "edgepose/core/result.hpp"

namespace edgepose::hal::aravis {

/// SFNC name first, then the Basler ace (GigE, pre-SFNC 2.0) name of the same setting.
inline constexpr std::initializer_list<const char*> kExposureNames = {"ExposureTime", "ExposureTimeAbs"};
inline constexpr std::initializer_list<const char*> kGainNames = {"Gain", "GainRaw"};
inline constexpr std::initializer_list<const char*> kFrameRateNames = {"AcquisitionFrameRate", "AcquisitionFrameRateAbs"};

/// The first of `names` the camera's GenICam description implements and can access, or
/// nullptr.
const char* first_available(ArvDevice* device, std::initializer_list<const char*> names) noexcept;

/// Writes a number to a Float or Integer feature (an Integer gets the value rounded).
/// Errors: unsupported (no such feature or not a number), invalid_config (out of range), io_error.
core::Status set_number(ArvDevice* device, const char* feature, double value) noexcept;

/// Reads a Float or Integer feature. Errors as set_number.
core::Result<double> get_number(ArvDevice* device, const char* feature) noexcept;

/// Sets an enumeration feature by entry name. Errors: invalid_config (the camera has no such
/// entry: the detail names feature and entry), unsupported, io_error.
core::Status set_enum(ArvDevice* device, const char* feature, const char* entry) noexcept;

}  // namespace edgepose::hal::aravis
