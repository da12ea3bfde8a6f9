// SocketCAN on the machine the tests run on. These machines' kernels have no CAN, so opening a socket
// must fail with EAFNOSUPPORT and a message saying what to do; where the kernel has SocketCAN, a
// missing interface must get its own clear message instead. (Real traffic: the vcan checks.)
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>

#include "can/socketcan.hpp"

#ifndef PF_CAN
#define PF_CAN 29
#endif

namespace heliest::io {
namespace {

// Independent probe: does this kernel give out CAN sockets at all?
int probe_can_socket() {
  const int fd = ::socket(PF_CAN, SOCK_RAW, 1 /* CAN_RAW */);
  if (fd >= 0) {
    ::close(fd);
    return 0;
  }
  return errno;
}

TEST(SocketCanNative, OpenFailsWithAMessageThatSaysWhatToDo) {
  const int probe = probe_can_socket();
  CanSocket s;
  const Status st = s.open("heliestnone0");
  ASSERT_FALSE(st.ok);
  EXPECT_FALSE(s.is_open());
  if (probe == EAFNOSUPPORT || probe == EPROTONOSUPPORT) {
    EXPECT_EQ(st.error, probe);
    EXPECT_NE(st.message.find("this kernel has no SocketCAN"), std::string::npos) << st.message;
    EXPECT_NE(st.message.find("modprobe can-raw"), std::string::npos) << st.message;
    EXPECT_NE(st.message.find("ctest -L vcan"), std::string::npos) << st.message;
    EXPECT_NE(st.message.find("--log"), std::string::npos) << st.message;
  } else {
    ASSERT_EQ(probe, 0) << "unexpected errno from socket(PF_CAN): " << probe;
    EXPECT_EQ(st.error, ENODEV);
    EXPECT_NE(st.message.find("no CAN interface named 'heliestnone0'"), std::string::npos) << st.message;
    EXPECT_NE(st.message.find("ip link add dev heliestnone0 type vcan"), std::string::npos);
  }
}

TEST(SocketCanNative, BadInterfaceNamesAreRefusedBeforeAnySocket) {
  CanSocket s;
  EXPECT_EQ(s.open("").error, EINVAL);
  EXPECT_EQ(s.open("a-name-of-sixteen").error, EINVAL);
}

TEST(SocketCanNative, UnopenedSocketReportsInsteadOfCrashing) {
  CanSocket s;
  Received r;
  EXPECT_EQ(s.receive(r, 0), ReadStatus::kFailed);
  EXPECT_NE(s.last_error().find("not open"), std::string::npos);
  EXPECT_FALSE(s.send(can::Frame{}).ok);
}

TEST(SocketCanNative, ExplanationsNameTheInterfaceAndTheStep) {
  const std::string m = explain_open_error(ENODEV, "can7", "SIOCGIFINDEX");
  EXPECT_NE(m.find("'can7'"), std::string::npos);
  EXPECT_NE(m.find("SIOCGIFINDEX"), std::string::npos);
  EXPECT_NE(m.find("No such device"), std::string::npos);
}

}  // namespace
}  // namespace heliest::io
