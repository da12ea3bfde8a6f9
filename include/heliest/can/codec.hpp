#pragma once
// Encode and decode heliest's CAN messages. Each CAN FD frame carries one complete C-MIGITS message
// exactly as the unit sends it on its serial line, padded with zero bytes to a valid FD length:
//   words 1-5  sync 0x81FF, message ID, data word count N, flags, header checksum
//   words 6..5+N data, then the data checksum (absent when N = 0)
// Words are little-endian; a checksum is the two's complement of the 16-bit sum of the words it
// covers. No heap, no exceptions: every outcome is a DecodeError or EncodeStatus value.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <variant>

#include "heliest/can/errors.hpp"
#include "heliest/can/fixed_point.hpp"
#include "heliest/can/frame.hpp"
#include "heliest/can/messages.hpp"

namespace heliest::can {

inline constexpr std::uint16_t kSync = 0x81FF;
inline constexpr int kHeaderWords = 5;
inline constexpr int kHeaderBytes = 2 * kHeaderWords;

// CAN identifiers (11-bit). Lower wins arbitration, so the 100 Hz increments come first and
// heliest's own output last. One kernel filter (kHeliestCanIdBase, kHeliestCanIdMask) takes all.
inline constexpr std::uint32_t kCanIdImuIncrement = 0x100;
inline constexpr std::uint32_t kCanIdImuRate = 0x101;
inline constexpr std::uint32_t kCanIdAccelerometerVector = 0x102;
inline constexpr std::uint32_t kCanIdMagnetometerVector = 0x103;
// Below 4002's identifier: sent before their fix, they also win arbitration over it.
inline constexpr std::uint32_t kCanIdGpsAccuracy = 0x106;
inline constexpr std::uint32_t kCanIdGpsVelocity = 0x107;
inline constexpr std::uint32_t kCanIdInclinometers = 0x108;
inline constexpr std::uint32_t kCanIdCompassYaw = 0x109;
inline constexpr std::uint32_t kCanIdGpsFix = 0x10A;
inline constexpr std::uint32_t kCanIdSystemStatus = 0x110;
inline constexpr std::uint32_t kCanIdNavSolution = 0x120;
inline constexpr std::uint32_t kHeliestCanIdBase = 0x100;
inline constexpr std::uint32_t kHeliestCanIdMask = 0x7C0;  // 0x100..0x13F: everything
inline constexpr std::uint32_t kSensorCanIdMask = 0x7E0;   // 0x100..0x11F: inputs, not heliest's output

// Bytes a message with n data words occupies before padding.
constexpr int message_bytes(int n) { return n == 0 ? kHeaderBytes : kHeaderBytes + 2 * n + 2; }

namespace detail {

inline void put16(std::uint8_t* p, std::uint16_t w) {
  p[0] = static_cast<std::uint8_t>(w & 0xFFU);
  p[1] = static_cast<std::uint8_t>(w >> 8);
}
inline std::uint16_t get16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline void put32(std::uint8_t* p, std::uint32_t v) {
  put16(p, static_cast<std::uint16_t>(v & 0xFFFFU));  // F@S: less significant word first
  put16(p + 2, static_cast<std::uint16_t>(v >> 16));
}
inline std::uint32_t get32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(get16(p)) | (static_cast<std::uint32_t>(get16(p + 2)) << 16);
}

// 16-bit sum of n words starting at p.
inline std::uint16_t word_sum(const std::uint8_t* p, int n) {
  std::uint32_t s = 0;
  for (int i = 0; i < n; ++i) s += get16(p + 2 * i);
  return static_cast<std::uint16_t>(s);
}
inline std::uint16_t checksum(const std::uint8_t* p, int n) {
  return static_cast<std::uint16_t>(0x10000U - word_sum(p, n));
}

// Writes message fields as words; remembers whether any was saturated or not finite.
class FieldWriter {
 public:
  explicit FieldWriter(std::uint8_t* p) : p_(p) {}

