#include "gnep/vil/obd/reply_parser.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>

#include "gnep/vil/obd/pid.h"

namespace gnep::vil::obd {

namespace {

enum class LineKind { kEcho, kSearching, kBusInitOk, kMessage, kHex, kText };

struct Line {
  LineKind kind = LineKind::kText;
  ReplyStatus message = ReplyStatus::kOk;  // kMessage
  std::vector<std::uint8_t> bytes;         // kHex
  std::string text;                        // trimmed, as received
};

struct Scan {
  ReplyFlags flags;
  std::vector<Line> lines;
};

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string without_spaces(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c != ' ') out += c;
  }
  return out;
}

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::optional<std::vector<std::uint8_t>> hex_bytes(std::string_view compact_upper) {
  if (compact_upper.empty() || compact_upper.size() % 2 != 0) return std::nullopt;
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i < compact_upper.size(); i += 2) {
    const int hi = hex_digit(compact_upper[i]);
    const int lo = hex_digit(compact_upper[i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    out.push_back(static_cast<std::uint8_t>(hi * 16 + lo));
  }
  return out;
}

// The adapter's messages (ELM327 data sheet, "Messages and what they mean").
// `banner_is_reset`: the ELM327 banner inside a data reply means the adapter
// restarted; in the reply to ATZ it is the expected answer.
std::optional<ReplyStatus> adapter_message(const std::string& u, bool banner_is_reset) {
  struct Prefix {
    const char* text;
    ReplyStatus status;
  };
  static constexpr std::array<Prefix, 16> kPrefixes{{
      {"NO DATA", ReplyStatus::kNoData},
      {"STOPPED", ReplyStatus::kStopped},
      {"UNABLE TO CONNECT", ReplyStatus::kUnableToConnect},
      {"CAN ERROR", ReplyStatus::kCanError},
      {"BUS ERROR", ReplyStatus::kBusError},
      {"BUS BUSY", ReplyStatus::kBusError},
      {"FB ERROR", ReplyStatus::kBusError},
      {"BUFFER FULL", ReplyStatus::kBufferFull},
      {"DATA ERROR", ReplyStatus::kDataError},
      {"<DATA ERROR", ReplyStatus::kDataError},
      {"RX ERROR", ReplyStatus::kDataError},
      {"<RX ERROR", ReplyStatus::kDataError},
      {"OUT OF MEMORY", ReplyStatus::kAdapterError},
      {"LV RESET", ReplyStatus::kAdapterReset},
      {"ACT ALERT", ReplyStatus::kAdapterReset},
      {"LP ALERT", ReplyStatus::kAdapterReset},
  }};
  if (u == "?") return ReplyStatus::kUnknownCommand;
  for (const auto& p : kPrefixes) {
    if (starts_with(u, p.text)) return p.status;
  }
  // A frame that failed its checks is printed with its bytes, the mark after them.
  if (u.find("<DATA ERROR") != std::string::npos || u.find("<RX ERROR") != std::string::npos) {
    return ReplyStatus::kDataError;
  }
  if (u.size() == 5 && starts_with(u, "ERR") && std::isdigit(static_cast<unsigned char>(u[3])) &&
      std::isdigit(static_cast<unsigned char>(u[4]))) {
    return ReplyStatus::kAdapterError;
  }
  if (banner_is_reset && starts_with(u, "ELM327")) return ReplyStatus::kAdapterReset;
  return std::nullopt;
}

Line classify(std::string_view text, const std::string& command_compact, bool banner_is_reset) {
  Line line;
  line.text = std::string(text);
  const std::string u = upper(text);
  const std::string compact = without_spaces(u);
  if (!command_compact.empty() && compact == command_compact) {
    line.kind = LineKind::kEcho;
  } else if (starts_with(u, "SEARCHING")) {
    line.kind = LineKind::kSearching;
  } else if (starts_with(u, "BUS INIT")) {
    const bool error = u.find("ERROR") != std::string::npos;
    line.kind = error ? LineKind::kMessage : LineKind::kBusInitOk;
    line.message = ReplyStatus::kBusInitError;
  } else if (auto m = adapter_message(u, banner_is_reset)) {
    line.kind = LineKind::kMessage;
    line.message = *m;
  } else if (auto bytes = hex_bytes(compact)) {
    line.kind = LineKind::kHex;
    line.bytes = std::move(*bytes);
  }
  return line;
}

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(' ');
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(' ');
  return std::string(s.substr(first, last - first + 1));
}

Scan scan(std::string_view raw, std::string_view command, bool banner_is_reset) {
  Scan out;
  const std::string command_compact = without_spaces(upper(command));
  std::string current;
  const auto finish_line = [&] {
    const std::string t = trim(current);
    current.clear();
    if (t.empty()) return;
    Line line = classify(t, command_compact, banner_is_reset);
    if (line.kind == LineKind::kEcho) out.flags.echo = true;
    if (line.kind == LineKind::kSearching) out.flags.searching = true;
    if (line.kind == LineKind::kBusInitOk) out.flags.bus_init_ok = true;
    out.lines.push_back(std::move(line));
  };
  for (char c : raw) {
    const auto b = static_cast<unsigned char>(c);
    if (c == '\r' || c == '\n') {
      finish_line();
    } else if (b >= 0x20 && b <= 0x7E) {
      current += c;
    } else {
      out.flags.noise = true;
    }
  }
  finish_line();
  return out;
}

