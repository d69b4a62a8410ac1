#pragma once
// The car's OBD-II adapter beside a ViL run (issue 16): the ELM327 reader on
// a thread of its own (obd::ObdPoller), so that the adapter's pace, its
// silences and its disappearance never hold up a simulation step; the
// readings it delivers, kept for the fuel figure and written to a CSV log
// as they arrive; and the `vil.obd` block of summary.json: the measured fuel
// over the stretch of the fuel model (17), beside the model's figure.
//
// Nothing the device does ends the run: a vanished or silent adapter is
// counted by the reader (drops by reason, re-initialisations, reopens) and
// leaves its stretch of the drive without readings, which the fuel figure
// reports as gaps (fuel is never invented).
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gnep/vil/obd/obd_csv.h"
#include "gnep/vil/obd/obd_fuel_command.h"
#include "gnep/vil/obd/obd_poller.h"

namespace gnep::vil {

struct ObdChannelOptions {
  obd::DeviceSpec device;
  std::string log_file;  // the readings as CSV (obd_csv.h); empty: none
  obd::Elm327ReaderOptions reader;
  obd::ObdFuelRequest fuel;  // thresholds; the stretch is given to summary()
};

// The stretch of (17) on the OBD readings' clock.
struct ObdStretch {
  double start_s = 0.0;
  double stop_s = 0.0;
  std::string ends;  // why it ends there ("the ego reached its end", ...)
};

class ObdChannel {
 public:
  // Opens the log (core::InputError naming the file when it cannot be
  // written) and starts polling; the device need not be there yet.
  explicit ObdChannel(ObdChannelOptions options);
  ~ObdChannel();
  ObdChannel(const ObdChannel&) = delete;
  ObdChannel& operator=(const ObdChannel&) = delete;

  // The readings' clock: CLOCK_MONOTONIC, seconds (the reader's default).
  static double clock_s();

  // Takes the readings that arrived since the last call and logs them. A
  // mutex and a few buffered writes: cheap enough for every step.
  void drain();
  // Stops the reader (within ~50 ms) and drains what is left.
  void stop();

  // Outside the step loop only: they wait. Drain until every polled PID has
  // a reading (after `after_s` on the readings' clock, when given), or
  // max_wait_s passed; whether it got there. Before the run, so that its
  // stretch starts with readings; after it, so that every input reaches
  // the stretch's stop (else the meter reports the tail as Incomplete).
  bool wait_for_every_pid(double max_wait_s, std::optional<double> after_s = std::nullopt);

  // The fuel over `stretch` from every reading so far, by the same code as
  // `gnep-cosim obd-fuel` (obd::fuel_from_readings).
  obd::ObdFuelSummary fuel(const ObdStretch& stretch) const;
  // The `vil.obd` block: the fuel figure and its coverage, the model's
  // figure beside it, readings, drops and events by reason, the PIDs polled.
  nlohmann::json summary(const ObdStretch& stretch, std::optional<double> model_fuel_g) const;

  const std::vector<obd::ObdReading>& readings() const { return readings_; }

 private:
  ObdChannelOptions options_;
  std::ofstream log_stream_;
  std::unique_ptr<obd::ObdCsvWriter> log_;
  obd::ObdPoller poller_;
  std::vector<obd::ObdReading> readings_;
};

}  // namespace gnep::vil