  // Time tag: DF@20 with its four words in the order 2, 1, 4, 3 (1 = most significant), which is
  // the upper 32 bits then the lower 32 bits, each less significant word first.
  void time_tag(TimeTag t) {
    const auto u = static_cast<std::uint64_t>(t.raw);
    put32(p_, static_cast<std::uint32_t>(u >> 32));
    put32(p_ + 4, static_cast<std::uint32_t>(u & 0xFFFFFFFFU));
    p_ += 8;
  }
  void word(std::uint16_t w) {
    put16(p_, w);
    p_ += 2;
  }
  void fixed(double v, int s) {  // F@S, value in the field's own unit
    if (!finite(v)) return skip32();
    keep(to_f32(v, s));
  }
  void semicircles(double rad, int s) {  // F@S semicircles from radians, saturated
    if (!finite(rad)) return skip32();
    keep(radians_to_f32_semicircles(rad, s));
  }
  void angle(double rad) {  // F@0 semicircles from radians, wrapped into [-pi, pi)
    if (!finite(rad)) return skip32();
    put32(p_, static_cast<std::uint32_t>(angle_to_f32_semicircles(rad)));
    p_ += 4;
  }

  bool saturated() const { return saturated_; }
  bool not_finite() const { return not_finite_; }
  const std::uint8_t* position() const { return p_; }

 private:
  bool finite(double v) {
    if (std::isfinite(v)) return true;
    not_finite_ = true;
    return false;
  }
  void skip32() { p_ += 4; }
  void keep(Fixed<std::int32_t> f) {
    saturated_ = saturated_ || f.saturated;
    put32(p_, static_cast<std::uint32_t>(f.raw));
    p_ += 4;
  }
  std::uint8_t* p_;
  bool saturated_ = false;
  bool not_finite_ = false;
};

// Reads the same fields back; the mirror image of FieldWriter.
class FieldReader {
 public:
  explicit FieldReader(const std::uint8_t* p) : p_(p) {}

  void time_tag(TimeTag& t) {
    const std::uint64_t hi = get32(p_), lo = get32(p_ + 4);
    t.raw = static_cast<std::int64_t>((hi << 32) | lo);
    p_ += 8;
  }
  void word(std::uint16_t& w) {
    w = get16(p_);
    p_ += 2;
  }
  void fixed(double& v, int s) { v = from_f32(raw32(), s); }
  void semicircles(double& rad, int s) { rad = f32_semicircles_to_radians(raw32(), s); }
  void angle(double& rad) { rad = f32_semicircles_to_radians(raw32(), 0); }

  const std::uint8_t* position() const { return p_; }

 private:
  std::int32_t raw32() {
    const auto r = static_cast<std::int32_t>(get32(p_));
    p_ += 4;
    return r;
  }
  const std::uint8_t* p_;
};

}  // namespace detail

// Per-message layout. fields() lists the data words in order (word 6 on); the same list serves the
// writer (M const) and the reader, so the two directions cannot drift apart.
template <class M>
struct MessageTraits;

template <std::uint16_t MessageId, std::uint32_t CanId, int DataWords>
struct MessageLayout {
  static constexpr std::uint16_t kMessageId = MessageId;
  static constexpr std::uint32_t kCanId = CanId;
  static constexpr int kDataWords = DataWords;
};

// Latitude, longitude, altitude: three F@ fields shared by 3501 and 4002.
template <class Io, class M>
void geodetic_fields(Io& io, M& m) {
  io.semicircles(m.latitude, 0);  // F@0 semicircles
  io.angle(m.longitude);          // F@0 semicircles, wrapped
  io.fixed(m.altitude, 15);       // F@15 m
}

template <>
struct MessageTraits<ImuIncrement> : MessageLayout<3502, kCanIdImuIncrement, 16> {
  static constexpr const char* kName = "ImuIncrement";
  template <class Io, class M>
  static void fields(Io& io, M& m) {
    io.time_tag(m.time_tag);                           // words 6-9
    for (auto& v : m.delta_theta) io.fixed(v, 0);      // 10-15, F@0 radians
    for (auto& v : m.delta_velocity) io.fixed(v, 10);  // 16-21, F@10 m/s
  }
};

