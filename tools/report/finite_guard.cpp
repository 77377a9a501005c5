#include "tools/report/finite_guard.h"

#include <atomic>
#include <cmath>
#include <iostream>
#include <locale>

namespace smacfit {

namespace {

std::atomic<long> g_non_finite{0};
thread_local long t_non_finite = 0;

// The classic formatting, counting what is not finite (float is formatted as double).
class CountingNumPut : public std::num_put<char> {
 protected:
  iter_type do_put(iter_type out, std::ios_base& stream, char fill, double value) const override {
    if (!std::isfinite(value)) count_non_finite();
    return std::num_put<char>::do_put(out, stream, fill, value);
  }
  iter_type do_put(iter_type out, std::ios_base& stream, char fill,
                   long double value) const override {
    if (!std::isfinite(value)) count_non_finite();
    return std::num_put<char>::do_put(out, stream, fill, value);
  }
};

}  // namespace

void install_finite_guard() {
  const std::locale counting(std::locale::classic(), new CountingNumPut);
  std::locale::global(counting);
  std::cout.imbue(counting);
  std::cerr.imbue(counting);
}

long non_finite_numbers() { return g_non_finite.load(); }

long non_finite_numbers_on_this_thread() { return t_non_finite; }

void count_non_finite() {
  ++g_non_finite;
  ++t_non_finite;
}

}  // namespace smacfit
