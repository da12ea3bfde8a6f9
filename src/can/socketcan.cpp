#include "can/socketcan.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <cstring>
#include <utility>

namespace heliest::io {
namespace {

static_assert(can::kEffFlag == CAN_EFF_FLAG && can::kRtrFlag == CAN_RTR_FLAG &&
              can::kErrFlag == CAN_ERR_FLAG, "codec flag bits must match SocketCAN's canid_t");
static_assert(can::kFdBrs == CANFD_BRS && can::kFdEsi == CANFD_ESI, "FD flag bits");
#ifdef CANFD_FDF
static_assert(can::kFdFdf == CANFD_FDF, "FD frame flag");
#endif

std::int64_t now_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

std::string errno_text(int err) { return std::string(std::strerror(err)); }

constexpr std::uint32_t kClassBits[kErrorClasses] = {
    CAN_ERR_TX_TIMEOUT, CAN_ERR_LOSTARB, CAN_ERR_CRTL, CAN_ERR_PROT, CAN_ERR_TRX,
    CAN_ERR_ACK, CAN_ERR_BUSOFF, CAN_ERR_BUSERROR, CAN_ERR_RESTARTED};

}  // namespace

const char* to_string(ErrorClass c) {
  switch (c) {
    case ErrorClass::kTxTimeout: return "tx-timeout";
    case ErrorClass::kLostArbitration: return "lost-arbitration";
    case ErrorClass::kController: return "controller";
    case ErrorClass::kProtocol: return "protocol";
    case ErrorClass::kTransceiver: return "transceiver";
    case ErrorClass::kNoAck: return "no-ack";
    case ErrorClass::kBusOff: return "bus-off";
    case ErrorClass::kBusError: return "bus-error";
    case ErrorClass::kRestarted: return "restarted";
    case ErrorClass::kCount: break;
  }
  return "?";
}

void ErrorFrameCounts::add(std::uint32_t can_id) {
  ++frames;
  for (std::size_t k = 0; k < kErrorClasses; ++k)
    if (can_id & kClassBits[k]) ++by_class[k];
}

std::string explain_open_error(int err, const std::string& ifname, const char* step) {
  const std::string detail = std::string(" (") + step + ": " + errno_text(err) + ")";
  switch (err) {
    case EAFNOSUPPORT:
    case EPROTONOSUPPORT:
      return "cannot open a CAN socket: this kernel has no SocketCAN" + detail +
             ". On a Linux machine with CAN support load it with 'sudo modprobe can-raw' (and "
             "'sudo modprobe vcan' for a virtual bus). Where the kernel is built without CAN, read a "
             "candump capture instead (--log FILE), or run the SocketCAN checks in a QEMU guest: "
             "'ctest -L vcan'.";
    case ENODEV:
      return "no CAN interface named '" + ifname + "'" + detail +
             ". For a virtual bus: 'sudo modprobe vcan && sudo ip link add dev " + ifname +
             " type vcan && sudo ip link set " + ifname + " mtu 72 up'; for an adapter, 'ip link' "
             "lists the interface names.";
    case EPERM:
    case EACCES:
      return "not allowed to open a CAN socket on '" + ifname + "'" + detail + ".";
    default:
      return "cannot open CAN interface '" + ifname + "'" + detail + ".";
  }
}

CanSocket::CanSocket(CanSocket&& o) noexcept { *this = std::move(o); }

CanSocket& CanSocket::operator=(CanSocket&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = std::exchange(o.fd_, -1);
    interface_ = std::move(o.interface_);
    options_ = std::move(o.options_);
    down_ = o.down_;
    gone_ = o.gone_;
    drops_base_ = o.drops_base_;
    stats_ = o.stats_;
    last_error_ = std::move(o.last_error_);
  }
  return *this;
}

CanSocket::~CanSocket() { close(); }

void CanSocket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Status CanSocket::open(const std::string& ifname, const SocketOptions& options) {
  close();
  interface_ = ifname;
  options_ = options;
  down_ = gone_ = false;
  drops_base_ = 0;
  stats_ = {};
  if (ifname.empty() || ifname.size() >= IFNAMSIZ)
    return {false, EINVAL, "CAN interface name '" + ifname + "' is empty or longer than 15 characters"};
  return bind_socket();
}

