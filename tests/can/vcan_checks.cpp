// Real SocketCAN checks, run where an FD-capable vcan0 is up: in the QEMU guest that
// tools/vcan/run-in-guest boots (ctest -L vcan), or natively on a machine with SocketCAN.
// heliest's sender and reader exchange frames over vcan0, can-utils read and write them, error
// frames are counted by class, the interface goes down and up, and the kernel's drop counter is read.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "can/candump_log.hpp"
#include "can/socketcan.hpp"
#include "heliest/can/codec.hpp"
#include "heliest_support/rng.hpp"

namespace heliest::io {
namespace {

constexpr const char* kIf = "vcan0";

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

void sleep_ms(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

// Starts argv with standard output to out_path (if given); returns the pid.
pid_t spawn(const std::vector<std::string>& argv, const std::string& out_path = "") {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!out_path.empty()) {
      const int fd = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  return pid;
}

// Exit status of pid, or -1 if it is still running after timeout_ms (it is then killed).
int wait_exit(pid_t pid, int timeout_ms) {
  for (int waited = 0;; waited += 10) {
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    if (waited >= timeout_ms) {
      kill(pid, SIGKILL);
      waitpid(pid, &st, 0);
      return -1;
    }
    sleep_ms(10);
  }
}

// Receivers the kernel lists for vcan0 without a filter (candump's socket lands there).
int unfiltered_receivers() {
  std::ifstream in("/proc/net/can/rcvlist_all");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line.find(" vcan0 ") != std::string::npos;  // not "(vcan0: no entry)"
  return n;
}

// Waits until a program has bound its unfiltered socket: then nothing it should log can be missed.
bool wait_for_receiver(int before, int timeout_ms = 5000) {
  for (int waited = 0; waited < timeout_ms; waited += 10) {
    if (unfiltered_receivers() > before) return true;
    sleep_ms(10);
  }
  return false;
}

std::string hex_of(const can::Frame& f) {
  static const char* d = "0123456789ABCDEF";
  std::string s;
  for (int i = 0; i < f.len; ++i) {
    s.push_back(d[f.data[i] >> 4]);
    s.push_back(d[f.data[i] & 15]);
  }
  return s;
}

bool same_frame(const can::Frame& a, const can::Frame& b) {
  return a.id == b.id && a.len == b.len && a.fd == b.fd && a.fd_flags == b.fd_flags &&
         std::equal(a.data, a.data + a.len, b.data);
}

// A varied, deterministic stream of heliest frames: every message type with random values.
std::vector<can::Frame> message_frames(int n, unsigned seed) {
  heliest_support::Rng rng(seed);
  const auto u = [&](heliest_support::Rng& g) { return g.uniform(-1, 1); };
  std::vector<can::Frame> out;
  for (int i = 0; i < n; ++i) {
    can::Frame f;
    const can::TimeTag tt{static_cast<std::int64_t>(i) << 33};
    switch (i % 6) {
      case 0: {
        can::ImuIncrement m;
        m.time_tag = tt;
        for (auto& v : m.delta_theta) v = 0.01 * u(rng);
        for (auto& v : m.delta_velocity) v = 0.1 * u(rng);
        can::encode(m, f);
        break;
      }
      case 1: { can::CompassYaw m; m.time_tag = tt; m.yaw = 3 * u(rng); can::encode(m, f); break; }
      case 2: { can::Inclinometers m; m.time_tag = tt; m.roll = u(rng); m.pitch = u(rng); can::encode(m, f); break; }
      case 3: { can::GpsFix m; m.time_tag = tt; m.latitude = 0.6 + 0.01 * u(rng); m.longitude = -2.06;
                m.altitude = 100 * u(rng); m.quality = 2; m.satellites = 9; can::encode(m, f); break; }
      case 4: { can::SystemStatus m; m.time_tag = tt; m.mode = 7; m.horizontal_error = 1 + u(rng); can::encode(m, f); break; }
      case 5: { can::NavSolution m; m.time_tag = tt; m.heading = 3 * u(rng); m.velocity_north = 5 * u(rng); can::encode(m, f); break; }
    }
    if (i % 2) f.fd_flags = can::kFdBrs;  // the bit-rate switch flag must survive every hop
    out.push_back(f);
  }
  return out;
}

class Vcan : public ::testing::Test {
 protected:
  void SetUp() override {
    const Status a = rx.open(kIf);
    ASSERT_TRUE(a.ok) << a.message;
    const Status b = tx.open(kIf, SocketOptions::send_only());
    ASSERT_TRUE(b.ok) << b.message;
  }
  CanSocket rx, tx;
};

TEST_F(Vcan, FramesFromTheSenderArriveDecodedWithKernelTimestamps) {
  const auto frames = message_frames(600, 1);
  can::Frame outside;  // not in heliest's ID block: the kernel filter must keep it away
  outside.id = 0x200;
  outside.len = 8;
  can::ErrorCounts counts;
  const std::int64_t t0 = realtime_ns();
  std::int64_t last_ts = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    ASSERT_TRUE(tx.send(frames[i]).ok);
    if (i % 10 == 0) {
      ASSERT_TRUE(tx.send(outside).ok);
    }
    Received r;
    ASSERT_EQ(rx.receive(r, 1000), ReadStatus::kFrame) << "frame " << i << ": " << rx.last_error();
    ASSERT_TRUE(same_frame(r.frame, frames[i])) << "frame " << i;
    EXPECT_EQ(can::decode_counted(r.frame, counts).error, can::DecodeError::kOk);
    EXPECT_GE(r.kernel_time_ns, t0);
    EXPECT_LE(r.kernel_time_ns, realtime_ns());
    EXPECT_GE(r.kernel_time_ns, last_ts);
    last_ts = r.kernel_time_ns;
  }
  Received r;
  EXPECT_EQ(rx.receive(r, 50), ReadStatus::kTimeout);  // the 0x200 frames never came
  EXPECT_EQ(counts.decoded(), 600U);
  EXPECT_EQ(rx.stats().frames, 600U);
  EXPECT_EQ(rx.stats().kernel_drops, 0U);
  EXPECT_EQ(tx.stats().sent, 660U);
}

TEST_F(Vcan, CandumpLogsWhatTheSenderSends) {
  const auto frames = message_frames(24, 2);
  const int before = unfiltered_receivers();
  const pid_t pid = spawn({"candump", "-L", "-n", std::to_string(frames.size()), kIf}, "candump.log");
  ASSERT_TRUE(wait_for_receiver(before)) << "candump did not open vcan0";
  for (const auto& f : frames) ASSERT_TRUE(tx.send(f).ok);
  ASSERT_EQ(wait_exit(pid, 5000), 0) << "candump did not log all frames";
  std::ifstream in("candump.log");
  CandumpReader reader(in);
  LogRecord rec;
  std::size_t k = 0;
  while (reader.next(rec)) {
    ASSERT_LT(k, frames.size());
    EXPECT_EQ(rec.interface, kIf);
    EXPECT_TRUE(same_frame(rec.frame, frames[k])) << "line " << reader.lines();
    EXPECT_EQ(can::decode_any(rec.frame).error, can::DecodeError::kOk);
    ++k;
  }
  EXPECT_EQ(k, frames.size());
  EXPECT_EQ(reader.malformed_lines(), 0U) << (reader.errors().empty() ? "" : reader.errors()[0].message);
}

TEST_F(Vcan, CanplayerReplaysTheWritersLogWithItsTiming) {
  const auto frames = message_frames(30, 3);
  {
    std::ofstream out("replay.log");
    CandumpWriter w(out);
    for (std::size_t i = 0; i < frames.size(); ++i)
      w.write(1700000000LL * 1000000000 + static_cast<std::int64_t>(i) * 2000000, "can0", frames[i]);
  }
  const pid_t pid = spawn({"canplayer", "-I", "replay.log", "vcan0=can0"});
  std::vector<std::int64_t> ts;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    Received r;
    ASSERT_EQ(rx.receive(r, 3000), ReadStatus::kFrame) << "frame " << i;
    EXPECT_TRUE(same_frame(r.frame, frames[i])) << "frame " << i;
    ts.push_back(r.kernel_time_ns);
  }
  EXPECT_EQ(wait_exit(pid, 3000), 0);
  // canplayer follows the log's 2 ms spacing (58 ms in all). Its first frame may leave late, so
  // only half of that is required: a player ignoring the timestamps would take about 1 ms.
  EXPECT_GE(ts.back() - ts.front(), 29000000);
}

TEST_F(Vcan, CansendFramesAreDecodedByTheReader) {
  can::CompassYaw yaw;
  yaw.time_tag = can::TimeTag{0x123456789ALL};
  yaw.yaw = -1.25;
  can::Frame f;
  ASSERT_EQ(can::encode(yaw, f), can::EncodeStatus::kOk);
  const std::string arg = "109##0" + hex_of(f);
  ASSERT_EQ(wait_exit(spawn({"cansend", kIf, arg}), 3000), 0) << arg;
  Received r;
  ASSERT_EQ(rx.receive(r, 2000), ReadStatus::kFrame);
  can::CompassYaw back;
  ASSERT_EQ(can::decode(r.frame, back), can::DecodeError::kOk);
  EXPECT_EQ(back.time_tag, yaw.time_tag);
  EXPECT_NEAR(back.yaw, -1.25, 1.5e-9);
}

TEST_F(Vcan, ErrorFramesAreCountedByClass) {
  CanSocket quiet;  // error frames off: must see none
  SocketOptions no_errors;
  no_errors.error_frames = false;
  ASSERT_TRUE(quiet.open(kIf, no_errors).ok);

  auto error_frame = [](std::uint32_t classes) {
    can::Frame f;
    f.id = can::kErrFlag | classes;
    f.len = 8;
    return f;
  };
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(tx.send(error_frame(CAN_ERR_BUSOFF)).ok);
  for (int i = 0; i < 2; ++i) ASSERT_TRUE(tx.send(error_frame(CAN_ERR_CRTL)).ok);
  ASSERT_TRUE(tx.send(error_frame(CAN_ERR_PROT | CAN_ERR_BUSERROR)).ok);
  // And one from can-utils: a controller problem (error passive).
  ASSERT_EQ(wait_exit(spawn({"cansend", kIf, "20000004#0020000000000000"}), 3000), 0);

  int errors = 0;
  Received r;
  for (;;) {
    const ReadStatus s = rx.receive(r, 300);
    if (s == ReadStatus::kTimeout) break;
    ASSERT_EQ(s, ReadStatus::kErrorFrame) << rx.last_error();
    ++errors;
  }
  EXPECT_EQ(errors, 7);
  const SocketStats& st = rx.stats();
  EXPECT_EQ(st.errors.frames, 7U);
  EXPECT_EQ(st.errors.of(ErrorClass::kBusOff), 3U);
  EXPECT_EQ(st.errors.of(ErrorClass::kController), 3U);
  EXPECT_EQ(st.errors.of(ErrorClass::kProtocol), 1U);
  EXPECT_EQ(st.errors.of(ErrorClass::kBusError), 1U);
  EXPECT_EQ(st.errors.of(ErrorClass::kNoAck), 0U);
  EXPECT_EQ(st.frames, 0U);
  EXPECT_EQ(quiet.receive(r, 0), ReadStatus::kTimeout);
  EXPECT_EQ(quiet.stats().errors.frames, 0U);
}

TEST_F(Vcan, InterfaceDownIsReportedAndReadingResumesWhenItIsUp) {
  const auto frames = message_frames(2, 4);
  ASSERT_EQ(std::system("ip link set vcan0 down"), 0);
  Received r;
  EXPECT_EQ(rx.receive(r, 100), ReadStatus::kInterfaceDown);
  EXPECT_EQ(rx.stats().down_events, 1U);
  const Status st = tx.send(frames[0]);
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.error, ENETDOWN);
  EXPECT_NE(st.message.find("is down"), std::string::npos) << st.message;
  ASSERT_EQ(std::system("ip link set vcan0 up"), 0);
  ASSERT_TRUE(tx.send(frames[1]).ok);
  ASSERT_EQ(rx.receive(r, 1000), ReadStatus::kFrame) << rx.last_error();
  EXPECT_TRUE(same_frame(r.frame, frames[1]));
  EXPECT_EQ(rx.stats().resumed, 1U);
}

