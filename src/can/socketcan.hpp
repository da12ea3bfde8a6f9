#pragma once
// Linux SocketCAN: a CAN_RAW socket with CAN FD frames, kernel ID filters, error frames counted by
// class, kernel receive timestamps, the kernel's drop counter (SO_RXQ_OVFL), and non-blocking reads
// with a timeout. An interface that goes down is waited for; reading resumes when it is back up.
// The same socket sends (the tests, and heliest's 3501 output).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "heliest/can/codec.hpp"
#include "heliest/can/frame.hpp"

namespace heliest::io {

// Kernel filter: a frame passes when (frame_id & mask) == (id & mask).
struct Filter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
};

struct SocketOptions {
  // Default: heliest's block 0x100-0x13F only. Empty: receive no frames (a send-only socket).
  std::vector<Filter> filters =
      std::vector<Filter>(1, Filter{can::kHeliestCanIdBase, can::kHeliestCanIdMask});
  bool error_frames = true;      // deliver error frames (all classes)
  int receive_buffer_bytes = 0;  // SO_RCVBUF; 0 keeps the kernel's default

  static SocketOptions everything() {
    SocketOptions o;
    o.filters.assign(1, Filter{0, 0});
    return o;
  }
  static SocketOptions send_only() {
    SocketOptions o;
    o.filters.clear();
    o.error_frames = false;
    return o;
  }
};

// Error-frame classes: the bits of an error frame's identifier (linux/can/error.h).
enum class ErrorClass : std::uint8_t {
  kTxTimeout, kLostArbitration, kController, kProtocol, kTransceiver, kNoAck, kBusOff, kBusError,
  kRestarted, kCount
};
inline constexpr std::size_t kErrorClasses = static_cast<std::size_t>(ErrorClass::kCount);
const char* to_string(ErrorClass c);

// Error frames tallied by class (one frame may carry several class bits).
struct ErrorFrameCounts {
  std::uint64_t frames = 0;
  std::array<std::uint64_t, kErrorClasses> by_class{};

  void add(std::uint32_t can_id);  // an error frame's identifier
  std::uint64_t of(ErrorClass c) const { return by_class[static_cast<std::size_t>(c)]; }
};

struct Received {
  can::Frame frame;
  std::int64_t kernel_time_ns = 0;  // kernel receive timestamp (CLOCK_REALTIME), 0 if none
};

enum class ReadStatus {
  kFrame,          // a data frame in `out`
  kErrorFrame,     // an error frame in `out`, already counted by class
  kTimeout,        // nothing within the timeout
  kInterfaceDown,  // the interface is down (or gone) and did not come back within the timeout
  kFailed,         // a hard error; last_error() says what
};

struct Status {
  bool ok = true;
  int error = 0;        // errno
  std::string message;  // what went wrong and what to do
};

struct SocketStats {
  std::uint64_t frames = 0;
  ErrorFrameCounts errors;
  std::uint64_t kernel_drops = 0;    // latest SO_RXQ_OVFL count: frames the kernel dropped for us
  std::uint64_t down_events = 0;     // times the interface went down (ENETDOWN)
  std::uint64_t resumed = 0;         // times reading resumed after that
  std::uint64_t sent = 0;
  std::uint64_t send_failures = 0;
};

class CanSocket {
 public:
  CanSocket() = default;
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;
  CanSocket(CanSocket&& o) noexcept;
  CanSocket& operator=(CanSocket&& o) noexcept;
  ~CanSocket();

  // Opens `interface` (e.g. "vcan0"). On failure the message says what to do about it.
  Status open(const std::string& interface, const SocketOptions& options = {});
  bool is_open() const { return fd_ >= 0; }
  void close();

  // Waits up to timeout_ms (0: just look) for a frame.
  ReadStatus receive(Received& out, int timeout_ms);

  // Sends one frame (FD when frame.fd), waiting up to timeout_ms for room in the queue.
  Status send(const can::Frame& frame, int timeout_ms = 100);

  const SocketStats& stats() const { return stats_; }
  const std::string& last_error() const { return last_error_; }
  const std::string& interface() const { return interface_; }
  int fd() const { return fd_; }

 private:
  Status bind_socket();
  bool interface_up() const;
  ReadStatus fail(const std::string& what);

  int fd_ = -1;
  std::string interface_;
  SocketOptions options_;
  bool down_ = false;  // saw ENETDOWN; waiting for IFF_UP
  bool gone_ = false;  // saw ENODEV; waiting for the interface to reappear
  SocketStats stats_;
  std::uint64_t drops_base_ = 0;  // drops counted by sockets before a rebind
  std::string last_error_;
};

// The explanation open() gives for errno `err` (exposed for tests and other front ends).
std::string explain_open_error(int err, const std::string& interface, const char* step);

}  // namespace heliest::io
