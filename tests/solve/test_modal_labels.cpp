// Mode labels a reader can tell apart: the Mini Baja's rear wheel hop in
// phase and in opposition share their dominant coordinate, and are named by
// the second with its phase (the signs checked against the shapes
// themselves); a damped frequency above the undamped one is noted.
#include <gtest/gtest.h>

#include <set>

#include "roughride/solve/modal.hpp"
#include "test_util.hpp"

using namespace roughride;

TEST(ModalLabels, AlikeModesAreToldApart) {
  const Model m = load_model("mini-baja");
  const ModalResult r = modal_analysis(m);
  std::set<std::string> labels;
  for (const Mode& mode : r.modes) EXPECT_TRUE(labels.insert(mode.dominant).second) << mode.dominant;
  int rl = -1, rr = -1;
  for (std::size_t k = 0; k < m.full_dof_names.size(); ++k) {
    if (m.full_dof_names[k] == "wheel_rl.z") rl = int(k);
    if (m.full_dof_names[k] == "wheel_rr.z") rr = int(k);
  }
  ASSERT_GE(rl, 0);
  ASSERT_GE(rr, 0);
  int phased = 0;
  for (const Mode& mode : r.modes) {
    if (mode.dominant == "wheel_rl.z + wheel_rr.z") {
      EXPECT_GT(mode.shape[rl] * mode.shape[rr], 0.0);
      ++phased;
    }
    if (mode.dominant == "wheel_rl.z − wheel_rr.z") {
      EXPECT_LT(mode.shape[rl] * mode.shape[rr], 0.0);
      ++phased;
    }
  }
  EXPECT_EQ(phased, 2);
  // A model whose modes all differ keeps the plain labels.
  for (const Mode& mode : modal_analysis(load_model("quarter-car")).modes)
    EXPECT_EQ(mode.dominant.find(' '), std::string::npos);
}

TEST(ModalLabels, DampedAboveUndampedIsNoted) {
  const ModalResult r = modal_analysis(load_model("tatra-815"));
  bool above = false;
  for (const Mode& mode : r.modes) above = above || mode.damped_hz > mode.undamped_hz;
  ASSERT_TRUE(above);
  const std::vector<std::string> notes = modal_notes(r);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("mode"), std::string::npos);
  EXPECT_NE(notes[0].find("not proportional"), std::string::npos);
  EXPECT_TRUE(modal_notes(modal_analysis(load_model("quarter-car"))).empty());
}
