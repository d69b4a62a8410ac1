#include "gnep/cosim/sweep/stop_signals.h"

#include <gtest/gtest.h>

namespace gnep::cosim {
namespace {

volatile std::sig_atomic_t g_own_handler_calls = 0;
extern "C" void own_handler(int) { ++g_own_handler_calls; }

TEST(StopSignals, SigintAndSigtermAreStopRequestsOnlyWhileInstalled) {
  for (int sig : {SIGINT, SIGTERM}) {
    StopSignals stop;
    EXPECT_FALSE(StopSignals::requested());
    std::raise(sig);  // caught: the test process lives on
    EXPECT_TRUE(StopSignals::requested()) << "signal " << sig;
  }
  // A new installation starts with no request, whatever came before.
  StopSignals again;
  EXPECT_FALSE(StopSignals::requested());
}

TEST(StopSignals, TheHandlersBeforeAreRestored) {
  struct sigaction mine {
  }, old_int{}, old_term{};
  mine.sa_handler = own_handler;
  sigemptyset(&mine.sa_mask);
  sigaction(SIGINT, &mine, &old_int);
  sigaction(SIGTERM, &mine, &old_term);
  {
    StopSignals stop;
    std::raise(SIGTERM);
    EXPECT_EQ(g_own_handler_calls, 0) << "the previous handler ran while StopSignals was installed";
  }
  std::raise(SIGINT);
  std::raise(SIGTERM);
  EXPECT_EQ(g_own_handler_calls, 2);
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
}

}  // namespace
}  // namespace gnep::cosim