TEST_F(Vcan, AReaderWaitingThroughDownAndUpGetsTheNextFrame) {
  const auto frames = message_frames(1, 5);
  ReadStatus got = ReadStatus::kFailed;
  Received r;
  std::thread reader([&] { got = rx.receive(r, 5000); });  // one call spans the outage
  sleep_ms(100);
  ASSERT_EQ(std::system("ip link set vcan0 down"), 0);
  sleep_ms(200);
  ASSERT_EQ(std::system("ip link set vcan0 up"), 0);
  sleep_ms(100);
  const Status sent = tx.send(frames[0]);
  reader.join();
  ASSERT_TRUE(sent.ok) << sent.message;
  ASSERT_EQ(got, ReadStatus::kFrame) << rx.last_error();
  EXPECT_TRUE(same_frame(r.frame, frames[0]));
  EXPECT_EQ(rx.stats().down_events, 1U);
  EXPECT_EQ(rx.stats().resumed, 1U);
}

TEST(VcanRecreated, AReaderRebindsWhenItsInterfaceIsDeletedAndAddedAgain) {
  ASSERT_EQ(std::system("ip link add dev vcan2 type vcan && ip link set vcan2 mtu 72 up"), 0);
  CanSocket rx, tx;
  ASSERT_TRUE(rx.open("vcan2").ok);
  ASSERT_EQ(std::system("ip link del dev vcan2"), 0);
  Received r;
  EXPECT_EQ(rx.receive(r, 100), ReadStatus::kInterfaceDown);
  ASSERT_EQ(std::system("ip link add dev vcan2 type vcan && ip link set vcan2 mtu 72 up"), 0);
  ASSERT_TRUE(tx.open("vcan2", SocketOptions::send_only()).ok);
  const auto frames = message_frames(1, 6);
  // The reader rebinds on its next call; a frame sent after that arrives.
  EXPECT_EQ(rx.receive(r, 100), ReadStatus::kTimeout);
  ASSERT_TRUE(tx.send(frames[0]).ok);
  ASSERT_EQ(rx.receive(r, 1000), ReadStatus::kFrame) << rx.last_error();
  EXPECT_TRUE(same_frame(r.frame, frames[0]));
  EXPECT_GE(rx.stats().resumed, 1U);
  std::system("ip link del dev vcan2");
}

