// warn and WarningCollector: the library's warnings reach the front end
// that asked, or stderr.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <thread>

#include "roughride/road/load.hpp"
#include "roughride/warnings.hpp"

namespace roughride {
namespace {

TEST(Warnings, ACollectorTakesThisThreadsWarningsAndTheInnermostWins) {
  WarningCollector outer;
  warn("one");
  {
    WarningCollector inner;
    warn("two");
    EXPECT_EQ(inner.take(), std::vector<std::string>{"two"});
    EXPECT_TRUE(inner.take().empty());
  }
  warn("three");
  EXPECT_EQ(outer.take(), (std::vector<std::string>{"one", "three"}));
}

TEST(Warnings, AnotherThreadsWarningsAreNotCollectedHere) {
  WarningCollector here;
  testing::internal::CaptureStderr();
  std::thread([] { warn("elsewhere"); }).join();
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "roughride: warning: elsewhere\n");
  EXPECT_TRUE(here.take().empty());
}

TEST(Warnings, AReadersAssumptionIsAWarningNotAPrint) {
  const std::string path = testing::TempDir() + "roughride_irregular.csv";
  std::ofstream(path) << "x,z\n0,0\n0.1,0.01\n0.25,0.02\n0.3,0\n0.4,0.01\n";
  WarningCollector collected;
  testing::internal::CaptureStderr();
  const RoadProfile road = load_road(path, RoadLoadOptions{});
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  const std::vector<std::string> w = collected.take();
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("irregular spacing"), std::string::npos) << w[0];
  EXPECT_EQ(road.samples(), 5u);
}

}  // namespace
}  // namespace roughride
