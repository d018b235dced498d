// Density diffusion in the continuity equation (DiffusionParams): the delta-SPH term of
// Molteni & Colagrossi (2009), with Antuono et al.'s (2010) gradient correction or
// Fourtakas et al.'s (2019) hydrostatic form. The term D_i is read as the difference of
// d rho/dt with the diffusion on and off on the same state.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "core_fixtures.hpp"
#include "sph/forces.hpp"
#include "sph/neighbor_grid.hpp"

namespace sph {
namespace {

constexpr double kDelta = 0.1;

struct Rates {
  std::vector<double> rate;  ///< d rho/dt in the cell order of `state`
  double heating = 0.0;
};

/// The continuity model of `s` with diffusion `form`.
ForceModel continuity_model(const testing::State& s, DensityDiffusion form, KernelKind kind) {
  const double h = s.params.smoothing_length;
  FluidParams fluid = s.params.fluid;
  fluid.density = DensityMethod::continuity;
  DiffusionParams diffusion;
  diffusion.form = form;
  diffusion.delta = kDelta;
  return {s.params.domain,
          Kernel(kind, h),
          EquationOfStateModel(fluid),
          fluid.viscosity,
          fluid.sound_speed,
          DensityMethod::continuity,
          1,
          {},
          fluid.gravity_x,
          fluid.gravity_y,
          diffusion,
          fluid.rest_density};
}

/// d rho/dt and the heating rate of one continuity evaluation of `s` (sorted into cell
/// order on the first call), with diffusion `form` (none: off).
Rates evaluate(testing::State& s, DensityDiffusion form,
               KernelKind kind = KernelKind::cubic_spline) {
  const double h = s.params.smoothing_length;
  const ForceModel model = continuity_model(s, form, kind);
  NeighborGrid grid(s.params.domain, 2.0 * h);
  testing::sort_by_cell(s.particles, grid);
  Particles p = s.particles;
  ForceEvaluator evaluator(model);
  Rates out;
  out.heating = evaluator.evaluate(p, grid);
  out.rate = p.density_rate;
  return out;
}

/// D_i: the diffusion's part of d rho_i/dt.
std::vector<double> diffusion_of(testing::State& s, DensityDiffusion form,
                                 KernelKind kind = KernelKind::cubic_spline) {
  const Rates off = evaluate(s, DensityDiffusion::none, kind);
  const Rates on = evaluate(s, form, kind);
  std::vector<double> d(off.rate.size());
  for (std::size_t i = 0; i < d.size(); ++i)
    d[i] = on.rate[i] - off.rate[i];
  return d;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (const double x : v)
    m = std::max(m, std::abs(x));
  return m;
}

/// A jittered hex lattice in the periodic unit box, moving, with densities that differ by
/// up to 2 % from particle to particle and masses that differ by up to 20 % when `unequal`.
testing::State noisy_state(bool unequal) {
  testing::State s =
      testing::lattice_state(1.0, 1.0, 0.05, testing::several_modes, 0.2, Lattice::hex, 1.5);
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const auto k = static_cast<double>(i);
    s.particles.density[i] = 1.0 + 0.02 * std::sin(5.3 * k);
    if (unequal) s.particles.mass[i] *= 1.0 + 0.2 * std::cos(3.1 * k);
  }
  return s;
}

constexpr DensityDiffusion kForms[] = {DensityDiffusion::molteni, DensityDiffusion::antuono,
                                       DensityDiffusion::fourtakas};
constexpr KernelKind kKernels[] = {KernelKind::cubic_spline, KernelKind::wendland_c2,
                                   KernelKind::wendland_c4};

// A uniform density is a fixed point: at rest with rho = rho0 everywhere, d rho/dt is zero
// with every form and kernel (rho_j - rho_i = 0 and the gradients vanish exactly).
TEST(DensityDiffusion, UniformDensityIsAFixedPoint) {
  for (const KernelKind kind : kKernels) {
    for (const DensityDiffusion form : kForms) {
      testing::State s =
          testing::lattice_state(1.0, 1.0, 0.05, testing::at_rest, 0.2, Lattice::hex, 1.5);
      std::fill(s.particles.density.begin(), s.particles.density.end(), 1.0);
      const Rates r = evaluate(s, form, kind);
      EXPECT_EQ(max_abs(r.rate), 0.0) << to_string(form) << " " << to_string(kind);
    }
  }
}

// Mass is exactly conserved: sum_i (m_i / rho_i) D_i = 0, to 1e-13 of sum_i |m_i D_i /
// rho_i|, for equal and unequal masses, every form and kernel; and the term is not zero.
TEST(DensityDiffusion, ConservesMassExactly) {
  for (const bool unequal : {false, true}) {
    for (const KernelKind kind : kKernels) {
      for (const DensityDiffusion form : kForms) {
        testing::State s = noisy_state(unequal);
        const std::vector<double> d = diffusion_of(s, form, kind);
        double sum = 0.0, scale = 0.0;
        for (std::size_t i = 0; i < d.size(); ++i) {
          const double v = s.particles.mass[i] / s.particles.density[i];
          sum += v * d[i];
          scale += std::abs(v * d[i]);
        }
        EXPECT_GT(scale, 1e-3) << to_string(form);
        EXPECT_LE(std::abs(sum), 1e-13 * scale) << to_string(form) << " " << to_string(kind);
      }
    }
  }
}

// The sign, from a pair computed by hand: two particles at rest 0.8 h apart, rho_i = 1,
// rho_j = 1.02. D_i = delta h c psi_ij . grad_i W_ij m_j / rho_j with psi . grad W =
// -2 (rho_j - rho_i) F(r) > 0 (F < 0): the thinner particle gains density, the denser
// loses it, and m_i D_i / rho_i = -m_j D_j / rho_j.
TEST(DensityDiffusion, DensityRisesTowardADenserNeighbour) {
  for (const KernelKind kind : kKernels) {
    testing::State s;
    s.params.smoothing_length = 0.05;
    s.params.fluid.sound_speed = 10.0;
    const double h = s.params.smoothing_length, r = 0.8 * h, m = 0.002;
    s.particles.resize(2);
    s.particles.x = {0.5, 0.5 + 0.6 * r};
    s.particles.y = {0.5, 0.5 + 0.8 * r};
    s.particles.mass = {m, m};
    s.particles.id = {0, 1};
    s.particles.density = {1.0, 1.02};
    const std::vector<double> d = diffusion_of(s, DensityDiffusion::molteni, kind);
    const std::size_t i = s.particles.id[0] == 0 ? 0 : 1, j = 1 - i;
    const double expected =
        kDelta * h * 10.0 * (-2.0 * 0.02 * Kernel(kind, h).gradient_factor(r)) * m / 1.02;
    EXPECT_GT(d[i], 0.0) << to_string(kind);
    EXPECT_LT(d[j], 0.0) << to_string(kind);
    EXPECT_NEAR(d[i], expected, 1e-12 * expected) << to_string(kind);
    EXPECT_NEAR(d[i] * m / 1.0, -d[j] * m / 1.02, 1e-12 * expected * m);
  }
}

// The hydrostatic form leaves a hydrostatic column alone: a fluid at rest in a box closed
// along y under gravity g = -9.81 e_y, with the hydrostatic density rho = rho0 + rho0 g
// (H - y) / c_s^2 of the isothermal EOS (c_s^2 = c^2 / gamma), gets D = 0 from Fourtakas et
// al.'s form (to 1e-10 of Molteni & Colagrossi's term) and from Antuono et al.'s
// (renormalised gradients are exact for a linear field), while the plain form of Molteni
// & Colagrossi changes the density at the top and bottom rows, where the neighbours are
// one-sided: the density of the column would drift away from hydrostatic balance.
TEST(DensityDiffusion, HydrostaticFormLeavesAHydrostaticColumnAlone) {
  testing::State s =
      testing::lattice_state(1.0, 1.0, 0.05, testing::at_rest, 0.0, Lattice::square, 1.3);
  s.params.domain.periodic_y = false;
  s.params.fluid.gravity_y = -9.81;
  const double c2 = s.params.fluid.sound_speed * s.params.fluid.sound_speed;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    s.particles.density[i] = 1.0 + 9.81 * (1.0 - s.particles.y[i]) / c2;
  const double plain = max_abs(diffusion_of(s, DensityDiffusion::molteni));
  EXPECT_GT(plain, 1e-3);
  EXPECT_LE(max_abs(diffusion_of(s, DensityDiffusion::fourtakas)), 1e-10 * plain);
  EXPECT_LE(max_abs(diffusion_of(s, DensityDiffusion::antuono)), 1e-10 * plain);
}

/// The diffusion's internal-energy rate sum_i m_i P_i D_i (P = (p - pb) / rho^2 = du/drho)
/// for the rates d of diffusion_of(), and the sum of its terms' magnitudes (the scale).
std::array<double, 2> internal_energy_rate(const testing::State& s, const std::vector<double>& d) {
  const EquationOfStateModel eos(s.params.fluid);
  double power = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double rho = s.particles.density[i];
    const double term =
        s.particles.mass[i] * (eos.pressure(rho) - eos.background_pressure()) / (rho * rho) * d[i];
    power += term;
    scale += std::abs(term);
  }
  return {power, scale};
}

