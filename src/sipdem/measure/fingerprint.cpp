#include "sipdem/measure/fingerprint.hpp"

#include <bit>

namespace sipdem {

namespace {
struct Fnv1a {
  uint64_t h = 0xcbf29ce484222325ULL;
  void add(uint64_t v) {
    for (int b = 0; b < 8; ++b) {
      h ^= (v >> (8 * b)) & 0xffu;
      h *= 0x100000001b3ULL;
    }
  }
  void add(const std::vector<double>& v) {
    for (double x : v) add(std::bit_cast<uint64_t>(x));
  }
};
}  // namespace

uint64_t run_fingerprint(const World& w, const std::vector<double>& exit_times) {
  Fnv1a f;
  f.add(exit_times);
  f.add(std::bit_cast<uint64_t>(w.time));
  for (const auto* v : {&w.hosts.x, &w.hosts.y, &w.hosts.angle, &w.hosts.vx, &w.hosts.vy, &w.hosts.omega})
    f.add(*v);
  for (const auto* v : {&w.subs.x, &w.subs.y, &w.subs.vx, &w.subs.vy}) f.add(*v);
  return f.h;
}

}  // namespace sipdem
