// SPDX-License-Identifier: Apache-2.0
// edgepose version: the build's version, architecture and compiled-in backends.
#include <cstdio>

#include "cli_args.hpp"
#include "commands.hpp"
#include "edgepose/hal/replay/image_file.hpp"
#include "json_line.hpp"

#ifndef EDGEPOSE_VERSION
#error "EDGEPOSE_VERSION must be defined by the build"
#endif

namespace edgepose::tools {

int cmd_version(int argc, char** argv) {
  const CliArgs args(argc, argv, 2, {"--json", "--help"}, {});
  if (args.flag("--help")) {
    std::puts("usage: edgepose version [--json]\n\nPrints the version, the target architecture and the backends built in.");
    return kExitOk;
  }
  if (!args.error().empty()) {
    std::fprintf(stderr, "edgepose version: %s\n", args.error().c_str());
    return kExitUsage;
  }
  const bool codecs = hal::replay::image_codecs_available();
  if (args.flag("--json")) {
    JsonLine j;
    j.add("version", EDGEPOSE_VERSION).add("arch", EDGEPOSE_ARCH).add("backends", EDGEPOSE_BACKENDS).add("image_codecs", codecs);
    std::puts(j.str().c_str());
  } else {
    std::printf("edgepose %s (%s)\nbackends: %s\nimage codecs: %s\n", EDGEPOSE_VERSION, EDGEPOSE_ARCH, EDGEPOSE_BACKENDS,
                codecs ? "PNM, PNG, JPEG (OpenCV)" : "PNM only");
  }
  return kExitOk;
}

}  // namespace edgepose::tools
