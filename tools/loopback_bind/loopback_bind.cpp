// libfsi_loopback_bind.so: preloaded by ./fsi run into every process of a single-host run
// (mpirun, ompi-server and the programs). Open MPI 4.1 binds its out-of-band listeners to the
// wildcard address whatever oob_tcp_if_include says; this turns a bind() to 0.0.0.0 or [::]
// into one to 127.0.0.1 or [::1], so nothing of the run is reachable from another host.
// docs/sockets.md lists what listens and what a multi-host launch opens instead.
#include <dlfcn.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cstring>

namespace {
using BindFn = int (*)(int, const sockaddr*, socklen_t);

BindFn real_bind() {
  static const BindFn fn = reinterpret_cast<BindFn>(dlsym(RTLD_NEXT, "bind"));
  return fn;
}
}  // namespace

extern "C" int bind(int fd, const sockaddr* addr, socklen_t len) {
  if (addr && addr->sa_family == AF_INET && len >= socklen_t(sizeof(sockaddr_in))) {
    sockaddr_in a;
    std::memcpy(&a, addr, sizeof a);
    if (a.sin_addr.s_addr == htonl(INADDR_ANY)) {
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      return real_bind()(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a);
    }
  } else if (addr && addr->sa_family == AF_INET6 && len >= socklen_t(sizeof(sockaddr_in6))) {
    sockaddr_in6 a;
    std::memcpy(&a, addr, sizeof a);
    if (std::memcmp(&a.sin6_addr, &in6addr_any, sizeof a.sin6_addr) == 0) {
      a.sin6_addr = in6addr_loopback;
      return real_bind()(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a);
    }
  }
  return real_bind()(fd, addr, len);
}
