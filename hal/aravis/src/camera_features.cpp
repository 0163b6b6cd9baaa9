// SPDX-License-Identifier: Apache-2.0
#include "camera_features.hpp"

#include <cmath>

#include "aravis_error.hpp"

namespace edgepose::hal::aravis {

using core::Errc;
using core::fail;
using core::make_error;

const char* first_available(ArvDevice* device, std::initializer_list<const char*> names) noexcept {
  for (const char* name : names) {
    GError* error = nullptr;
    const gboolean available = arv_device_is_feature_available(device, name, &error);
    if (error != nullptr) g_error_free(error);
    if (available) return name;
  }
  return nullptr;
}

core::Status set_number(ArvDevice* device, const char* feature, double value) noexcept {
  ArvGcNode* node = arv_device_get_feature(device, feature);
  GError* error = nullptr;
  if (node != nullptr && ARV_IS_GC_FLOAT(node)) {
    arv_device_set_float_feature_value(device, feature, value, &error);
  } else if (node != nullptr && ARV_IS_GC_INTEGER(node)) {
    arv_device_set_integer_feature_value(device, feature, static_cast<gint64>(std::llround(value)), &error);
  } else {
    return fail(make_error(Errc::unsupported, "aravis", "feature %s is not a number on this camera", feature));
  }
  if (error != nullptr) return fail(take_error(error, feature));
  return {};
}

core::Result<double> get_number(ArvDevice* device, const char* feature) noexcept {
  ArvGcNode* node = arv_device_get_feature(device, feature);
  GError* error = nullptr;
  double value = 0;
  if (node != nullptr && ARV_IS_GC_FLOAT(node)) {
    value = arv_device_get_float_feature_value(device, feature, &error);
  } else if (node != nullptr && ARV_IS_GC_INTEGER(node)) {
    value = static_cast<double>(arv_device_get_integer_feature_value(device, feature, &error));
  } else {
    return fail(make_error(Errc::unsupported, "aravis", "feature %s is not a number on this camera", feature));
  }
  if (error != nullptr) return fail(take_error(error, feature));
  return value;
}

core::Status set_enum(ArvDevice* device, const char* feature, const char* entry) noexcept {
  if (arv_device_get_feature(device, feature) == nullptr) {
    return fail(make_error(Errc::unsupported, "aravis", "camera has no %s feature", feature));
  }
  GError* error = nullptr;
  const gboolean known = arv_device_is_enumeration_entry_available(device, feature, entry, &error);
  if (error != nullptr) return fail(take_error(error, feature));
  if (!known) return fail(make_error(Errc::invalid_config, "aravis", "camera's %s has no entry '%s'", feature, entry));
  arv_device_set_string_feature_value(device, feature, entry, &error);
  if (error != nullptr) return fail(take_error(error, feature));
  return {};
}

}  // namespace edgepose::hal::aravis
