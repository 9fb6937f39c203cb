// IriStream: the golden car fed one elevation at a time gives the numbers of
// iri_segments() and iri() on the whole series, for grids finer and coarser
// than the 250 mm base and for series shorter than the 11 m start.
#include <gtest/gtest.h>

#include <cmath>

#include "roughride/road/iri.hpp"
#include "roughride/road/load.hpp"

namespace roughride {
namespace {

TEST(IriStream, EqualsTheWholeSeriesIri) {
  for (double dx : {0.05, 0.1, 0.25, 0.3}) {
    RoadLoadOptions o;
    o.length = 530;
    o.dx = dx;
    o.seed = 4;
    const RoadProfile road = load_road("iso8608:C", o);
    const auto& z = road.tracks[0];
    const auto whole = iri_segments(z, dx, 100.0, 2.0);
    IriStream s(dx, 100.0, 2.0);
    for (double v : z) s.push(v);
    const auto streamed = s.finish();
    ASSERT_EQ(whole.size(), streamed.size()) << dx;
    for (std::size_t i = 0; i < whole.size(); ++i) {
      EXPECT_NEAR(whole[i].iri, streamed[i].iri, 1e-12) << dx << " " << i;
      EXPECT_DOUBLE_EQ(whole[i].start_m, streamed[i].start_m);
      EXPECT_DOUBLE_EQ(whole[i].end_m, streamed[i].end_m);
    }
    EXPECT_NEAR(s.total(), iri(z, dx), 1e-12);
  }
  // Shorter than the initialisation length: started from what there is.
  const std::vector<double> shortz = {0, 0.001, -0.002, 0.003, 0.0, 0.001, 0.002, -0.001};
  IriStream s(0.25, 0);
  for (double v : shortz) s.push(v);
  s.finish();
  EXPECT_NEAR(s.total(), iri(shortz, 0.25), 1e-12);
}

}  // namespace
}  // namespace roughride
