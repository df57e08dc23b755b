#pragma once
// Contiguous ranges of hosts of equal work, one per thread. Hosts near in index are near
// in space (spatial_order.hpp), so a range of equal host count can hold most of the bed
// while another holds falling grains: its thread finishes late and the other waits.
// The work of a host is what the loop body visits, counted at the list build.
#include <cstdint>
#include <vector>

namespace sipdem {

struct HostRange {
  long begin = 0, end = 0;
};

// Part `part` of `parts` of the hosts whose work is given as prefix sums (size n + 1,
// work_prefix[i] the work of hosts < i): it starts at the first host whose prefix reaches
// part / parts of the total. The parts cover [0, n) once, in order; without work (an empty
// or zero prefix) they are of equal host count.
HostRange work_range(const std::vector<int64_t>& work_prefix, long n, int part, int parts);

// This thread's part of the n hosts, inside an OpenMP parallel region (all of them outside).
HostRange thread_work_range(const std::vector<int64_t>& work_prefix, long n);

}  // namespace sipdem
