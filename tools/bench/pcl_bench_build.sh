# SPDX-License-Identifier: Apache-2.0
# Sourced by the PCL benchmark scripts: installs libpcl-dev if missing (about 3 minutes, 273
# packages) and builds the benchmark target $1 in build/bench (from the repository root).
pcl_bench_build() {
  if ! dpkg-query -W -f='${Status}' libpcl-dev 2>/dev/null | grep -q "install ok installed"; then
    local sudo=""
    [[ $(id -u) -ne 0 ]] && sudo=sudo
    DEBIAN_FRONTEND=noninteractive $sudo apt-get -o DPkg::Lock::Timeout=1200 install -y -qq --no-install-recommends libpcl-dev
  fi
  cmake --preset host-sim -B build/bench -DEDGEPOSE_BUILD_BENCHMARKS=ON -DEDGEPOSE_WARNINGS_AS_ERRORS=OFF
  cmake --build build/bench --target "$1" -j2
}
