#pragma once
// Contiguous ranges of hosts, one per thread, each its share of the work. Hosts near in
// index are near in space (spatial_order.hpp), so a range of equal host count can hold most
// of the bed while another holds falling grains: its thread finishes late and the other
// waits. The work of a host is what the loop body visits, counted at the list build. Each
// thread's share then follows how fast it got through its last one, so a thread on a
// slower or busier core takes less. No result depends on the split: each host's sums are
// its own, whichever thread computes them.
#include <array>
#include <cstdint>
#include <vector>

namespace sipdem {

struct HostRange {
  long begin = 0, end = 0;
};

// Each thread's time in its range of one parallel pass over the hosts.
struct PassTimes {
  PassTimes();               // a slot for each thread the next parallel region may have
  double start() const;      // in a thread of the region: the time now
  void stop(double started); // in a thread of the region: its time since `started`
  std::vector<double> seconds;
  int threads = 1;
};

// The passes whose splits adapt each to its own times: the contact stage (and the passes
// that follow its split) and the gather, whose work per host differs.
enum class HostPass { contact = 0, gather = 1 };

struct HostWork {
  std::vector<int64_t> prefix;  // size n + 1: the work of the hosts < i
  // per pass: each thread's fraction of the work, summing to 1 (empty: equal)
  std::array<std::vector<double>, 2> share;

  // Moves the pass's shares a step towards those that would have made its times equal:
  // in proportion to each thread's rate, its work over its time.
  void adapt(HostPass pass, const PassTimes& times, long n);
};

// Part `part` of `parts` of the n hosts: it starts at the first host whose prefix reaches
// the shares of the parts before it (part / parts of the total with equal shares). The
// parts cover [0, n) once, in order; without work (an empty or zero prefix, or one of
// another host count) the shares are of the host count.
HostRange work_range(const HostWork& work, long n, int part, int parts, HostPass pass = HostPass::contact);

// This thread's part of the n hosts, inside an OpenMP parallel region (all of them outside).
HostRange thread_work_range(const HostWork& work, long n, HostPass pass = HostPass::contact);

}  // namespace sipdem
