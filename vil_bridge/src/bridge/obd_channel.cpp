#include "gnep/vil/bridge/obd_channel.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <set>
#include <thread>

#include "gnep/core/input_error.h"
#include "gnep/vil/obd/pid.h"

namespace gnep::vil {
namespace {

template <typename Counters, typename Enum, std::size_t N>
nlohmann::json counts_by_name(const Counters& counters) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t i = 0; i < N; ++i) {
    const auto e = static_cast<Enum>(i);
    if (counters.count(e) > 0) out[obd::to_string(e)] = counters.count(e);
  }
  return out;
}

nlohmann::json pids_json(const std::vector<std::uint8_t>& pids) {
  nlohmann::json out = nlohmann::json::array();
  for (std::uint8_t p : pids) out.push_back({{"pid", obd::pid_hex(p)}, {"name", obd::pid_label(p)}});
  return out;
}

}  // namespace

double ObdChannel::clock_s() { return obd::monotonic_now_s(); }

ObdChannel::ObdChannel(ObdChannelOptions options)
    : options_(std::move(options)), poller_(options_.device, options_.reader, clock_s) {
  if (!options_.log_file.empty()) {
    log_stream_.open(options_.log_file, std::ios::out | std::ios::trunc);
    if (!log_stream_) {
      throw core::InputError(options_.log_file + ": field '--obd-log': cannot write it (" + std::strerror(errno) +
                             ")");
    }
    log_ = std::make_unique<obd::ObdCsvWriter>(log_stream_);
  }
  poller_.start();
}

ObdChannel::~ObdChannel() { poller_.stop(); }

void ObdChannel::drain() {
  for (const obd::ObdReading& r : poller_.take_readings()) {
    if (log_) log_->write(r);
    readings_.push_back(r);
  }
}

void ObdChannel::stop() {
  poller_.stop();
  drain();
}

bool ObdChannel::wait_for_every_pid(double max_wait_s, std::optional<double> after_s) {
  const double give_up_s = clock_s() + max_wait_s;
  for (;;) {
    drain();
    const std::vector<std::uint8_t> polled = poller_.stats().polled;
    std::set<std::uint8_t> seen;
    for (auto it = readings_.rbegin(); it != readings_.rend() && (!after_s || it->t_s > *after_s); ++it) {
      seen.insert(it->pid);
    }
    const bool all = !polled.empty() && std::all_of(polled.begin(), polled.end(),
                                                    [&](std::uint8_t p) { return seen.count(p) > 0; });
    if (all) return true;
    if (clock_s() >= give_up_s) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

obd::ObdFuelSummary ObdChannel::fuel(const ObdStretch& stretch) const {
  obd::ObdFuelRequest request = options_.fuel;
  request.start_s = stretch.start_s;
  request.stop_s = stretch.stop_s;
  return obd::fuel_from_readings(readings_, request);
}

nlohmann::json ObdChannel::summary(const ObdStretch& stretch, std::optional<double> model_fuel_g) const {
  // The meter's figures under the names `gnep-cosim obd-fuel` prints, the
  // times and the fuel at full precision (obd-fuel prints 10 digits).
  const obd::ObdFuelSummary f = fuel(stretch);
  nlohmann::json out = nlohmann::json::parse(obd::to_json(f));
  out["fuel_g"] = f.fuel_g;
  out["window_s"] = f.window_s;
  out["covered_s"] = f.covered_s;
  out["gap_s"] = f.gap_s;
  out["cutoff_s"] = f.cutoff_s;
  const obd::ReaderStats stats = poller_.stats();
  out["model_fuel_g"] = model_fuel_g ? nlohmann::json(*model_fuel_g) : nlohmann::json(nullptr);
  out["stretch"] = {{"clock", "CLOCK_MONOTONIC"},
                    {"start_s", stretch.start_s},
                    {"stop_s", stretch.stop_s},
                    {"ends", stretch.ends}};
  out["device"] = options_.device.path;
  out["baud"] = options_.device.baud;
  out["log"] = options_.log_file.empty() ? nlohmann::json(nullptr) : nlohmann::json(options_.log_file);
  out["readings"] = readings_.size();
  out["drops"] = counts_by_name<obd::ReplyDropCounters, obd::ReplyStatus, obd::kReplyStatusCount>(stats.drops);
  out["events"] = counts_by_name<obd::AdapterEventCounters, obd::AdapterEvent, obd::kAdapterEventCount>(stats.events);
  out["pids"] = pids_json(stats.polled);
  out["adapter"] = stats.adapter_banner;
  out["protocol"] = stats.protocol ? nlohmann::json(*stats.protocol) : nlohmann::json(nullptr);
  out["reader_state_at_end"] = obd::to_string(poller_.state());
  if (!stats.last_open_error.empty()) out["last_open_error"] = stats.last_open_error;
  return out;
}

}  // namespace gnep::vil
