#include "rgbd/launcher/private_network.hpp"

#include <sched.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace rgbd::launcher {

std::string enterPrivateNetwork() {
  if (geteuid() != 0) return "a private network namespace needs root";
  if (unshare(CLONE_NEWNET) != 0) return std::string("unshare(CLONE_NEWNET) failed: ") + std::strerror(errno);
  if (std::system("ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo") != 0)
    return "could not route multicast to loopback in the private namespace (is iproute2 installed?)";
  return "";
}

}  // namespace rgbd::launcher
