// Dropped and corrupted frames in heliest-sim's --capture path, end to end: the scenario's samples
// through CaptureRecorder, apply_can_faults, and back through the candump reader and the frame
// decoder. Oracle: the fault-free capture of the same run. Every frame is accounted for (lines =
// frames - dropped; decoded + rejected = lines), every corrupted one is rejected by a checksum (a
// single flipped bit changes a 16-bit two's-complement sum by +-2^k, never by 0 mod 2^16), and
// every other one decodes to the same message as in the clean capture.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "can/candump_log.hpp"
#include "heliest/can/codec.hpp"
#include "heliest_sim/capture.hpp"
#include "heliest_sim/faults.hpp"
#include "heliest_sim/scenario.hpp"

namespace heliest_sim {
namespace {

std::string capture(const ScenarioConfig& c) {
  std::ostringstream out;
  const double origin[3] = {34.0205, -118.2856, 60};
  CaptureRecorder rec(out, "can0", origin);
  const Model m;
  ScenarioRunner r(m, c);
  r.on_sample([&](const SensorSample& s) { rec.add(s); });
  EXPECT_TRUE(r.run().ok);
  return out.str();
}

std::vector<heliest::io::LogRecord> read(const std::string& log, std::uint64_t& malformed) {
  std::istringstream in(log);
  heliest::io::CandumpReader reader(in);
  std::vector<heliest::io::LogRecord> v;
  heliest::io::LogRecord r;
  while (reader.next(r)) v.push_back(r);
  malformed = reader.malformed_lines();
  return v;
}

TEST(CaptureFaults, EveryFrameAccountedForAndEveryCorruptionCaught) {
  ScenarioConfig c;
  c.duration = 3;
  const std::string clean = capture(c);
  CanFaults cf;
  cf.drop = 0.03;
  cf.corrupt = 0.05;
  cf.seed = 11;
  CanFaultCounts n;
  const std::string faulty = apply_can_faults(clean, cf, n);
  std::uint64_t bad_lines = 0, bad_clean = 0;
  const auto a = read(clean, bad_clean), b = read(faulty, bad_lines);
  EXPECT_EQ(bad_clean, 0u);
  EXPECT_EQ(bad_lines, 0u);  // corruption is in the bytes, the lines stay well formed
  ASSERT_EQ(long(a.size()), n.frames);
  ASSERT_EQ(long(b.size()), n.frames - n.dropped);
  EXPECT_GT(n.dropped, 0);
  EXPECT_GT(n.corrupted, 0);
  heliest::can::ErrorCounts counts;
  std::size_t j = 0;
  long changed = 0;
  for (const auto& r : b) {
    while (a[j].seconds != r.seconds || a[j].nanoseconds != r.nanoseconds || a[j].frame.id != r.frame.id) ++j;
    const auto d = heliest::can::decode_counted(r.frame, counts);
    const bool same = std::equal(r.frame.data, r.frame.data + r.frame.len, a[j].frame.data);
    if (!same) {
      ++changed;
      EXPECT_NE(d.error, heliest::can::DecodeError::kOk) << "a corrupted frame decoded";
    } else {
      EXPECT_EQ(d.error, heliest::can::DecodeError::kOk);
      EXPECT_EQ(d.message.index(), heliest::can::decode_any(a[j].frame).message.index());
    }
    ++j;
  }
  EXPECT_EQ(changed, n.corrupted);
  EXPECT_EQ(counts.decoded() + counts.rejected(), b.size());
  EXPECT_EQ(long(counts.rejected()), n.corrupted);
  std::printf("capture faults: %ld frames, %ld dropped, %ld corrupted, %llu rejected by the decoder "
              "(sync %llu, header checksum %llu, length %llu, data checksum %llu)\n",
              n.frames, n.dropped, n.corrupted, static_cast<unsigned long long>(counts.rejected()),
              static_cast<unsigned long long>(counts[heliest::can::DecodeError::kBadSync]),
              static_cast<unsigned long long>(counts[heliest::can::DecodeError::kBadHeaderChecksum]),
              static_cast<unsigned long long>(counts[heliest::can::DecodeError::kWrongLength]),
              static_cast<unsigned long long>(counts[heliest::can::DecodeError::kBadDataChecksum]));
}

}  // namespace
}  // namespace heliest_sim