// Energy: the diffusion changes the internal energy sum_i m_i u(rho_i) at the rate
// sum_i m_i (p_i - pb) / rho_i^2 D_i; the heating rate (integrated into dissipated_energy,
// which total_energy includes) gains minus that rate, so total_energy stays conserved.
// Checked to 1e-12 of sum_i |m_i P_i D_i| on the noisy state (no viscosity: the heating
// without diffusion is zero).
TEST(DensityDiffusion, HeatingAccountsForTheInternalEnergyItChanges) {
  for (const DensityDiffusion form : kForms) {
    testing::State s = noisy_state(true);
    // Tait (S-16): with the isothermal EOS and no background pressure P / rho^2 = c^2 / rho,
    // so the total sum_i m_i P_i / rho_i^2 D_i = c^2 sum_i (m_i / rho_i) D_i vanishes with
    // the mass balance (measured 6e-16 of a scale of 55) and could not tell a missing term.
    s.params.fluid.eos = EquationOfState::tait;
    s.params.fluid.gamma = 7.0;
    const Rates on = evaluate(s, form);
    EXPECT_EQ(evaluate(s, DensityDiffusion::none).heating, 0.0);
    const auto [power, scale] = internal_energy_rate(s, diffusion_of(s, form));
    EXPECT_GT(std::abs(power), 1e-3 * scale) << to_string(form);  // a total that can fail
    EXPECT_NEAR(on.heating, -power, 1e-12 * scale) << to_string(form);
  }
}

