// A frame of a simulated flow against the exact answer, rather than against an earlier
// frame of the same code (tests/reference/): the inviscid Taylor-Green vortex is a steady
// solution of the Euler equations, so after 100 steps the speed at every particle should
// still be |u| = sqrt(cos^2(2 pi x) sin^2(2 pi y) + sin^2(2 pi x) cos^2(2 pi y)) at its
// position. The frame of the simulated speeds is compared with the frame of those exact
// values at the same particles, rendered the same way (as renderer_test renders analytic
// fields), so that the renderer's smoothing, the same in both, cancels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "core_fixtures.hpp"
#include "render/png_io.hpp"
#include "render/renderer.hpp"

namespace sph {
namespace {

double exact_speed(double x, double y) {
  const double k = 2.0 * testing::kPi;
  return std::hypot(std::cos(k * x) * std::sin(k * y), std::sin(k * x) * std::cos(k * y));
}

// 50 x 50 particles, h/dx 1.5, (S-15) with its background pressure subtracted (the
// shipped taylor_green's settings), 100 leapfrog steps (t = 0.075), rendered 256 x 256
// with viridis over [0, 1]. Measured over the field: mean channel difference 1.2 of 255,
// worst 6 (the flow's decay and the particles' disorder after 100 steps); bounds 3 and 15.
// The frames are left in <build>/test-output/render/ to look at.
TEST(FrameOracle, TaylorGreenSpeedFrameIsTheExactSpeedFieldsFrame) {
  testing::State s =
      testing::lattice_state(1.0, 1.0, 0.02, testing::taylor_green, 0.0, Lattice::square, 1.5);
  s.params.fluid.background_pressure = 100.0;  // c^2 rho0 / gamma
  Simulation sim(s.params, s.particles);
  for (int n = 0; n < 100; ++n)
    ASSERT_EQ(sim.step(), StepStatus::ok) << sim.divergence_reason();

  // The frame of the simulated speed, and the frame of the exact speed at the particles'
  // positions, both as custom values (the same smoothing: the difference is the physics).
  const Particles& p = sim.particles();
  std::vector<double> simulated(p.size()), exact(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    simulated[i] = std::hypot(p.vx[i], p.vy[i]);
    exact[i] = exact_speed(p.x[i], p.y[i]);
  }
  render::RenderSettings settings;
  settings.width = 256;
  settings.height = 256;
  settings.quantity = render::Quantity::custom;
  settings.colormap = "viridis";
  settings.has_range = true;
  settings.range_min = 0.0;
  settings.range_max = 1.0;
  settings.draw_colorbar = false;
  settings.draw_time = false;
  render::Renderer renderer(settings);
  render::FrameInput frame;
  frame.particles = &p;
  frame.smoothing_length = s.params.smoothing_length;
  frame.time = sim.time();
  frame.custom_values = simulated;
  const render::Image image = renderer.render(frame);
  frame.custom_values = exact;
  const render::Image answer = renderer.render(frame);
  const auto folder = std::filesystem::path(SPH_BINARY_DIR) / "test-output" / "render";
  std::filesystem::create_directories(folder);
  render::write_png(folder / "taylor_green_speed_simulated.png", image);
  render::write_png(folder / "taylor_green_speed_exact.png", answer);

  ASSERT_EQ(image.rgb.size(), answer.rgb.size());
  const render::PixelRect rect = *renderer.field_rect();
  ASSERT_GE(rect.width, 200);
  double sum = 0.0;
  int worst = 0;
  long count = 0;
  for (int py = rect.y; py < rect.y + rect.height; ++py) {
    for (int px = rect.x; px < rect.x + rect.width; ++px) {
      for (int c = 0; c < 3; ++c) {
        const int d = std::abs(int{image.pixel(px, py)[c]} - int{answer.pixel(px, py)[c]});
        worst = std::max(worst, d);
        sum += d;
        ++count;
      }
    }
  }
  const double mean = sum / static_cast<double>(count);
  EXPECT_LT(mean, 3.0);
  EXPECT_LE(worst, 15);
  RecordProperty("mean_channel_error", std::to_string(mean));
  RecordProperty("worst_channel_error", worst);
}

}  // namespace
}  // namespace sph
