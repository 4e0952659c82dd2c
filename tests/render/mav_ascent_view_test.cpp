// Tests of the "mav_ascent" view: a fan of MAV-lite ascents over Mars (golden), determinism,
// and that the launch site and the ascent land inside the picture.
#include "render/views/mav_ascent_view.h"

#include <gtest/gtest.h>

#include <cmath>

#include "compute/mav/constants.h"
#include "compute/mav/inputs.h"
#include "compute/mav/model.h"
#include "compute/mav/study.h"
#include "compute/uq/design.h"
#include "tests/support/gl_backends.h"
#include "tests/support/golden.h"

namespace apsis::render {
namespace {

AscentTrack track(const compute::MavInputs& x, const compute::MavOptions& o) {
  compute::MavTrajectory t;
  const compute::MavOutputs out = compute::run_mav(x, o, &t);
  AscentTrack a;
  for (const auto& p : t.points) {
    a.r.push_back(p.r);
    a.phase.push_back(p.phase);
  }
  a.failed = out.status != 0;
  return a;
}

MavAscentViewInput fan(int runs) {
  const compute::MavStudy s = compute::default_mav_study();
  MavAscentViewInput in;
  const double lat = s.model.launch_latitude, R = compute::kMarsRadius;
  in.launch_site = Eigen::Vector3d(R * std::cos(lat), 0, R * std::sin(lat));
  in.planet_radius = R;
  in.nominal = track(compute::MavInputs{}, s.model);
  const Eigen::MatrixXd x = compute::map_design(compute::latin_hypercube(runs, 28, 7, 1), s.inputs);
  for (int r = 0; r < runs; ++r) {
    const Eigen::VectorXd row = x.row(r).transpose();
    in.tracks.push_back(track(compute::mav_inputs_from(row.data()), s.model));
  }
  return in;
}

class MavAscentViewBackends : public testing::TestWithParam<GlBackend> {};

TEST_P(MavAscentViewBackends, FanOverMarsGolden) {
  const MavAscentViewInput in = fan(30);
  ASSERT_GT(in.nominal.r.size(), 100u);
  // Every phase is present in the nominal ascent: burn 1, coast, burn 2.
  for (int phase : {0, 1, 2}) {
    EXPECT_NE(std::find(in.nominal.phase.begin(), in.nominal.phase.end(), phase),
              in.nominal.phase.end())
        << phase;
  }
  ViewOptions vo;
  vo.width = 900;
  vo.height = 540;
  const auto ctx = create_offscreen_context(GetParam());
  const ViewResult a = render_mav_ascent_view(*ctx, in, vo);
  const ViewResult b = render_mav_ascent_view(*ctx, in, vo);
  EXPECT_EQ(a.image.pixels, b.image.pixels);  // deterministic
  // The launch site is inside the picture.
  EXPECT_GT(a.tca_x, 0);
  EXPECT_LT(a.tca_x, vo.width);
  EXPECT_GT(a.tca_y, 0);
  EXPECT_LT(a.tca_y, vo.height);
  test::expect_golden(a.image, "render", "mav_ascent_fan", report::scene_tolerance(),
                      a.fingerprint);
}
APSIS_ALL_GL_BACKENDS(MavAscentViewBackends);

}  // namespace
}  // namespace apsis::render