template <>
struct MessageTraits<SystemStatus> : MessageLayout<3500, kCanIdSystemStatus, 16> {
  static constexpr const char* kName = "SystemStatus";
  template <class Io, class M>
  static void fields(Io& io, M& m) {
    io.time_tag(m.time_tag);             // 6-9
    io.word(m.mode);                     // 10
    io.word(m.validity);                 // 11
    io.word(m.svs_tracked);              // 12
    io.word(m.position_measurements);    // 13
    io.word(m.velocity_measurements);    // 14
    io.word(m.figure_of_merit);          // 15
    io.fixed(m.horizontal_error, 15);    // 16-17
    io.fixed(m.vertical_error, 15);      // 18-19
    io.fixed(m.velocity_error, 10);      // 20-21
  }
};

template <>
struct MessageTraits<NavSolution> : MessageLayout<3501, kCanIdNavSolution, 22> {
  static constexpr const char* kName = "NavSolution";
  template <class Io, class M>
  static void fields(Io& io, M& m) {
    io.time_tag(m.time_tag);          // 6-9
    geodetic_fields(io, m);           // 10-15
    io.fixed(m.velocity_north, 10);   // 16-17
    io.fixed(m.velocity_east, 10);    // 18-19
    io.fixed(m.velocity_up, 10);      // 20-21
    io.semicircles(m.pitch, 0);       // 22-23
    io.angle(m.roll);                 // 24-25
    io.angle(m.heading);              // 26-27
  }
};

template <>
struct MessageTraits<CompassYaw> : MessageLayout<4000, kCanIdCompassYaw, 6> {
  static constexpr const char* kName = "CompassYaw";
  template <class Io, class M>
  static void fields(Io& io, M& m) {
    io.time_tag(m.time_tag);  // 6-9
    io.angle(m.yaw);          // 10-11
  }
};

template <>
struct MessageTraits<Inclinometers> : MessageLayout<4001, kCanIdInclinometers, 8> {
  static constexpr const char* kName = "Inclinometers";
  template <class Io, class M>
  static void fields(Io& io, M& m) {
    io.time_tag(m.time_tag);      // 6-9
    io.angle(m.roll);             // 10-11
    io.semicircles(m.pitch, 0);   // 12-13
  }
};

template <>
struct MessageTraits<GpsFix> : MessageLayout<4002, kCanIdGpsFix, 12> {
  static constexpr const char* kName = "GpsFix";
  template <class Io, class M>
  static void fields(Io& io, M& m) {
    io.time_tag(m.time_tag);          // 6-9
    geodetic_fields(io, m);           // 10-15
    io.word(m.quality);               // 16
    io.word(m.satellites);            // 17
  }
};

template <>
struct MessageTraits<AccelerometerVector> : MessageLayout<4003, kCanIdAccelerometerVector, 10> {
  static constexpr const char* kName = "AccelerometerVector";
  template <class Io, class M>
  static void fields(Io& io, M& m) {
    io.time_tag(m.time_tag);                          // 6-9
    for (auto& v : m.specific_force) io.fixed(v, 8);  // 10-15, F@8 m/s^2
  }
};

template <>
struct MessageTraits<MagnetometerVector> : MessageLayout<4004, kCanIdMagnetometerVector, 10> {
  static constexpr const char* kName = "MagnetometerVector";
  template <class Io, class M>
  static void fields(Io& io, M& m) {
    io.time_tag(m.time_tag);                 // 6-9
    for (auto& v : m.field) io.fixed(v, 4);  // 10-15, F@4 gauss
  }
};

template <>
struct MessageTraits<GpsAccuracy> : MessageLayout<4005, kCanIdGpsAccuracy, 8> {
  static constexpr const char* kName = "GpsAccuracy";
  template <class Io, class M>
  static void fields(Io& io, M& m) {
    io.time_tag(m.time_tag);        // 6-9
    io.fixed(m.horizontal, 15);     // 10-11, F@15 m
    io.fixed(m.vertical, 15);       // 12-13, F@15 m
  }
};