// With viscosity too, the heating (taken from the sweep's rates when the diffusion is on) is
// the viscous terms' heating, as the sweep sums it pair by pair with the diffusion off, plus
// the diffusion's -sum_i m_i P_i D_i: for the artificial, the laminar and both, every form,
// to 1e-12 of the terms' scale. A viscous power missing from (or doubled in) the rates'
// heating would be ~the viscous heating itself, which is checked to be no smaller than 1e-3
// of the scale.
TEST(DensityDiffusion, HeatingWithViscosityAddsTheViscousHeating) {
  struct Viscous {
    double alpha, beta, nu;
  };
  for (const Viscous viscous :
       {Viscous{0.5, 1.0, 0.0}, Viscous{0.0, 0.0, 0.05}, Viscous{0.5, 1.0, 0.05}}) {
    for (const DensityDiffusion form : kForms) {
      testing::State s = noisy_state(true);
      s.params.fluid.eos = EquationOfState::tait;  // as above: a total that does not vanish
      s.params.fluid.gamma = 7.0;
      s.params.fluid.viscosity.alpha = viscous.alpha;
      s.params.fluid.viscosity.beta = viscous.beta;
      s.params.fluid.viscosity.kinematic = viscous.nu;
      const double viscous_heating = evaluate(s, DensityDiffusion::none).heating;
      const auto [power, terms] = internal_energy_rate(s, diffusion_of(s, form));
      const double scale = std::abs(viscous_heating) + terms;
      SCOPED_TRACE(::testing::Message()
                   << to_string(form) << ", alpha " << viscous.alpha << ", nu " << viscous.nu);
      EXPECT_GT(viscous_heating, 1e-3 * scale);  // the viscosity heats: a sum that can fail
      EXPECT_NEAR(evaluate(s, form).heating, viscous_heating - power, 1e-12 * scale);
    }
  }
}

