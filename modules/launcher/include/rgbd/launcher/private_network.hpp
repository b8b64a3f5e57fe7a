#pragma once
// A network namespace of the process's own whose loopback carries multicast: udpm traffic of
// the pipeline it starts cannot reach any real interface (rgbd-launch, rgbd-bench).
#include <string>

namespace rgbd::launcher {

/// Enters it (needs root and iproute2). Returns "" on success, else why not, in one line.
std::string enterPrivateNetwork();

}  // namespace rgbd::launcher
