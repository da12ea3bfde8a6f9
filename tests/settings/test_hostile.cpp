// Mangled settings files never crash the reader, every error it reports names a place, and a file
// it accepts is one the library accepts (ok() implies Estimator::config_status() == ok): no bad
// value gets through as a silent default. Mutations of real files, from the project's one RNG.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <sstream>

#include "heliest/estimator/estimator.hpp"
#include "heliest_support/rng.hpp"
#include "settings/settings.hpp"

namespace {

namespace hs = heliest::settings;

std::string mutate(std::string s, heliest_support::Rng& rng) {
  static const std::string alphabet = "=[]{}\"'#.,-+_e0123456789nainftrue \n\t";
  const int edits = 1 + int(rng.next() % 4);
  for (int i = 0; i < edits && !s.empty(); ++i) {
    const std::size_t at = rng.next() % s.size();
    const char c = alphabet[rng.next() % alphabet.size()];
    switch (rng.next() % 3) {
      case 0: s[at] = c; break;
      case 1: s.erase(at, 1); break;
      default: s.insert(at, 1, c); break;
    }
  }
  return s;
}

TEST(SettingsHostile, MutatedFilesNeverCrashAndNothingBadIsAccepted) {
  std::ifstream in(std::string(HELIEST_SOURCE_DIR) + "/configs/mems.toml");
  std::ostringstream mems;
  mems << in.rdbuf();
  const std::string seeds[] = {hs::write_toml(hs::Settings()), mems.str()};
  heliest_support::Rng rng(12);
  int accepted = 0, rejected = 0;
  for (const std::string& seed : seeds) {
    for (int i = 0; i < 1500; ++i) {
      const std::string text = mutate(seed, rng);
      const hs::ReadResult r = hs::read_text(text, "mutated.toml");
      if (r.ok()) {
        ++accepted;
        const auto est = std::make_unique<heliest::Estimator<double>>(r.settings.estimator);
        ASSERT_EQ(est->config_status(), heliest::Status::ok) << text;
        continue;
      }
      ++rejected;
      for (const hs::Error& e : r.errors) {
        EXPECT_FALSE(e.message.empty()) << text;
        EXPECT_EQ(e.source, "mutated.toml");
        EXPECT_GE(e.line, 0);
      }
    }
  }
  // Both outcomes occur (mutations inside comments are harmless): the test exercises both paths.
  EXPECT_GT(accepted, 100);
  EXPECT_GT(rejected, 100);
}

}  // namespace