TEST(VcanDrops, TheKernelDropCounterAccountsForEveryFrameNotRead) {
  SocketOptions small;
  small.receive_buffer_bytes = 1;  // the kernel raises this to its minimum: a few frames
  CanSocket rx, tx;
  ASSERT_TRUE(rx.open(kIf, small).ok);
  ASSERT_TRUE(tx.open(kIf, SocketOptions::send_only()).ok);
  const auto frames = message_frames(500, 7);
  for (const auto& f : frames) ASSERT_TRUE(tx.send(f).ok);  // nobody reads meanwhile
  Received r;
  std::uint64_t received = 0;
  while (rx.receive(r, 50) == ReadStatus::kFrame) ++received;
  // The count rides on each queued frame, so one more frame brings the final figure.
  ASSERT_TRUE(tx.send(frames[0]).ok);
  ASSERT_EQ(rx.receive(r, 1000), ReadStatus::kFrame);
  EXPECT_GT(received, 0U);
  EXPECT_LT(received, 500U);
  EXPECT_EQ(rx.stats().kernel_drops, 500U - received);
}

TEST(VcanPoll, ReceiveWithATimeoutReturnsWithoutAFrame) {
  CanSocket rx;
  ASSERT_TRUE(rx.open(kIf).ok);
  Received r;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(rx.receive(r, 80), ReadStatus::kTimeout);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(80));
  EXPECT_EQ(rx.receive(r, 0), ReadStatus::kTimeout);
}

TEST(VcanOpen, MissingNonCanAndClassicOnlyInterfacesGetClearMessages) {
  CanSocket s;
  Status st = s.open("vcan9");
  EXPECT_EQ(st.error, ENODEV);
  EXPECT_NE(st.message.find("no CAN interface named 'vcan9'"), std::string::npos) << st.message;
  st = s.open("lo");
  EXPECT_FALSE(st.ok);
  EXPECT_NE(st.message.find("'lo' is not a CAN interface"), std::string::npos) << st.message;
  ASSERT_EQ(std::system("ip link add dev vcan1 type vcan && ip link set vcan1 mtu 16 up"), 0);
  st = s.open("vcan1");
  EXPECT_FALSE(st.ok);
  EXPECT_NE(st.message.find("only classic CAN"), std::string::npos) << st.message;
  EXPECT_NE(st.message.find("mtu 72"), std::string::npos) << st.message;
  std::system("ip link del dev vcan1");
}

}  // namespace
}  // namespace heliest::io