// The sweep's term equals a direct O(N^2) sum over minimum images of
//   D_i = delta h c sum_j psi_ij . grad_i W_ij m_j / rho_j
// with the renormalised gradients of Antuono et al. computed here from their definition,
// to 1e-10 of the largest |D_i|, for every kernel.
TEST(DensityDiffusion, SweepEqualsADirectSum) {
  for (const KernelKind kind : kKernels) {
    testing::State s = noisy_state(true);
    const std::vector<double> d = diffusion_of(s, DensityDiffusion::antuono, kind);
    const Particles& p = s.particles;
    const std::size_t n = p.size();
    const double h = s.params.smoothing_length, c = s.params.fluid.sound_speed;
    const Kernel kernel(kind, h);
    auto separation = [&](std::size_t i, std::size_t j) {
      return std::array<double, 2>{std::remainder(p.x[i] - p.x[j], 1.0),
                                   std::remainder(p.y[i] - p.y[j], 1.0)};
    };
    std::vector<std::array<double, 2>> g(n);
    for (std::size_t i = 0; i < n; ++i) {
      double m[2][2] = {{0, 0}, {0, 0}}, b[2] = {0, 0};
      for (std::size_t j = 0; j < n; ++j) {
        const auto [dx, dy] = separation(i, j);
        const double r = std::hypot(dx, dy);
        if (j == i || r >= 2.0 * h) continue;
        const double v = p.mass[j] / p.density[j], f = kernel.gradient_factor(r);
        const double rji[2] = {-dx, -dy}, grad[2] = {f * dx, f * dy};
        for (int a = 0; a < 2; ++a) {
          for (int e = 0; e < 2; ++e)
            m[a][e] += v * rji[a] * grad[e];
          b[a] += (p.density[j] - p.density[i]) * grad[a] * v;
        }
      }
      const double det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
      // <grad rho>_a = sum_e L_ae b_e with L = M^-1 (M is symmetric here)
      g[i] = {(m[1][1] * b[0] - m[0][1] * b[1]) / det, (m[0][0] * b[1] - m[1][0] * b[0]) / det};
    }
    double worst = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      double sum = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        const auto [dx, dy] = separation(i, j);
        const double r = std::hypot(dx, dy);
        if (j == i || r >= 2.0 * h) continue;
        const double psi_x =
            2.0 * (p.density[j] - p.density[i]) * (-dx) / (r * r) - (g[i][0] + g[j][0]);
        const double psi_y =
            2.0 * (p.density[j] - p.density[i]) * (-dy) / (r * r) - (g[i][1] + g[j][1]);
        const double f = kernel.gradient_factor(r);
        sum += (psi_x * f * dx + psi_y * f * dy) * p.mass[j] / p.density[j];
      }
      worst = std::max(worst, std::abs(kDelta * h * c * sum - d[i]));
    }
    EXPECT_LE(worst, 1e-10 * max_abs(d)) << to_string(kind);
    EXPECT_GT(max_abs(d), 1e-3);
  }
}

// Antuono's gradient prepared before the evaluation (ForceEvaluator::prepare_density_gradient,
// for particle shifting's mean density change) is the one the evaluation uses, once: on the
// same densities the evaluation's bits are those of an evaluation that computes it itself;
// prepared from other densities it changes the rates; the evaluation after that computes
// its own again. Its density sums are added to the given array; the other forms refuse it.
TEST(DensityDiffusion, APreparedGradientIsUsedByTheNextEvaluationOnly) {
  testing::State s = noisy_state(true);
  const double h = s.params.smoothing_length;
  const ForceModel model = continuity_model(s, DensityDiffusion::antuono, KernelKind::wendland_c2);
  NeighborGrid grid(s.params.domain, 2.0 * h);
  testing::sort_by_cell(s.particles, grid);
  const auto bits = [](const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() &&
           std::equal(a.begin(), a.end(), b.begin(),
                      [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; });
  };
  Particles alone = s.particles;
  ForceEvaluator(model).evaluate(alone, grid);

  Particles p = s.particles;
  ForceEvaluator evaluator(model);
  std::vector<double> summation(p.mass.begin(), p.mass.begin() + static_cast<long>(p.size()));
  evaluator.prepare_density_gradient(p, grid, summation.data());
  evaluator.evaluate(p, grid);
  EXPECT_TRUE(bits(p.density_rate, alone.density_rate));
  EXPECT_TRUE(bits(p.ax, alone.ax));
  EXPECT_TRUE(bits(p.ay, alone.ay));
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_GT(summation[i], p.mass[i]) << i;  // the neighbours' m_j f(q) were added

  // From other densities: a different gradient, so other rates; then the next evaluation's
  // own again.
  Particles q = s.particles;
  for (std::size_t i = 0; i < q.size(); ++i)
    q.density[i] *= 1.0 + 0.01 * std::cos(7.7 * static_cast<double>(i));
  evaluator.prepare_density_gradient(q, grid, summation.data());
  Particles r = s.particles;
  evaluator.evaluate(r, grid);
  EXPECT_FALSE(bits(r.density_rate, alone.density_rate));
  EXPECT_TRUE(bits(r.ax, alone.ax));  // the gradient is the diffusion's alone
  Particles t = s.particles;
  evaluator.evaluate(t, grid);
  EXPECT_TRUE(bits(t.density_rate, alone.density_rate));

  ForceEvaluator molteni(continuity_model(s, DensityDiffusion::molteni, KernelKind::wendland_c2));
  EXPECT_FALSE(molteni.needs_density_gradient());
  EXPECT_TRUE(evaluator.needs_density_gradient());
  EXPECT_THROW(molteni.prepare_density_gradient(p, grid, summation.data()), std::logic_error);
}

// The option is refused without continuity density.
TEST(DensityDiffusion, NeedsContinuityDensity) {
  SimulationParams p;
  p.fluid.diffusion.form = DensityDiffusion::molteni;
  try {
    check_fields(p, false);
    FAIL() << "accepted diffusion with summation density";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.field(), "fluid.diffusion.form");
  }
  p.fluid.density = DensityMethod::continuity;
  EXPECT_NO_THROW(check_fields(p, false));
}

}  // namespace
}  // namespace sph
