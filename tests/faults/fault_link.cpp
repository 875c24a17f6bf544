// termes_fault_link: a lossy, jittery wire between two network namespaces,
// in user space, for the fault-injection tests. It does what
// `tc qdisc add dev D root netem loss L% delay D J` does on a veth pair
// (this project's kernels may lack sch_netem), with a seeded random
// generator, so a run's losses reproduce.
//
//   termes_fault_link DEV_A DEV_B --loss PCT --delay MS --jitter MS --seed N
//
// Makes two TUN devices (layer 3, no packet info) in the current network
// namespace, prints "ready" and flushes; the caller moves each into its
// namespace and gives it an address. Every packet read from one device is
// dropped with probability PCT/100, else written to the other after
// DELAY +- JITTER ms (uniform; packets may overtake each other, as with
// netem). SIGUSR1 cuts the wire (every packet dropped, a partition),
// SIGUSR2 heals it. SIGTERM or SIGINT ends it, printing one line:
//   link: forwarded=N dropped=M cut_dropped=K
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <queue>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <fcntl.h>
#include <linux/if.h>
#include <linux/if_tun.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <unistd.h>

namespace {

using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
std::atomic<bool> g_cut{false};

void on_signal(int sig) {
  if (sig == SIGUSR1)
    g_cut = true;
  else if (sig == SIGUSR2)
    g_cut = false;
  else
    g_stop = true;
}

int open_tun(const std::string& name) {
  const int fd = ::open("/dev/net/tun", O_RDWR | O_CLOEXEC);
  if (fd < 0) return -1;
  ifreq ifr{};
  ifr.ifr_flags = IFF_TUN | IFF_NO_PI;
  std::strncpy(ifr.ifr_name, name.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd, TUNSETIFF, &ifr) < 0) {
    ::close(fd);
    return -1;
  }
  ::fcntl(fd, F_SETFL, O_NONBLOCK);
  return fd;
}

struct Packet {
  Clock::time_point due;
  uint64_t order;
  int to;  // index of the device to write to
  std::vector<char> bytes;
  bool operator>(const Packet& o) const { return std::tie(due, order) > std::tie(o.due, o.order); }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: termes_fault_link DEV_A DEV_B --loss PCT --delay MS --jitter MS "
                 "--seed N\n");
    return 2;
  }
  double loss = 0, delay_ms = 0, jitter_ms = 0;
  unsigned long long seed = 1;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const char* v = argv[i + 1];
    if (k == "--loss")
      loss = std::atof(v) / 100.0;
    else if (k == "--delay")
      delay_ms = std::atof(v);
    else if (k == "--jitter")
      jitter_ms = std::atof(v);
    else if (k == "--seed")
      seed = std::strtoull(v, nullptr, 10);
    else {
      std::fprintf(stderr, "termes_fault_link: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  const int fds[2] = {open_tun(argv[1]), open_tun(argv[2])};
  if (fds[0] < 0 || fds[1] < 0) {
    std::fprintf(stderr, "termes_fault_link: cannot make TUN devices %s, %s: %s\n", argv[1],
                 argv[2], std::strerror(errno));
    return 3;
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  for (int s : {SIGTERM, SIGINT, SIGUSR1, SIGUSR2}) ::sigaction(s, &sa, nullptr);
  std::printf("ready\n");
  std::fflush(stdout);

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::priority_queue<Packet, std::vector<Packet>, std::greater<>> queue;
  uint64_t order = 0, forwarded = 0, dropped = 0, cut_dropped = 0;
  std::vector<char> buf(65536);
  while (!g_stop) {
    int timeout = 100;
    if (!queue.empty()) {
      const auto wait =
          std::chrono::ceil<std::chrono::milliseconds>(queue.top().due - Clock::now());
      timeout = static_cast<int>(std::clamp<int64_t>(wait.count(), 0, 100));
    }
    pollfd p[2] = {{fds[0], POLLIN, 0}, {fds[1], POLLIN, 0}};
    ::poll(p, 2, timeout);
    for (int from = 0; from < 2; ++from) {
      if (!(p[from].revents & POLLIN)) continue;
      for (;;) {
        const ssize_t n = ::read(fds[from], buf.data(), buf.size());
        if (n <= 0) break;
        if (g_cut) {
          ++cut_dropped;
          continue;
        }
        const double r = unit(rng), j = unit(rng);
        if (r < loss) {
          ++dropped;
          continue;
        }
        const double ms = std::max(0.0, delay_ms + jitter_ms * (2 * j - 1));
        queue.push({Clock::now() + std::chrono::microseconds(static_cast<int64_t>(ms * 1000)),
                    order++, 1 - from, std::vector<char>(buf.begin(), buf.begin() + n)});
      }
    }
    const auto now = Clock::now();
    while (!queue.empty() && queue.top().due <= now) {
      const Packet& pk = queue.top();
      if (g_cut)
        ++cut_dropped;  // in flight when the wire was cut
      else if (::write(fds[pk.to], pk.bytes.data(), pk.bytes.size()) > 0)
        ++forwarded;
      queue.pop();
    }
  }
  std::printf("link: forwarded=%llu dropped=%llu cut_dropped=%llu\n",
              static_cast<unsigned long long>(forwarded), static_cast<unsigned long long>(dropped),
              static_cast<unsigned long long>(cut_dropped));
  return 0;
}
