#pragma once
// Test-side model of the serial-line message format, written from the C-MIGITS guide's description
// (not from the codec): words are little-endian, checksums are two's complements of word sums.
#include <cstdint>
#include <vector>

#include "heliest/can/frame.hpp"

namespace heliest::test {

using can::Frame;

inline std::vector<std::uint16_t> words_of(const std::uint8_t* p, int n) {
  std::vector<std::uint16_t> w(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) w[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(p[2 * i] | p[2 * i + 1] << 8);
  return w;
}

inline std::uint16_t twos_complement_of_sum(const std::vector<std::uint16_t>& w) {
  unsigned s = 0;
  for (auto x : w) s = (s + x) & 0xFFFFU;
  return static_cast<std::uint16_t>((0x10000U - s) & 0xFFFFU);
}

// A whole message: header (sync, id, N, flags, checksum), the data words, data checksum; padded
// with zeros to `frame_len` bytes in a CAN FD frame with identifier can_id.
inline Frame build_frame(std::uint32_t can_id, std::uint16_t message_id, std::uint16_t flags,
                         const std::vector<std::uint16_t>& data, int frame_len) {
  std::vector<std::uint16_t> w = {0x81FF, message_id, static_cast<std::uint16_t>(data.size()), flags};
  w.push_back(twos_complement_of_sum(w));
  if (!data.empty()) {
    w.insert(w.end(), data.begin(), data.end());
    w.push_back(twos_complement_of_sum(data));
  }
  Frame f;
  f.id = can_id;
  f.fd = true;
  f.len = static_cast<std::uint8_t>(frame_len);
  // A message longer than a frame is cut at 64 bytes, as no frame could carry more.
  for (std::size_t i = 0; i < w.size() && 2 * i + 1 < sizeof f.data; ++i) {
    f.data[2 * i] = static_cast<std::uint8_t>(w[i] & 0xFF);
    f.data[2 * i + 1] = static_cast<std::uint8_t>(w[i] >> 8);
  }
  return f;
}

// n random words from any generator whose call gives random bits.
template <class Generator>
std::vector<std::uint16_t> random_words(Generator& rng, int n) {
  std::vector<std::uint16_t> w(static_cast<std::size_t>(n));
  for (auto& x : w) x = static_cast<std::uint16_t>(rng());
  return w;
}

// Little-endian 32-bit signed value at byte offset.
inline std::int32_t le_i32(const Frame& f, int byte) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(f.data[byte]) |
                                   static_cast<std::uint32_t>(f.data[byte + 1]) << 8 |
                                   static_cast<std::uint32_t>(f.data[byte + 2]) << 16 |
                                   static_cast<std::uint32_t>(f.data[byte + 3]) << 24);
}

// One row per message type: the facts from the guide and docs/can-frames.md.
struct MessageFacts {
  std::uint32_t can_id;
  std::uint16_t message_id;
  int data_words;
  int frame_len;
};
inline const std::vector<MessageFacts>& all_messages() {
  static const std::vector<MessageFacts> m = {
      {0x100, 3502, 16, 48}, {0x108, 4001, 8, 32}, {0x109, 4000, 6, 24},
      {0x10A, 4002, 12, 48}, {0x110, 3500, 16, 48}, {0x120, 3501, 22, 64},
      // issue 12's raw inputs: 10 + 2 x words + 2 bytes, padded to the next CAN FD length.
      {0x101, 4007, 16, 48}, {0x102, 4003, 10, 32}, {0x103, 4004, 10, 32},
      {0x106, 4005, 8, 32}, {0x107, 4006, 12, 48},
  };
  return m;
}

}  // namespace heliest::test
