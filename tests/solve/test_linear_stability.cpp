// An unstable linearisation is refused by the frequency domain, named by
// its growing mode; the static checks tell a negative stiffness and a
// stiffness that drowns the others in rounding from a missing support.
#include <gtest/gtest.h>

#include <string>

#include "input_error_util.hpp"
#include "roughride/error.hpp"
#include "roughride/model/builtin.hpp"
#include "roughride/model/model.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/solve/linearize.hpp"
#include "roughride/solve/modal.hpp"
#include "roughride/solve/spectral.hpp"

using namespace roughride;
using test::expect_input_error;

namespace {
// The quarter car with its damper replaced by a force–velocity curve of
// slope −1000 N·s/m: the suspension feeds energy in.
Model negative_damper() {
  std::string text = find_builtin_model("quarter-car")->text;
  const std::string susp = text.substr(text.find("  susp: {"), text.find('\n', text.find("  susp: {")) - text.find("  susp: {"));
  text.replace(text.find(susp), susp.size(),
               "  susp: {type: spring, from: body_mount, to: wheel_centre, axis: z, stiffness: ks}\n"
               "  dmp: {type: curve, from: body_mount, to: wheel_centre, axis: z, force_velocity: [[-1, 1000], [1, -1000]]}");
  text.replace(text.find("  susp.velocity:"), text.find('\n', text.find("  susp.velocity:")) - text.find("  susp.velocity:") + 1, "");
  return compile_model(parse_model(text, "negative-damper.yaml"));
}
}  // namespace

TEST(LinearStability, ANegativeDamperIsRefusedByTheFrequencyDomainAndNamed) {
  const Model m = negative_damper();
  // The modes show the growth (negative damping ratios) and say so.
  const ModalResult modes = modal_analysis(m);
  ASSERT_EQ(modes.modes.size(), 2u);
  for (const Mode& mode : modes.modes) EXPECT_LT(mode.damping_ratio, 0.0);
  const auto notes = modal_notes(modes);
  ASSERT_FALSE(notes.empty());
  EXPECT_NE(notes.front().find("grow"), std::string::npos) << notes.front();
  // spectral and FRF refuse, naming the file, the growing mode and its coordinate.
  SpectralOptions o;
  o.speed = 60 / 3.6;
  RoadInput road;
  road.psd = parse_psd_spec("iso8608:C");
  const InputError s = expect_input_error([&] { spectral_analysis(m, road, o); });
  EXPECT_EQ(s.file(), "negative-damper.yaml");
  EXPECT_NE(s.detail().find("unstable"), std::string::npos) << s.what();
  EXPECT_NE(s.detail().find("wheel.z"), std::string::npos) << s.what();
  EXPECT_NE(s.detail().find("damping ratio -0.21"), std::string::npos) << s.what();
  const InputError f = expect_input_error([&] { channel_frf(m, 0, 0, o.speed, 1.0, 20.0, 50); });
  EXPECT_NE(f.detail().find("unstable"), std::string::npos) << f.what();
}

TEST(LinearStability, AStableModelPassesAndRigidModesAreNotInstabilities) {
  for (const char* name : {"quarter-car", "truck-trailer-9dof", "tractor-semitrailer", "skidder"}) {
    const Model m = load_model(name);
    EXPECT_NO_THROW(check_linear_stability(linearize(m, 20.0), &m, "test")) << name;
  }
}

TEST(LinearStability, AHugeStiffnessIsNotCalledAMissingSupport) {
  std::string text = find_builtin_model("quarter-car")->text;
  const ParameterOverrides huge = {{"ks", 1e308}};
  const InputError e = expect_input_error([&] { compile_model(parse_model(text, "q.yaml", huge)); });
  EXPECT_EQ(e.detail().find("no support"), std::string::npos) << e.what();
  EXPECT_NE(e.detail().find("ten orders of magnitude"), std::string::npos) << e.what();
  // A falling force–deflection curve is a negative stiffness, said so.
  const std::string susp = text.substr(text.find("  susp: {"), text.find('\n', text.find("  susp: {")) - text.find("  susp: {"));
  text.replace(text.find(susp), susp.size(),
               "  susp: {type: curve, from: body_mount, to: wheel_centre, axis: z, "
               "force_deflection: [[-1, 20000], [1, -20000]], force_velocity: [[-1, -1000], [1, 1000]]}");
  const InputError n = expect_input_error([&] { compile_model(parse_model(text, "falling.yaml")); });
  EXPECT_EQ(n.detail().find("no support"), std::string::npos) << n.what();
  EXPECT_NE(n.detail().find("negative"), std::string::npos) << n.what();
}
