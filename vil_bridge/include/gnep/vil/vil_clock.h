#pragma once
// The two clocks of the bridge, in seconds as doubles.
//  - wall_clock_s(): CLOCK_REALTIME, seconds since the Unix epoch (UTC). The
//    message timestamps are on this clock: sender and receiver compare them,
//    so both hosts keep their clocks synchronised (GNSS time on the car,
//    NTP/chrony on the bridge host).
//  - monotonic_clock_s(): CLOCK_MONOTONIC, for measuring silences and
//    timeouts on one host (the watchdog); it never jumps when the wall clock
//    is set.
namespace gnep::vil {

double wall_clock_s();
double monotonic_clock_s();

}  // namespace gnep::vil