Status CanSocket::bind_socket() {
  close();
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int e = errno;
    return {false, e, explain_open_error(e, interface_, "socket(PF_CAN, SOCK_RAW, CAN_RAW)")};
  }
  auto bail = [&](int e, const std::string& msg) {
    ::close(fd);
    return Status{false, e, msg};
  };
  const int on = 1;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0)
    return bail(errno, "this kernel's CAN_RAW has no CAN FD support (CAN_RAW_FD_FRAMES: " +
                           errno_text(errno) + "); heliest's frames need CAN FD (Linux 3.6 or later)");

  std::vector<can_filter> filters;
  for (const Filter& f : options_.filters) filters.push_back({f.id, f.mask});
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.empty() ? nullptr : filters.data(),
                 static_cast<socklen_t>(filters.size() * sizeof(can_filter))) < 0)
    return bail(errno, "cannot set the kernel ID filters (CAN_RAW_FILTER: " + errno_text(errno) + ")");
  const can_err_mask_t err_mask = options_.error_frames ? CAN_ERR_MASK : 0;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0)
    return bail(errno, "cannot enable error frames (CAN_RAW_ERR_FILTER: " + errno_text(errno) + ")");
  if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) < 0)
    return bail(errno, "cannot enable kernel receive timestamps (SO_TIMESTAMPNS: " + errno_text(errno) + ")");
  if (setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) < 0)
    return bail(errno, "cannot enable the kernel drop counter (SO_RXQ_OVFL: " + errno_text(errno) + ")");
  if (options_.receive_buffer_bytes > 0 &&
      setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &options_.receive_buffer_bytes,
                 sizeof options_.receive_buffer_bytes) < 0)
    return bail(errno, "cannot set the receive buffer (SO_RCVBUF: " + errno_text(errno) + ")");

  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface_.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) return bail(errno, explain_open_error(errno, interface_, "SIOCGIFINDEX"));
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    const int e = errno;
    if (e == ENODEV)
      return bail(e, "'" + interface_ + "' is not a CAN interface (bind: " + errno_text(e) +
                         "); 'ip -details link show " + interface_ + "' shows its type");
    return bail(e, explain_open_error(e, interface_, "bind"));
  }
  // heliest's messages need CAN FD: the interface's MTU must be CANFD_MTU (72).
  if (ioctl(fd, SIOCGIFMTU, &ifr) == 0 && ifr.ifr_mtu < static_cast<int>(CANFD_MTU))
    return bail(EPROTONOSUPPORT,
                "'" + interface_ + "' carries only classic CAN (MTU " + std::to_string(ifr.ifr_mtu) +
                    "); heliest's frames need CAN FD: 'sudo ip link set " + interface_ +
                    " mtu 72' for vcan, or 'sudo ip link set " + interface_ +
                    " type can bitrate 1000000 dbitrate 4000000 fd on' for an adapter");
  fd_ = fd;
  return {};
}

bool CanSocket::interface_up() const {
  if (fd_ < 0) return false;
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface_.c_str(), IFNAMSIZ - 1);
  return ioctl(fd_, SIOCGIFFLAGS, &ifr) == 0 && (ifr.ifr_flags & IFF_UP);
}

ReadStatus CanSocket::fail(const std::string& what) {
  last_error_ = what;
  return ReadStatus::kFailed;
}