std::string pid_request(std::uint8_t pid) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "01%02X", pid);
  return buf;
}

constexpr std::uint8_t kPositiveService01 = 0x41;
constexpr std::uint8_t kNegativeResponse = 0x7F;

}  // namespace

PidReply parse_pid_reply(std::string_view raw, std::uint8_t pid) {
  const Scan s = scan(raw, pid_request(pid), /*banner_is_reset=*/true);
  PidReply out;
  out.flags = s.flags;
  const std::size_t needed = data_length(pid);
  const bool bitmap = is_bitmap_pid(pid);
  bool good = false, short_answer = false, other_hex = false, negative = false;
  std::optional<ReplyStatus> message;
  for (const Line& line : s.lines) {
    switch (line.kind) {
      case LineKind::kHex: {
        const auto& b = line.bytes;
        if (b.size() >= 2 && b[0] == kPositiveService01 && b[1] == pid) {
          std::vector<std::uint8_t> data(b.begin() + 2, b.end());
          if (data.size() < needed) {
            short_answer = true;
          } else if (bitmap) {
            if (!good) out.data.assign(needed, 0);
            for (std::size_t i = 0; i < needed; ++i) out.data[i] |= data[i];
            good = true;
          } else if (!good) {
            out.data = std::move(data);
            good = true;
          }
        } else if (b.size() >= 2 && b[0] == kNegativeResponse && b[1] == 0x01) {
          negative = true;
        } else {
          other_hex = true;
        }
        break;
      }
      case LineKind::kMessage:
        if (!message) message = line.message;
        break;
      case LineKind::kText:
        out.flags.noise = true;
        break;
      default:
        break;
    }
  }
  if (good) {
    out.status = ReplyStatus::kOk;
  } else {
    out.data.clear();
    if (message)
      out.status = *message;
    else if (negative)
      out.status = ReplyStatus::kNegativeResponse;
    else if (short_answer)
      out.status = ReplyStatus::kTooShort;
    else if (other_hex)
      out.status = ReplyStatus::kWrongReply;
    else
      out.status = ReplyStatus::kMalformed;
  }
  return out;
}

bool AtReply::says_ok() const {
  return std::any_of(lines.begin(), lines.end(), [](const std::string& l) { return upper(l) == "OK"; });
}

AtReply parse_at_reply(std::string_view raw, std::string_view command) {
  const Scan s = scan(raw, command, /*banner_is_reset=*/false);
  AtReply out;
  out.flags = s.flags;
  std::optional<ReplyStatus> message;
  for (const Line& line : s.lines) {
    if (line.kind == LineKind::kMessage && !message) message = line.message;
    if (line.kind == LineKind::kHex || line.kind == LineKind::kText) out.lines.push_back(line.text);
  }
  if (message)
    out.status = *message;
  else
    out.status = out.lines.empty() ? ReplyStatus::kMalformed : ReplyStatus::kOk;
  return out;
}

std::optional<int> parse_protocol_number(const AtReply& reply) {
  if (reply.status != ReplyStatus::kOk || reply.lines.empty()) return std::nullopt;
  std::string u = without_spaces(upper(reply.lines.front()));
  if (u.size() == 2 && u[0] == 'A') u.erase(0, 1);
  if (u.size() != 1) return std::nullopt;
  const int n = hex_digit(u[0]);
  if (n < 0 || n > 0xC) return std::nullopt;
  return n;
}

const char* protocol_name(int number) {
  switch (number) {
    case 0x0:
      return "automatic";
    case 0x1:
      return "SAE J1850 PWM (41.6 kbaud)";
    case 0x2:
      return "SAE J1850 VPW (10.4 kbaud)";
    case 0x3:
      return "ISO 9141-2 (5 baud init)";
    case 0x4:
      return "ISO 14230-4 KWP (5 baud init)";
    case 0x5:
      return "ISO 14230-4 KWP (fast init)";
    case 0x6:
      return "ISO 15765-4 CAN (11 bit ID, 500 kbaud)";
    case 0x7:
      return "ISO 15765-4 CAN (29 bit ID, 500 kbaud)";
    case 0x8:
      return "ISO 15765-4 CAN (11 bit ID, 250 kbaud)";
    case 0x9:
      return "ISO 15765-4 CAN (29 bit ID, 250 kbaud)";
    case 0xA:
      return "SAE J1939 CAN (29 bit ID, 250 kbaud)";
    case 0xB:
      return "USER1 CAN";
    case 0xC:
      return "USER2 CAN";
    default:
      return "unknown";
  }
}

}  // namespace gnep::vil::obd
