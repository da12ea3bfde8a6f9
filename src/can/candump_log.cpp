#include "can/candump_log.hpp"

#include <array>
#include <cstring>
#include <istream>
#include <ostream>

namespace heliest::io {
namespace {

constexpr std::array<std::int8_t, 256> make_hex_table() {
  std::array<std::int8_t, 256> t{};
  for (auto& v : t) v = -1;
  for (int c = '0'; c <= '9'; ++c) t[static_cast<std::size_t>(c)] = static_cast<std::int8_t>(c - '0');
  for (int c = 'A'; c <= 'F'; ++c) t[static_cast<std::size_t>(c)] = static_cast<std::int8_t>(c - 'A' + 10);
  for (int c = 'a'; c <= 'f'; ++c) t[static_cast<std::size_t>(c)] = static_cast<std::int8_t>(c - 'a' + 10);
  return t;
}
constexpr auto kHex = make_hex_table();
inline int hex(char c) { return kHex[static_cast<unsigned char>(c)]; }

bool fail(std::string* why, const char* msg) {
  if (why) *why = msg;
  return false;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// "(123.456789)" -> seconds and nanoseconds.
bool parse_time(std::string_view s, LogRecord& r, std::string* why) {
  if (s.size() < 4 || s.front() != '(' || s.back() != ')')
    return fail(why, "timestamp must look like (SECONDS.FRACTION)");
  s = s.substr(1, s.size() - 2);
  const auto dot = s.find('.');
  if (dot == std::string_view::npos || dot == 0) return fail(why, "timestamp has no seconds.fraction");
  std::int64_t sec = 0;
  for (std::size_t i = 0; i < dot; ++i) {
    if (s[i] < '0' || s[i] > '9') return fail(why, "timestamp seconds are not decimal digits");
    if (i >= 18) return fail(why, "timestamp seconds are too large");
    sec = sec * 10 + (s[i] - '0');
  }
  const std::size_t digits = s.size() - dot - 1;
  if (digits != 6 && digits != 9) return fail(why, "timestamp needs 6 or 9 fractional digits");
  std::uint32_t frac = 0;
  for (std::size_t i = dot + 1; i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') return fail(why, "timestamp fraction is not decimal digits");
    frac = frac * 10 + static_cast<std::uint32_t>(s[i] - '0');
  }
  r.seconds = sec;
  r.nanoseconds = digits == 6 ? frac * 1000U : frac;
  return true;
}

// Hex bytes, optionally separated by '.', into data; returns the count or -1.
int parse_bytes(std::string_view s, std::uint8_t* data, int max, std::string* why) {
  int n = 0;
  std::size_t i = 0;
  while (i < s.size()) {
    if (s[i] == '.') { ++i; continue; }
    if (i + 1 >= s.size()) return fail(why, "odd number of hex digits in the data"), -1;
    const int hi = hex(s[i]), lo = hex(s[i + 1]);
    if (hi < 0 || lo < 0) return fail(why, "data is not hex digits"), -1;
    if (n == max) return fail(why, max == can::kFdMaxLen ? "more than 64 data bytes" : "more than 8 data bytes in a classic frame"), -1;
    data[n++] = static_cast<std::uint8_t>(hi << 4 | lo);
    i += 2;
  }
  return n;
}

// "123#..." / "12345678##1..." into frame.
bool parse_frame(std::string_view s, can::Frame& f, std::string* why) {
  const auto hash = s.find('#');
  if (hash == std::string_view::npos) return fail(why, "frame has no '#' between identifier and data");
  if (hash != 3 && hash != 8) return fail(why, "identifier must have 3 (standard) or 8 (extended) hex digits");
  std::uint32_t id = 0;
  for (std::size_t i = 0; i < hash; ++i) {
    const int h = hex(s[i]);
    if (h < 0) return fail(why, "identifier is not hex digits");
    id = id << 4 | static_cast<std::uint32_t>(h);
  }
  if (hash == 3) {
    if (id > can::kSffMask) return fail(why, "standard identifier above 0x7FF");
  } else if (!(id & can::kErrFlag)) {
    if (id > can::kEffMask) return fail(why, "extended identifier above 0x1FFFFFFF");
    id |= can::kEffFlag;  // 8 digits name an extended frame, as in can-utils
  } else if (id & ~(can::kErrFlag | can::kEffMask)) {
    // Found by fuzzing: 0x6xxxxxxx passed as an error frame and came back as 0x2xxxxxxx.
    return fail(why, "error-frame identifier has bits above 0x3FFFFFFF");
  }
  f = can::Frame{};
  f.id = id;
  std::string_view rest = s.substr(hash + 1);
  if (!rest.empty() && rest[0] == '#') {
    if (rest.size() > 1 && rest[1] == '#') return fail(why, "CAN XL frames (###) are not supported");
    if (rest.size() < 2) return fail(why, "CAN FD frame without its flags digit after ##");
    const int flags = hex(rest[1]);
    if (flags < 0) return fail(why, "CAN FD flags after ## are not a hex digit");
    f.fd = true;
    f.fd_flags = static_cast<std::uint8_t>(flags & (can::kFdBrs | can::kFdEsi));
    const int n = parse_bytes(rest.substr(2), f.data, can::kFdMaxLen, why);
    if (n < 0) return false;
    if (!can::is_valid_fd_len(n)) return fail(why, "CAN FD data length is not a valid FD length (0-8, 12, 16, 20, 24, 32, 48, 64)");
    f.len = static_cast<std::uint8_t>(n);
    return true;
  }
  if (!rest.empty() && (rest[0] == 'R' || rest[0] == 'r')) {
    f.id |= can::kRtrFlag;
    if (rest.size() == 1) return true;
    if (rest.size() != 2 || rest[1] < '0' || rest[1] > '8') return fail(why, "remote frame length must be one digit 0-8");
    f.len = static_cast<std::uint8_t>(rest[1] - '0');
    return true;
  }
  // Classic; an optional _X gives the raw DLC 9..F of an 8-byte frame (ignored here).
  const auto us = rest.find('_');
  std::string_view data = rest.substr(0, us);
  const int n = parse_bytes(data, f.data, can::kClassicMaxLen, why);
  if (n < 0) return false;
  if (us != std::string_view::npos) {
    if (n != 8 || rest.size() != us + 2 || hex(rest[us + 1]) < 9) return fail(why, "bad _DLC suffix (allowed only after 8 bytes, 9-F)");
  }
  f.len = static_cast<std::uint8_t>(n);
  return true;
}

void put_hex(std::string& out, unsigned v, int digits) {
  static const char* d = "0123456789ABCDEF";
  for (int i = digits - 1; i >= 0; --i) out.push_back(d[(v >> (4 * i)) & 0xF]);
}

}  // namespace

LineKind parse_candump_line(std::string_view line, LogRecord& out, std::string* why) {
  std::size_t i = 0;
  auto token = [&]() {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t b = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    return line.substr(b, i - b);
  };
  const std::string_view t = token();
  if (t.empty()) return LineKind::kBlank;
  const std::string_view ifname = token();
  const std::string_view frame = token();
  const std::string_view extra = token();
  if (ifname.empty() || frame.empty()) return fail(why, "need three fields: (TIME) INTERFACE FRAME"), LineKind::kMalformed;
  if (ifname.size() > 15) return fail(why, "interface name longer than 15 characters"), LineKind::kMalformed;
  if (!parse_time(t, out, why) || !parse_frame(frame, out.frame, why)) return LineKind::kMalformed;
  // can-utils since 2022 may append the direction, R or T.
  if ((!extra.empty() && extra != "R" && extra != "T") || !token().empty())
    return fail(why, "unexpected text after the frame"), LineKind::kMalformed;
  out.interface.assign(ifname.data(), ifname.size());
  return LineKind::kRecord;
}

std::string format_candump_line(const LogRecord& r, int digits) {
  std::string s;
  s.reserve(40 + 2 * r.frame.len);
  s.push_back('(');
  s += std::to_string(r.seconds);
  s.push_back('.');
  std::string frac = std::to_string(digits == 9 ? r.nanoseconds : r.nanoseconds / 1000U);
  s.append(static_cast<std::size_t>(digits) - frac.size(), '0');
  s += frac;
  s += ") ";
  s += r.interface;
  s.push_back(' ');
  const can::Frame& f = r.frame;
  if (f.id & can::kErrFlag) put_hex(s, f.id & (can::kErrFlag | can::kEffMask), 8);
  else if (f.id & can::kEffFlag) put_hex(s, f.id & can::kEffMask, 8);
  else put_hex(s, f.id & can::kSffMask, 3);
  s.push_back('#');
  if (f.fd) {
    s.push_back('#');
    put_hex(s, f.fd_flags & 0xFU, 1);
  } else if (f.id & can::kRtrFlag) {
    s.push_back('R');
    if (f.len) put_hex(s, f.len, 1);
    return s;
  }
  for (int k = 0; k < f.len; ++k) put_hex(s, f.data[k], 2);
  return s;
}

CandumpReader::CandumpReader(std::istream& in, std::size_t keep_errors) : in_(in), keep_(keep_errors) {}

bool CandumpReader::next(LogRecord& out) {
  while (std::getline(in_, buf_)) {
    ++line_;
    switch (parse_candump_line(buf_, out, &why_)) {
      case LineKind::kRecord: ++records_; return true;
      case LineKind::kBlank: ++blank_; break;
      case LineKind::kMalformed:
        ++malformed_;
        if (errors_.size() < keep_) errors_.push_back({line_, why_});
        break;
    }
  }
  return false;
}

void CandumpWriter::write(const LogRecord& r) {
  out_ << format_candump_line(r, digits_) << '\n';
}

void CandumpWriter::write(std::int64_t ns, const std::string& interface, const can::Frame& f) {
  LogRecord r;
  // Floor division: a time before 1970 still gets a fraction in [0, 1) s.
  r.seconds = ns / 1000000000 - (ns % 1000000000 < 0 ? 1 : 0);
  r.nanoseconds = static_cast<std::uint32_t>(ns - r.seconds * 1000000000);
  r.interface = interface;
  r.frame = f;
  write(r);
}

}  // namespace heliest::io