ReadStatus CanSocket::receive(Received& out, int timeout_ms) {
  if (fd_ < 0 && !gone_) return fail("receive on a CAN socket that is not open");
  const std::int64_t deadline = now_ns(CLOCK_MONOTONIC) + std::int64_t{timeout_ms} * 1000000;
  auto remaining_ms = [&] {
    const std::int64_t r = (deadline - now_ns(CLOCK_MONOTONIC) + 999999) / 1000000;
    return r > 0 ? static_cast<int>(r) : 0;
  };
  constexpr int kStateCheckMs = 10;  // how often a down or missing interface is looked at again
  for (;;) {
    if (gone_) {  // unregistered: rebind once an interface of that name exists again
      if (if_nametoindex(interface_.c_str()) != 0 && bind_socket().ok) {
        gone_ = false;
        down_ = !interface_up();
        if (!down_) ++stats_.resumed;
      } else {
        const int left = remaining_ms();
        if (left == 0) return ReadStatus::kInterfaceDown;
        poll(nullptr, 0, std::min(left, kStateCheckMs));
        continue;
      }
    }
    if (down_ && interface_up()) {
      down_ = false;
      ++stats_.resumed;
    }
    // While down, frames queued before it went down are still read; the interface state is looked
    // at again every kStateCheckMs.
    const int left = remaining_ms();
    pollfd p{fd_, POLLIN, 0};
    const int n = poll(&p, 1, down_ ? std::min(left, kStateCheckMs) : left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("poll on " + interface_ + ": " + errno_text(errno));
    }
    if (n == 0) {
      if (down_ && left > 0) continue;
      return down_ ? ReadStatus::kInterfaceDown : ReadStatus::kTimeout;
    }

    canfd_frame cf{};
    iovec iov{&cf, sizeof cf};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t got = recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (got < 0) {
      const int e = errno;
      if (e == EAGAIN || e == EWOULDBLOCK || e == EINTR) continue;
      if (e == ENETDOWN) {  // the kernel reports this once when the interface goes down
        if (!down_) ++stats_.down_events;
        down_ = true;
        continue;
      }
      if (e == ENODEV) {  // the interface was removed: our binding is gone
        ++stats_.down_events;
        gone_ = true;
        drops_base_ = stats_.kernel_drops;
        close();
        continue;
      }
      return fail("reading " + interface_ + ": " + errno_text(e));
    }
    if (got != static_cast<ssize_t>(CAN_MTU) && got != static_cast<ssize_t>(CANFD_MTU))
      return fail("reading " + interface_ + ": unexpected frame size " + std::to_string(got));

    out.kernel_time_ns = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts;
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        out.kernel_time_ns = static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        stats_.kernel_drops = drops_base_ + drops;  // the kernel's count is per socket
      }
    }
    can::Frame& f = out.frame;
    f.id = cf.can_id;
    f.fd = got == static_cast<ssize_t>(CANFD_MTU);
    f.len = cf.len > (f.fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN) ? (f.fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN) : cf.len;
    f.fd_flags = f.fd ? static_cast<std::uint8_t>(cf.flags & (CANFD_BRS | CANFD_ESI)) : 0;
    std::memcpy(f.data, cf.data, f.len);
    if (f.id & CAN_ERR_FLAG) {
      stats_.errors.add(f.id);
      return ReadStatus::kErrorFrame;
    }
    ++stats_.frames;
    return ReadStatus::kFrame;
  }
}

Status CanSocket::send(const can::Frame& frame, int timeout_ms) {
  if (fd_ < 0) return {false, EBADF, "send on a CAN socket that is not open"};
  const int max = frame.fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
  if (frame.len > max || (frame.fd && !can::is_valid_fd_len(frame.len)))
    return {false, EINVAL, "frame length " + std::to_string(frame.len) + " is not valid for " +
                               (frame.fd ? "CAN FD" : "classic CAN")};
  canfd_frame cf{};
  cf.can_id = frame.id;
  cf.len = frame.len;
  cf.flags = frame.fd ? frame.fd_flags : 0;
  std::memcpy(cf.data, frame.data, frame.len);
  const std::size_t size = frame.fd ? CANFD_MTU : CAN_MTU;
  const std::int64_t deadline = now_ns(CLOCK_MONOTONIC) + std::int64_t{timeout_ms} * 1000000;
  bool stale_down_retried = false;
  for (;;) {
    const ssize_t n = ::write(fd_, &cf, size);
    if (n == static_cast<ssize_t>(size)) {
      ++stats_.sent;
      return {};
    }
    const int e = n < 0 ? errno : EIO;
    // A socket keeps the ENETDOWN of an earlier outage until some call collects it: if the
    // interface is up again, that error is stale and the write is simply repeated.
    if (e == ENETDOWN && !stale_down_retried && interface_up()) {
      stale_down_retried = true;
      continue;
    }
    const std::int64_t left_ns = deadline - now_ns(CLOCK_MONOTONIC);
    if ((e == EAGAIN || e == ENOBUFS || e == EINTR) && left_ns > 0) {
      // Queue full: wait for room (ENOBUFS gives no POLLOUT edge, so poll briefly).
      pollfd p{fd_, POLLOUT, 0};
      poll(&p, 1, static_cast<int>(std::min<std::int64_t>(left_ns / 1000000 + 1, 5)));
      continue;
    }
    ++stats_.send_failures;
    if (e == ENETDOWN)
      return {false, e, "cannot send on '" + interface_ + "': the interface is down ('sudo ip link set " +
                            interface_ + " up' brings it back)"};
    return {false, e, "cannot send on '" + interface_ + "': " + errno_text(e)};
  }
}

}  // namespace heliest::io