template <>
struct MessageTraits<GpsVelocity> : MessageLayout<4006, kCanIdGpsVelocity, 12> {
  static constexpr const char* kName = "GpsVelocity";
  template <class Io, class M>
  static void fields(Io& io, M& m) {
    io.time_tag(m.time_tag);          // 6-9
    io.fixed(m.velocity_north, 10);   // 10-11, F@10 m/s
    io.fixed(m.velocity_east, 10);    // 12-13
    io.fixed(m.velocity_down, 10);    // 14-15
    io.fixed(m.accuracy, 10);         // 16-17
  }
};

template <>
struct MessageTraits<ImuRate> : MessageLayout<4007, kCanIdImuRate, 16> {
  static constexpr const char* kName = "ImuRate";
  template <class Io, class M>
  static void fields(Io& io, M& m) {
    io.time_tag(m.time_tag);                          // 6-9
    for (auto& v : m.rate) io.fixed(v, 6);            // 10-15, F@6 rad/s
    for (auto& v : m.specific_force) io.fixed(v, 8);  // 16-21, F@8 m/s^2
  }
};

// Writes m into out as one CAN FD frame. On kNotFinite out.len is 0 and the frame must not be sent.
template <class M>
EncodeStatus encode(const M& m, Frame& out, std::uint16_t flags = kFlagReady) {
  using T = MessageTraits<M>;
  static_assert(message_bytes(T::kDataWords) <= kFdMaxLen, "message does not fit one CAN FD frame");
  std::uint8_t* d = out.data;
  detail::put16(d, kSync);
  detail::put16(d + 2, T::kMessageId);
  detail::put16(d + 4, static_cast<std::uint16_t>(T::kDataWords));
  detail::put16(d + 6, flags);
  detail::put16(d + 8, detail::checksum(d, 4));
  detail::FieldWriter w(d + kHeaderBytes);
  T::fields(w, m);
  if (w.not_finite()) {
    out.len = 0;
    return EncodeStatus::kNotFinite;
  }
  detail::put16(d + kHeaderBytes + 2 * T::kDataWords,
                detail::checksum(d + kHeaderBytes, T::kDataWords));
  constexpr int used = message_bytes(T::kDataWords);
  constexpr int padded = fd_padded_len(used);
  std::memset(d + used, 0, static_cast<std::size_t>(padded - used));
  out.id = T::kCanId;
  out.len = static_cast<std::uint8_t>(padded);
  out.fd = true;
  out.fd_flags = 0;
  return w.saturated() ? EncodeStatus::kSaturated : EncodeStatus::kOk;
}

// The header of a frame that passed the framing checks.
struct Header {
  std::uint16_t message_id = 0;
  std::uint16_t word_count = 0;
  std::uint16_t flags = 0;
};

// Framing checks common to every message: FD, sync, header checksum, length, data checksum.
inline DecodeError check_framing(const Frame& f, Header& h) {
  if (!f.fd) return DecodeError::kNotFd;
  if (f.len < kHeaderBytes) return DecodeError::kTooShort;
  const std::uint8_t* d = f.data;
  if (detail::get16(d) != kSync) return DecodeError::kBadSync;
  if (detail::word_sum(d, kHeaderWords) != 0) return DecodeError::kBadHeaderChecksum;
  h.message_id = detail::get16(d + 2);
  h.word_count = detail::get16(d + 4);
  h.flags = detail::get16(d + 6);
  if (h.word_count > (kFdMaxLen - kHeaderBytes - 2) / 2 ||
      fd_padded_len(message_bytes(h.word_count)) != f.len)
    return DecodeError::kWrongLength;
  if (h.word_count > 0 && detail::word_sum(d + kHeaderBytes, h.word_count + 1) != 0)
    return DecodeError::kBadDataChecksum;
  return DecodeError::kOk;
}

