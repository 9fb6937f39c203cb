// IRI warnings for profiles and segments shorter than the initialisation
// length.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "roughride/road/iri.hpp"

// A profile or segment shorter than the initialisation length
// (11 m) is warned about.
TEST(Iri, ShortProfileAndSegmentsWarn) {
  roughride::RoadProfile r;
  r.source = "short.csv";
  r.dx = 0.25;
  r.track_names = {"z"};
  r.tracks = {std::vector<double>(21, 0.0)};  // 5 m
  testing::internal::CaptureStderr();
  (void)roughride::iri(r, 0);
  std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("short.csv"), std::string::npos) << err;
  EXPECT_NE(err.find("initialisation length"), std::string::npos) << err;
  r.tracks = {std::vector<double>(4021, 0.0)};  // 1005 m: a last segment of 5 m
  testing::internal::CaptureStderr();
  (void)roughride::iri(r, 0);
  (void)roughride::iri_segments(r, 0, 100.0);
  err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("last IRI segment"), std::string::npos) << err;
  testing::internal::CaptureStderr();
  (void)roughride::iri_segments(r, 0, 5.0);
  err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("segments of 5 m"), std::string::npos) << err;
}
