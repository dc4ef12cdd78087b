// Reading the data-parallel job from the environment.
#include "cec/dist/dist_env.h"

#include <cstdlib>

#include "cec/core/error.h"

namespace cec::dist {

namespace {
const char* kWhere = "environment";

long long parse_int(const char* name, const char* text, long long lo, long long hi) {
  char* end = nullptr;
  const long long v = std::strtoll(text, &end, 10);
  if (*text == '\0' || *end != '\0' || v < lo || v > hi)
    fail_input(kWhere, name, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
               "'" + std::string(text) + "'");
  return v;
}
}  // namespace

std::optional<DistEnv> env_from(const std::function<const char*(const char*)>& getenv) {
  const char* world = getenv("WORLD_SIZE");
  if (!world) return std::nullopt;
  DistEnv e;
  e.world_size = static_cast<int>(parse_int("WORLD_SIZE", world, 1, 1 << 16));
  const char* rank = getenv("RANK");
  if (!rank) fail_input(kWhere, "RANK", "the rank of this process (WORLD_SIZE is set)", "nothing");
  e.rank = static_cast<int>(parse_int("RANK", rank, 0, e.world_size - 1));
  const char* local = getenv("LOCAL_RANK");
  e.local_rank = local ? static_cast<int>(parse_int("LOCAL_RANK", local, 0, e.world_size - 1)) : e.rank;
  if (const char* addr = getenv("MASTER_ADDR")) {
    if (*addr == '\0') fail_input(kWhere, "MASTER_ADDR", "a host name or address", "an empty string");
    e.master_addr = addr;
  } else if (e.world_size > 1) {
    fail_input(kWhere, "MASTER_ADDR", "the host of rank 0 (WORLD_SIZE > 1)", "nothing");
  }
  if (const char* port = getenv("MASTER_PORT")) {
    e.master_port = static_cast<int>(parse_int("MASTER_PORT", port, 1, 65535));
  } else if (e.world_size > 1) {
    fail_input(kWhere, "MASTER_PORT", "the rendezvous port of rank 0 (WORLD_SIZE > 1)", "nothing");
  }
  if (const char* t = getenv("CEC_DIST_TIMEOUT_S")) e.timeout_s = static_cast<double>(parse_int("CEC_DIST_TIMEOUT_S", t, 1, 86400));
  if (const char* ifname = getenv("GLOO_SOCKET_IFNAME")) e.socket_ifname = ifname;
  return e;
}

std::optional<DistEnv> env_from_process() {
  return env_from([](const char* name) { return std::getenv(name); });
}

}  // namespace cec::dist