namespace detail {
// Fields of a frame whose framing is checked and whose message ID is M's.
template <class M>
DecodeError decode_checked(const Frame& f, const Header& h, M& out) {
  using T = MessageTraits<M>;
  if ((f.id & (kEffFlag | kRtrFlag | kErrFlag | kEffMask)) != T::kCanId) return DecodeError::kIdMismatch;
  if (h.word_count != T::kDataWords) return DecodeError::kWrongWordCount;
  FieldReader r(f.data + kHeaderBytes);
  T::fields(r, out);
  return (h.flags & kFlagInvalidData) ? DecodeError::kInvalidData : DecodeError::kOk;
}
}  // namespace detail

// Decodes a frame known to carry M. The fields are filled on kOk and on kInvalidData.
template <class M>
DecodeError decode(const Frame& f, M& out, std::uint16_t* flags = nullptr) {
  Header h;
  const DecodeError e = check_framing(f, h);
  if (e != DecodeError::kOk) return e;
  if (flags) *flags = h.flags;
  if (h.message_id != MessageTraits<M>::kMessageId) return DecodeError::kUnknownMessage;
  return detail::decode_checked(f, h, out);
}

// New types go at the end: the index of each is part of TimeTagMonitor's per-kind bookkeeping.
using AnyMessage = std::variant<std::monostate, ImuIncrement, SystemStatus, NavSolution, CompassYaw,
                                Inclinometers, GpsFix, AccelerometerVector, MagnetometerVector,
                                GpsAccuracy, GpsVelocity, ImuRate>;

struct Decoded {
  DecodeError error = DecodeError::kOk;
  Header header;       // valid once the framing checks passed
  AnyMessage message;  // holds the message on kOk and kInvalidData
};

namespace detail {
template <class M>
void decode_into(const Frame& f, Decoded& d) {
  M m;
  d.error = decode_checked(f, d.header, m);
  if (d.error == DecodeError::kOk || d.error == DecodeError::kInvalidData) d.message = m;
}
}  // namespace detail

// Decodes whichever of heliest's messages the frame carries.
inline Decoded decode_any(const Frame& f) {
  Decoded d;
  d.error = check_framing(f, d.header);
  if (d.error != DecodeError::kOk) return d;
  switch (d.header.message_id) {
    case MessageTraits<ImuIncrement>::kMessageId: detail::decode_into<ImuIncrement>(f, d); break;
    case MessageTraits<SystemStatus>::kMessageId: detail::decode_into<SystemStatus>(f, d); break;
    case MessageTraits<NavSolution>::kMessageId: detail::decode_into<NavSolution>(f, d); break;
    case MessageTraits<CompassYaw>::kMessageId: detail::decode_into<CompassYaw>(f, d); break;
    case MessageTraits<Inclinometers>::kMessageId: detail::decode_into<Inclinometers>(f, d); break;
    case MessageTraits<GpsFix>::kMessageId: detail::decode_into<GpsFix>(f, d); break;
    case MessageTraits<AccelerometerVector>::kMessageId: detail::decode_into<AccelerometerVector>(f, d); break;
    case MessageTraits<MagnetometerVector>::kMessageId: detail::decode_into<MagnetometerVector>(f, d); break;
    case MessageTraits<GpsAccuracy>::kMessageId: detail::decode_into<GpsAccuracy>(f, d); break;
    case MessageTraits<GpsVelocity>::kMessageId: detail::decode_into<GpsVelocity>(f, d); break;
    case MessageTraits<ImuRate>::kMessageId: detail::decode_into<ImuRate>(f, d); break;
    default: d.error = DecodeError::kUnknownMessage;
  }
  return d;
}

// Decodes and counts the outcome: the usual way to consume a stream of frames.
inline Decoded decode_counted(const Frame& f, ErrorCounts& counts) {
  Decoded d = decode_any(f);
  counts.add(d.error);
  return d;
}

}  // namespace heliest::can
