#include "gnep/vil/decode_status.h"

namespace gnep::vil {

const char* to_string(DecodeStatus status) {
  switch (status) {
    case DecodeStatus::Ok: return "Ok";
    case DecodeStatus::Truncated: return "Truncated";
    case DecodeStatus::BadMagic: return "BadMagic";
    case DecodeStatus::UnsupportedVersion: return "UnsupportedVersion";
    case DecodeStatus::WrongType: return "WrongType";
    case DecodeStatus::BadLength: return "BadLength";
    case DecodeStatus::BadTag: return "BadTag";
    case DecodeStatus::InvalidValue: return "InvalidValue";
    case DecodeStatus::StaleTimestamp: return "StaleTimestamp";
    case DecodeStatus::FutureTimestamp: return "FutureTimestamp";
    case DecodeStatus::Replayed: return "Replayed";
    case DecodeStatus::OutOfOrder: return "OutOfOrder";
    case DecodeStatus::TooManySenders: return "TooManySenders";
  }
  return "Unknown";
}

void DropCounters::record(DecodeStatus status) {
  const auto i = static_cast<std::size_t>(status);
  if (i < counts_.size()) ++counts_[i];
}

std::uint64_t DropCounters::dropped() const { return total() - accepted(); }

std::uint64_t DropCounters::total() const {
  std::uint64_t sum = 0;
  for (auto c : counts_) sum += c;
  return sum;
}

std::string DropCounters::summary() const {
  std::string out = "accepted " + std::to_string(accepted()) + ", dropped " + std::to_string(dropped());
  std::string reasons;
  for (std::size_t i = 1; i < counts_.size(); ++i) {
    if (counts_[i] == 0) continue;
    if (!reasons.empty()) reasons += ", ";
    reasons += std::string(to_string(static_cast<DecodeStatus>(i))) + " " + std::to_string(counts_[i]);
  }
  if (!reasons.empty()) out += " (" + reasons + ")";
  return out;
}

}  // namespace gnep::vil
