#include "gnep/vil/obd/reply_parser.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <map>

#include "gnep/vil/obd/pid.h"

namespace gnep::vil::obd {

namespace {

enum class LineKind { kEcho, kSearching, kBusInitOk, kMessage, kHex, kCanFrame, kByteCount, kNumberedFrame, kText };

struct Line {
  LineKind kind = LineKind::kText;
  ReplyStatus message = ReplyStatus::kOk;  // kMessage
  std::vector<std::uint8_t> bytes;         // kHex (a whole message), kCanFrame (PCI on), kNumberedFrame
  std::uint32_t can_id = 0;                // kCanFrame
  unsigned number = 0;                     // kByteCount: the byte count; kNumberedFrame: the line number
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

std::optional<unsigned> hex_number(std::string_view compact_upper) {
  if (compact_upper.empty()) return std::nullopt;
  unsigned n = 0;
  for (char c : compact_upper) {
    const int d = hex_digit(c);
    if (d < 0) return std::nullopt;
    n = n * 16 + static_cast<unsigned>(d);
  }
  return n;
}

constexpr std::uint8_t kPositiveService01 = 0x41;
constexpr std::uint8_t kNegativeResponse = 0x7F;
// ISO 15765-4 response ids: 7E8-7EF (11 bit), 18 DA F1 xx (29 bit).
constexpr unsigned kFirstResponseId11 = 0x7E8, kLastResponseId11 = 0x7EF;
// ISO 15765-2 frame types, the high nibble of the protocol control byte.
constexpr unsigned kSingleFrame = 0, kFirstFrame = 1, kConsecutiveFrame = 2, kFlowControl = 3;
constexpr std::size_t kCanFrameBytes = 8;

// A CAN frame's bytes after its id are a plausible ISO 15765-2 frame: what
// tells "7E8 03 41 0D 3C" from a corrupted data line.
bool plausible_frame(const std::vector<std::uint8_t>& p) {
  if (p.empty() || p.size() > kCanFrameBytes) return false;
  switch (p[0] >> 4) {
    case kSingleFrame: {
      const std::size_t n = p[0] & 0x0F;
      return n >= 1 && n <= 7 && n <= p.size() - 1;
    }
    case kFirstFrame:
      return p.size() == kCanFrameBytes;
    case kConsecutiveFrame:
      return p.size() >= 2;
    case kFlowControl:
      return true;
    default:
      return false;
  }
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

// Hex lines: a plain message, a CAN frame behind its id, the byte count or a
// numbered frame of a multi-frame message (headers off).
bool classify_hex(const std::string& compact, ReplyFormat format, Line* line) {
  if (compact.size() == 3) {
    if (const auto n = hex_number(compact)) {
      line->kind = LineKind::kByteCount;
      line->number = *n;
      return true;
    }
    return false;
  }
  if (compact.size() >= 3 && compact[1] == ':' && hex_digit(compact[0]) >= 0) {
    if (auto bytes = hex_bytes(std::string_view(compact).substr(2))) {
      line->kind = LineKind::kNumberedFrame;
      line->number = static_cast<unsigned>(hex_digit(compact[0]));
      line->bytes = std::move(*bytes);
      return true;
    }
    return false;
  }
  if (compact.size() % 2 == 1 && compact.size() >= 5) {
    const auto id = hex_number(std::string_view(compact).substr(0, 3));
    auto payload = hex_bytes(std::string_view(compact).substr(3));
    if (id && payload && *id >= kFirstResponseId11 && *id <= kLastResponseId11 && plausible_frame(*payload)) {
      line->kind = LineKind::kCanFrame;
      line->can_id = *id;
      line->bytes = std::move(*payload);
      return true;
    }
    return false;
  }
  auto bytes = hex_bytes(compact);
  if (!bytes) return false;
  auto& b = *bytes;
  if (b.size() >= 5 && b[0] == 0x18 && b[1] == 0xDA && b[2] == 0xF1) {
    std::vector<std::uint8_t> payload(b.begin() + 4, b.end());
    if (plausible_frame(payload)) {
      line->kind = LineKind::kCanFrame;
      line->can_id = (0x18DAF1u << 8) | b[3];
      line->bytes = std::move(payload);
      return true;
    }
  }
  // Off CAN with headers on: priority, target, source; the data; a checksum.
  if (format.headers && b.size() >= 6 && b[0] != kPositiveService01 && b[0] != kNegativeResponse &&
      (b[3] == kPositiveService01 || b[3] == kNegativeResponse)) {
    b = std::vector<std::uint8_t>(b.begin() + 3, b.end() - 1);
  }
  line->kind = LineKind::kHex;
  line->bytes = std::move(b);
  return true;
}

Line classify(std::string_view text, const std::string& command_compact, bool banner_is_reset, ReplyFormat format) {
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
  } else {
    classify_hex(compact, format, &line);
  }
  return line;
}

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(' ');
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(' ');
  return std::string(s.substr(first, last - first + 1));
}

Scan scan(std::string_view raw, std::string_view command, bool banner_is_reset, ReplyFormat format = {}) {
  Scan out;
  const std::string command_compact = without_spaces(upper(command));
  std::string current;
  const auto finish_line = [&] {
    const std::string t = trim(current);
    current.clear();
    if (t.empty()) return;
    Line line = classify(t, command_compact, banner_is_reset, format);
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

// The messages of a reply, from single lines and from frames put together.
// A multi-frame message cut short (a frame lost, the reply ended) is kept
// with what arrived: its first bytes are as good as any.
struct Messages {
  std::vector<std::vector<std::uint8_t>> messages;
  bool broken = false;  // frames that fit no message (out of sequence, without their first frame)
};

Messages assemble(const std::vector<Line>& lines) {
  struct Open {
    std::size_t total = 0;
    std::vector<std::uint8_t> bytes;
    unsigned next = 0;  // the next line number or sequence number expected
  };
  Messages out;
  std::map<std::uint32_t, Open> can;  // by CAN id (headers on)
  std::optional<Open> numbered;       // headers off
  const auto finish = [&](Open& o) {
    if (o.bytes.size() > o.total) o.bytes.resize(o.total);
    if (!o.bytes.empty()) out.messages.push_back(std::move(o.bytes));
  };
  for (const Line& line : lines) {
    const auto& p = line.bytes;
    switch (line.kind) {
      case LineKind::kHex:
        out.messages.push_back(p);
        break;
      case LineKind::kCanFrame:
        switch (p[0] >> 4) {
          case kSingleFrame:
            out.messages.emplace_back(p.begin() + 1, p.begin() + 1 + (p[0] & 0x0F));
            break;
          case kFirstFrame: {
            auto it = can.find(line.can_id);
            if (it != can.end()) {
              out.broken = true;
              finish(it->second);
              can.erase(it);
            }
            Open o{(static_cast<std::size_t>(p[0] & 0x0F) << 8) | p[1], {p.begin() + 2, p.end()}, 1};
            can[line.can_id] = std::move(o);
            break;
          }
          case kConsecutiveFrame: {
            auto it = can.find(line.can_id);
            if (it == can.end() || (p[0] & 0x0F) != it->second.next) {
              out.broken = true;
              if (it != can.end()) {
                finish(it->second);
                can.erase(it);
              }
              break;
            }
            it->second.bytes.insert(it->second.bytes.end(), p.begin() + 1, p.end());
            it->second.next = (it->second.next + 1) & 0x0F;
            if (it->second.bytes.size() >= it->second.total) {
              finish(it->second);
              can.erase(it);
            }
            break;
          }
          default:  // flow control: the adapter's, nothing of the answer
            break;
        }
        break;
      case LineKind::kByteCount:
        if (numbered) {
          out.broken = true;
          finish(*numbered);
        }
        numbered = Open{line.number, {}, 0};
        break;
      case LineKind::kNumberedFrame:
        if (!numbered || line.number != numbered->next) {
          out.broken = true;
          if (numbered) finish(*numbered);
          numbered.reset();
          break;
        }
        numbered->bytes.insert(numbered->bytes.end(), p.begin(), p.end());
        numbered->next = (numbered->next + 1) & 0x0F;
        if (numbered->bytes.size() >= numbered->total) {
          finish(*numbered);
          numbered.reset();
        }
        break;
      default:
        break;
    }
  }
  for (auto& [id, o] : can) finish(o);
  if (numbered) finish(*numbered);
  return out;
}

// What the lines say besides the answer: the first adapter message, and
// whether unrecognisable text came along (noise).
std::optional<ReplyStatus> first_message(const Scan& s, ReplyFlags* flags) {
  std::optional<ReplyStatus> message;
  for (const Line& line : s.lines) {
    if (line.kind == LineKind::kMessage && !message) message = line.message;
    if (line.kind == LineKind::kText) flags->noise = true;
  }
  return message;
}

// Why a reply without a usable answer failed, most telling first: the
// adapter's own message, a negative response, an answer too short, an
// answer to something else, or nothing recognisable.
ReplyStatus failure_status(const std::optional<ReplyStatus>& message, bool negative, bool short_answer,
                           bool other_hex) {
  if (message) return *message;
  if (negative) return ReplyStatus::kNegativeResponse;
  if (short_answer) return ReplyStatus::kTooShort;
  if (other_hex) return ReplyStatus::kWrongReply;
  return ReplyStatus::kMalformed;
}

}  // namespace

PidReply parse_pid_reply(std::string_view raw, std::uint8_t pid, ReplyFormat format) {
  const Scan s = scan(raw, pid_request(pid), /*banner_is_reset=*/true, format);
  PidReply out;
  out.flags = s.flags;
  const std::optional<ReplyStatus> message = first_message(s, &out.flags);
  const Messages m = assemble(s.lines);
  if (m.broken) out.flags.noise = true;
  const std::size_t needed = data_length(pid);
  const bool bitmap = is_bitmap_pid(pid);
  bool good = false, short_answer = false, other_hex = false, negative = false;
  for (const auto& b : m.messages) {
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
  }
  if (good) {
    out.status = ReplyStatus::kOk;
  } else {
    out.data.clear();
    out.status = failure_status(message, negative, short_answer, other_hex);
  }
  return out;
}

std::string multi_pid_request(const std::vector<std::uint8_t>& pids) {
  std::string out = "01";
  char buf[4];
  for (std::uint8_t p : pids) {
    std::snprintf(buf, sizeof buf, "%02X", p);
    out += buf;
  }
  return out;
}

MultiPidReply parse_multi_pid_reply(std::string_view raw, const std::vector<std::uint8_t>& pids, ReplyFormat format) {
  const Scan s = scan(raw, multi_pid_request(pids), /*banner_is_reset=*/true, format);
  MultiPidReply out;
  out.flags = s.flags;
  const std::optional<ReplyStatus> message = first_message(s, &out.flags);
  const Messages m = assemble(s.lines);
  if (m.broken) out.flags.noise = true;
  const auto asked = [&](std::uint8_t p) { return std::find(pids.begin(), pids.end(), p) != pids.end(); };
  std::map<std::uint8_t, std::vector<std::uint8_t>> answered;
  bool short_answer = false, other_hex = false, negative = false;
  for (const auto& b : m.messages) {
    if (b.size() >= 2 && b[0] == kNegativeResponse && b[1] == 0x01) {
      negative = true;
      continue;
    }
    if (b.empty() || b[0] != kPositiveService01) {
      other_hex = true;
      continue;
    }
    // PID, its data, PID, its data, ...: a PID of unknown length ends the walk.
    std::size_t at = 1;
    while (at < b.size()) {
      const std::uint8_t p = b[at];
      const std::size_t n = data_length(p);
      if (n == 0 || !asked(p)) {
        other_hex = true;
        break;
      }
      if (at + 1 + n > b.size()) {
        short_answer = true;
        break;
      }
      answered.emplace(p, std::vector<std::uint8_t>(b.begin() + static_cast<std::ptrdiff_t>(at + 1),
                                                    b.begin() + static_cast<std::ptrdiff_t>(at + 1 + n)));
      at += 1 + n;
    }
  }
  for (std::uint8_t p : pids) {
    auto it = answered.find(p);
    if (it == answered.end()) {
      if (std::find(out.missing.begin(), out.missing.end(), p) == out.missing.end()) out.missing.push_back(p);
    } else if (std::none_of(out.values.begin(), out.values.end(), [p](const auto& v) { return v.first == p; })) {
      out.values.emplace_back(p, it->second);
    }
  }
  // A frame marked as failing its checks belongs to some message of the
  // reply, which one cannot be told: none of them is trusted.
  const bool data_error = std::any_of(s.lines.begin(), s.lines.end(), [](const Line& l) {
    return l.kind == LineKind::kMessage && l.message == ReplyStatus::kDataError;
  });
  if (data_error) {
    out.values.clear();
    out.missing.clear();
    for (std::uint8_t p : pids) {
      if (std::find(out.missing.begin(), out.missing.end(), p) == out.missing.end()) out.missing.push_back(p);
    }
    out.status = ReplyStatus::kDataError;
  } else {
    out.status = out.values.empty() ? failure_status(message, negative, short_answer, other_hex) : ReplyStatus::kOk;
  }
  return out;
}

std::optional<std::size_t> banner_offset(std::string_view raw) {
  std::size_t line_start = 0;
  for (std::size_t i = 0; i <= raw.size(); ++i) {
    if (i < raw.size() && raw[i] != '\r' && raw[i] != '\n') continue;
    const std::string line = upper(trim(raw.substr(line_start, i - line_start)));
    if (starts_with(line, "ELM")) return line_start;
    line_start = i + 1;
  }
  return std::nullopt;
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
    const bool answer_line = line.kind != LineKind::kEcho && line.kind != LineKind::kSearching &&
                             line.kind != LineKind::kBusInitOk && line.kind != LineKind::kMessage;
    if (answer_line) out.lines.push_back(line.text);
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

bool is_iso15765_can(int number) { return number >= 6 && number <= 9; }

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
