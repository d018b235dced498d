// The pair sweeps' copies (pair_sweeps.hpp), baseline x86-64, AVX2 and AVX-512, give the
// same bits: the same operations in the same order on blocks of four neighbours (AVX-512:
// two a register, their sums added in block order), lanes summed in a fixed order, no fused
// multiply-add. So a result does not depend on the CPU.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core_fixtures.hpp"
#include "sph/kernel.hpp"
#include "sph/neighbor_grid.hpp"
#include "sph/pair_sweeps.hpp"

namespace sph {
namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

/// A jittered hex lattice with a compressing flow (so that Pi_ij acts), sorted into the
/// order of `grid`, with densities and p/rho^2 that vary from particle to particle.
struct Inputs {
  testing::State s;
  NeighborGrid grid;
  std::vector<double> p_over_rho2;
  explicit Inputs(bool equal_masses)
      : s(testing::lattice_state(1.0, 0.8, 0.025, testing::several_modes, 0.2, Lattice::hex, 1.4)),
        grid(s.params.domain, 2.0 * s.params.smoothing_length) {
    Particles& p = s.particles;
    testing::sort_by_cell(p, grid);
    p_over_rho2.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto k = static_cast<double>(i);
      if (!equal_masses) p.mass[i] *= 1.0 + 0.3 * std::sin(7.0 * k);
      p.density[i] = 1.0 + 0.01 * std::cos(3.0 * k);
      p_over_rho2[i] = 100.0 * (1.0 + 0.02 * std::sin(5.0 * k));
    }
  }
};

std::vector<double> density_sums(const Inputs& in, bool uniform, int threads, sweeps::Isa isa,
                                 KernelKind kernel = KernelKind::cubic_spline) {
  const Particles& p = in.s.particles;
  std::vector<double> sum(p.size(), 1.0);
  sweeps::density_pairs({&in.grid, threads, in.s.params.smoothing_length, p.x.data(), p.y.data(),
                         p.mass.data(), sum.data(), uniform, kernel},
                        isa);
  return sum;
}

struct ForceSums {
  std::vector<double> ax, ay, rate, heat;
};
/// The kernel and the density diffusion of a force sweep (off: the scenes' default).
struct Extras {
  KernelKind kernel = KernelKind::cubic_spline;
  double diffusion = 0.0;  ///< delta h c; 0 = off
  const std::vector<double>* gradient = nullptr;
  const std::vector<double>* inverse_density = nullptr;
  const std::vector<double>* diffusion_density = nullptr;  ///< 2 C rho
};
ForceSums force_sums(const Inputs& in, sweeps::Viscosity viscosity, bool continuity, bool uniform,
                     int threads, sweeps::Isa isa, const Extras& extras = {}) {
  const Particles& p = in.s.particles;
  const std::size_t n = p.size();
  ForceSums out{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0),
                std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  // Monaghan's alpha = 0.5, beta = 1, eta^2 = 0.01 and c = 10 (the scenes' sound speed);
  // the laminar nu = 0.01 (taylor_green_viscous.toml's).
  sweeps::force_pairs(
      {.grid = &in.grid,
       .threads = threads,
       .smoothing_length = in.s.params.smoothing_length,
       .eta2 = 0.01,
       .alpha_c = 0.5 * 10.0,
       .beta = 1.0,
       .kinematic_viscosity = 0.01,
       .x = p.x.data(),
       .y = p.y.data(),
       .vx = p.vx.data(),
       .vy = p.vy.data(),
       .mass = p.mass.data(),
       .density = p.density.data(),
       .p_over_rho2 = in.p_over_rho2.data(),
       .ax = out.ax.data(),
       .ay = out.ay.data(),
       .density_rate = out.rate.data(),
       .heating = out.heat.data(),
       .viscosity = viscosity,
       .continuity = continuity,
       .uniform = uniform,
       .kernel = extras.kernel,
       .diffusion = extras.diffusion,
       .hydrostatic_x = extras.diffusion != 0.0 ? 0.3 : 0.0,
       .hydrostatic_y = extras.diffusion != 0.0 ? -1.1 : 0.0,
       .density_gradient_x = extras.gradient ? extras.gradient->data() : nullptr,
       .density_gradient_y = extras.gradient ? extras.gradient->data() : nullptr,
       .inverse_density = extras.inverse_density ? extras.inverse_density->data() : nullptr,
       .diffusion_density = extras.diffusion_density ? extras.diffusion_density->data() : nullptr},
      isa);
  return out;
}

// The vector copies of the sweeps this build has and this CPU runs: AVX2, AVX-512.
std::vector<sweeps::Isa> vector_copies() {
  std::vector<sweeps::Isa> copies;
  for (const sweeps::Isa isa : {sweeps::Isa::avx2, sweeps::Isa::avx512}) {
    if (sweeps::available(isa)) copies.push_back(isa);
  }
  return copies;
}

// The baseline copy exists in every build; the widest copy that runs is the one picked.
TEST(PairSweeps, BaselineIsAlwaysAvailableAndTheWidestIsPreferred) {
  EXPECT_TRUE(sweeps::available(sweeps::Isa::baseline));
  EXPECT_TRUE(sweeps::available(sweeps::best_isa()));
  if (sweeps::available(sweeps::Isa::avx512)) {
    EXPECT_EQ(sweeps::best_isa(), sweeps::Isa::avx512);
  } else if (sweeps::available(sweeps::Isa::avx2)) {
    EXPECT_EQ(sweeps::best_isa(), sweeps::Isa::avx2);
  }
}

// Every variant of both sweeps (equal and unequal masses; no viscosity, artificial, laminar
// and both; with and without continuity density), on 1 and 2 threads: each vector copy's
// sums (AVX2; AVX-512, two blocks a register) equal the baseline's bit for bit, and are not
// all zero (the sweep ran); each viscous term heats (the flow is not rigid) and changes the
// accelerations. ~1700 particles.
TEST(PairSweeps, EveryVectorCopyGivesTheBaselineBits) {
  if (vector_copies().empty()) {
    GTEST_SKIP() << "no vector copy in this build or on this CPU";
  }
  using sweeps::Isa;
  for (const bool equal : {true, false}) {
    const Inputs in(equal);
    for (const int threads : {1, 2}) {
      const std::vector<double> base = density_sums(in, equal, threads, Isa::baseline);
      for (const Isa isa : vector_copies()) {
        EXPECT_TRUE(same_bits(base, density_sums(in, equal, threads, isa))) << sweeps::name(isa);
      }
      EXPECT_GT(base[0], 1.0);  // 1 on entry, plus the neighbours' m f(q) > 0
      using sweeps::Viscosity;
      for (const Viscosity viscosity :
           {Viscosity::none, Viscosity::artificial, Viscosity::laminar, Viscosity::both}) {
        for (const bool continuity : {false, true}) {
          const ForceSums a = force_sums(in, viscosity, continuity, equal, threads, Isa::baseline);
          for (const Isa isa : vector_copies()) {
            const ForceSums b = force_sums(in, viscosity, continuity, equal, threads, isa);
            SCOPED_TRACE(::testing::Message()
                         << sweeps::name(isa) << ", equal masses " << equal << ", viscosity "
                         << static_cast<int>(viscosity) << ", continuity " << continuity
                         << ", threads " << threads);
            EXPECT_TRUE(same_bits(a.ax, b.ax));
            EXPECT_TRUE(same_bits(a.ay, b.ay));
            EXPECT_TRUE(same_bits(a.rate, b.rate));
            EXPECT_TRUE(same_bits(a.heat, b.heat));
          }
          EXPECT_NE(a.ax[0], 0.0);
          if (continuity) {
            EXPECT_NE(a.rate[0], 0.0);
          }
          double heat = 0.0;
          for (const double v : a.heat)
            heat += v;
          if (viscosity != Viscosity::none) {
            EXPECT_GT(heat, 0.0);  // the compressing flow heats
            const ForceSums inviscid =
                force_sums(in, Viscosity::none, continuity, equal, threads, Isa::baseline);
            EXPECT_FALSE(same_bits(a.ax, inviscid.ax));
          }
          if (viscosity == Viscosity::both) {
            // Both terms heat: more than either alone.
            for (const Viscosity one : {Viscosity::artificial, Viscosity::laminar}) {
              const ForceSums part = force_sums(in, one, continuity, equal, threads, Isa::baseline);
              double part_heat = 0.0;
              for (const double v : part.heat)
                part_heat += v;
              EXPECT_GT(heat, part_heat);
            }
          }
        }
      }
    }
  }
}

// The Wendland kernels and the density diffusion (with a hydrostatic part, with and without
// gradients) give the baseline's bits in every vector copy too, for every kernel, with no,
// artificial or laminar viscosity, equal and unequal masses, on 1 and 2 threads; the
// diffusion changes the rate, and the gradients change it again. With diffusion the sweep
// writes no heating (the caller takes it from the rates:
// DensityDiffusion.HeatingAccountsForTheInternalEnergyItChanges).
TEST(PairSweeps, EveryVectorCopyGivesTheBaselineBitsForEveryKernelAndTheDiffusion) {
  if (vector_copies().empty()) {
    GTEST_SKIP() << "no vector copy in this build or on this CPU";
  }
  using sweeps::Isa;
  for (const bool equal : {true, false}) {
    const Inputs in(equal);
    constexpr double kDiffusion = 0.004;  // C = delta h c
    std::vector<double> gradient(in.s.particles.size()), inverse(in.s.particles.size());
    std::vector<double> scaled(in.s.particles.size());
    for (std::size_t i = 0; i < gradient.size(); ++i) {
      gradient[i] = 0.5 * std::sin(2.3 * static_cast<double>(i));
      inverse[i] = 1.0 / in.s.particles.density[i];
      scaled[i] = 2.0 * kDiffusion * in.s.particles.density[i];
    }
    for (const KernelKind kernel :
         {KernelKind::cubic_spline, KernelKind::wendland_c2, KernelKind::wendland_c4}) {
      for (const int threads : {1, 2}) {
        for (const Isa isa : vector_copies()) {
          EXPECT_TRUE(same_bits(density_sums(in, equal, threads, Isa::baseline, kernel),
                                density_sums(in, equal, threads, isa, kernel)))
              << sweeps::name(isa);
        }
        for (const sweeps::Viscosity viscosity :
             {sweeps::Viscosity::none, sweeps::Viscosity::artificial, sweeps::Viscosity::laminar}) {
          for (const int form : {0, 1, 2}) {  // off, without and with gradients
            const double diffusion = form == 0 ? 0.0 : kDiffusion;
            const Extras extras{kernel, diffusion, form == 2 ? &gradient : nullptr,
                                form != 0 ? &inverse : nullptr, form != 0 ? &scaled : nullptr};
            const ForceSums a =
                force_sums(in, viscosity, true, equal, threads, Isa::baseline, extras);
            for (const Isa isa : vector_copies()) {
              const ForceSums b = force_sums(in, viscosity, true, equal, threads, isa, extras);
              SCOPED_TRACE(::testing::Message()
                           << sweeps::name(isa) << ", equal masses " << equal << ", kernel "
                           << static_cast<int>(kernel) << ", viscosity "
                           << static_cast<int>(viscosity) << ", diffusion " << form << ", threads "
                           << threads);
              EXPECT_TRUE(same_bits(a.ax, b.ax));
              EXPECT_TRUE(same_bits(a.ay, b.ay));
              EXPECT_TRUE(same_bits(a.rate, b.rate));
              EXPECT_TRUE(same_bits(a.heat, b.heat));
            }
            if (diffusion != 0.0) {
              const ForceSums off = force_sums(in, viscosity, true, equal, threads, Isa::baseline,
                                               Extras{kernel, 0.0, nullptr});
              EXPECT_FALSE(same_bits(a.rate, off.rate));
              EXPECT_TRUE(
                  std::all_of(a.heat.begin(), a.heat.end(), [](double v) { return v == 0.0; }));
            }
            if (form == 2) {
              const Extras plain{kernel, diffusion, nullptr, &inverse, &scaled};
              const ForceSums without =
                  force_sums(in, viscosity, true, equal, threads, Isa::baseline, plain);
              EXPECT_FALSE(same_bits(a.rate, without.rate));
            }
          }
        }
      }
    }
  }
}

/// The shift's pair sums (sweeps::shift_pairs) of `in` with volumes m / rho, R = 0.2 and the
/// anti-clumping exponent `exponent` (Sun et al.'s 4 by multiplication; a fraction by
/// std::pow): the concentration gradient (x, y), B (xx, xy, yy), U (xx, xy, yx, yy).
using ShiftResult = std::array<std::vector<double>, 9>;
/// With `summation`, the sweep also adds its density sums of `summation_kernel` there
/// (ShiftPairs::summation).
ShiftResult shift_sums(const Inputs& in, bool correct, int threads, sweeps::Isa isa,
                       KernelKind kernel = KernelKind::cubic_spline, double exponent = 4.0,
                       double* summation = nullptr,
                       KernelKind summation_kernel = KernelKind::cubic_spline) {
  const Particles& p = in.s.particles;
  const double h = in.s.params.smoothing_length, rho0 = in.s.params.fluid.rest_density;
  std::vector<double> volume(p.size()), inverse_reference(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    volume[i] = p.mass[i] / p.density[i];
    inverse_reference[i] = with_shape(
        kernel, [&](auto shape) { return 1.0 / shape.value(std::sqrt(p.mass[i] / rho0) / h); });
  }
  ShiftResult sums;
  for (std::vector<double>& sum : sums)
    sum.assign(p.size(), 0.0);
  sweeps::shift_pairs(
      {.grid = &in.grid,
       .threads = threads,
       .smoothing_length = h,
       .anti_clumping = 0.2,
       .anti_clumping_exponent = exponent,
       .x = p.x.data(),
       .y = p.y.data(),
       .vx = p.vx.data(),
       .vy = p.vy.data(),
       .volume = volume.data(),
       .inverse_reference = inverse_reference.data(),
       .sums = {sums[0].data(), sums[1].data(), sums[2].data(), sums[3].data(), sums[4].data(),
                sums[5].data(), sums[6].data(), sums[7].data(), sums[8].data()},
       .correct_velocity = correct,
       .kernel = kernel,
       .mass = p.mass.data(),
       .summation = summation,
       .summation_kernel = summation_kernel},
      isa);
  return sums;
}

bool same_bits(const ShiftResult& a, const ShiftResult& b) {
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!same_bits(a[k], b[k])) return false;
  }
  return true;
}

// The shift's sweep, each pair once in the row groups (as the force sweep): the same bits on
// 1 and 2 threads, and in each vector copy as in the baseline one, for every kernel, with and
// without the velocity correction's sums, equal and unequal masses, and an anti-clumping
// exponent by multiplication (4) and by std::pow (2.5).
TEST(PairSweeps, ShiftSumsAreTheSameOnEveryThreadCountAndInstructionSet) {
  using sweeps::Isa;
  for (const bool equal : {true, false}) {
    const Inputs in(equal);
    for (const KernelKind kernel :
         {KernelKind::cubic_spline, KernelKind::wendland_c2, KernelKind::wendland_c4}) {
      for (const bool correct : {true, false}) {
        for (const double exponent : {4.0, 2.5}) {
          SCOPED_TRACE(::testing::Message()
                       << "equal masses " << equal << ", kernel " << static_cast<int>(kernel)
                       << ", correct " << correct << ", exponent " << exponent);
          const ShiftResult one = shift_sums(in, correct, 1, Isa::baseline, kernel, exponent);
          EXPECT_TRUE(same_bits(one, shift_sums(in, correct, 2, Isa::baseline, kernel, exponent)));
          for (const Isa isa : vector_copies()) {
            EXPECT_TRUE(same_bits(one, shift_sums(in, correct, 1, isa, kernel, exponent)))
                << sweeps::name(isa);
            EXPECT_TRUE(same_bits(one, shift_sums(in, correct, 2, isa, kernel, exponent)))
                << sweeps::name(isa);
          }
          EXPECT_NE(one[0][0], 0.0);  // the sweep ran (a jittered lattice)
          if (correct) {
            EXPECT_GT(one[2][0], 0.5);  // B_xx: B ~ I on a (jittered) lattice
          } else {
            EXPECT_EQ(one[2][0], 0.0);  // B and U untouched
            EXPECT_EQ(one[5][0], 0.0);
          }
        }
      }
    }
  }
  if (vector_copies().empty())
    std::printf("no vector copy in this build or on this CPU: baseline on 1 and 2 threads only\n");
}

// The shift's sweep against the formulas written out (shifting.hpp) in plain doubles over
// every pair of particles, each with its minimum image, in the order of j, from i's side:
// the blocks of four, the forward stencil (j's terms from i's pair loop) and the lanes'
// summation change only the rounding. Tolerance
// 1e-12 of each sum's scale (the sum of the terms' magnitudes); ~50 terms per particle.
TEST(PairSweeps, ShiftSumsEqualTheFormulasOverAllPairs) {
  const Inputs in(false);
  const Particles& p = in.s.particles;
  const double h = in.s.params.smoothing_length, rho0 = in.s.params.fluid.rest_density;
  const double w = in.s.params.domain.width, hgt = in.s.params.domain.height;
  const CubicSpline kernel(h);
  const auto sums = shift_sums(in, true, 1, sweeps::best_isa());
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::array<double, 9> sum{}, scale{};
    const double inv_w_ref = 1.0 / kernel.value(std::sqrt(p.mass[i] / rho0));
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (j == i) continue;
      const double dx = min_image(p.x[i] - p.x[j], w, 0.5 * w);
      const double dy = min_image(p.y[i] - p.y[j], hgt, 0.5 * hgt);
      const double r = std::hypot(dx, dy);
      if (r >= kernel.support_radius()) continue;
      const double volume = p.mass[j] / p.density[j];
      const double gwx = kernel.gradient_factor(r) * dx, gwy = kernel.gradient_factor(r) * dy;
      const double weight = volume * (1.0 + 0.2 * std::pow(kernel.value(r) * inv_w_ref, 4.0));
      const double dvx = p.vx[j] - p.vx[i], dvy = p.vy[j] - p.vy[i];
      // B_yx = -V dy gwx is B_xy's -V dx gwy (the sweep keeps one of the two).
      const std::array<double, 9> terms = {
          weight * gwx,       weight * gwy,       -volume * dx * gwx,
          -volume * dx * gwy, -volume * dy * gwy, volume * dvx * gwx,
          volume * dvx * gwy, volume * dvy * gwx, volume * dvy * gwy};
      for (std::size_t k = 0; k < terms.size(); ++k) {
        sum[k] += terms[k];
        scale[k] += std::abs(terms[k]);
      }
    }
    std::array<double, 9> swept;
    for (std::size_t k = 0; k < swept.size(); ++k)
      swept[k] = sums[k][i];
    for (std::size_t k = 0; k < swept.size(); ++k) {
      ASSERT_GT(scale[k], 0.0);
      worst = std::max(worst, std::abs(swept[k] - sum[k]) / scale[k]);
    }
  }
  EXPECT_LT(worst, 1e-12);
  std::printf("shift sums against the formulas: largest relative difference %.2e\n", worst);
}

// The density sum the shift's sweep can take along (ShiftPairs::summation, for the shift's
// mean density change with continuity density): the same bits as density_pairs() with
// uniform false, for every pair of shift kernel and summation kernel, on 1 and 2 threads and
// in every instruction set's copy; and the shift's own sums are those of a sweep without it.
TEST(PairSweeps, ShiftSweepsDensitySumIsTheDensitySweepsBits) {
  using sweeps::Isa;
  const Inputs in(false);
  std::vector<Isa> isas = vector_copies();
  isas.insert(isas.begin(), Isa::baseline);
  const std::array<KernelKind, 3> kernels = {KernelKind::cubic_spline, KernelKind::wendland_c2,
                                             KernelKind::wendland_c4};
  for (const KernelKind shift_kernel : kernels) {
    for (const KernelKind sum_kernel : kernels) {
      SCOPED_TRACE(::testing::Message() << "shift kernel " << static_cast<int>(shift_kernel)
                                        << ", summation kernel " << static_cast<int>(sum_kernel));
      // density_sums() starts each sum at 1 (a self term): the same start here.
      const std::vector<double> expected = density_sums(in, false, 1, Isa::baseline, sum_kernel);
      const ShiftResult plain = shift_sums(in, true, 1, Isa::baseline, shift_kernel);
      for (const Isa isa : isas) {
        for (const int threads : {1, 2}) {
          std::vector<double> summation(expected.size(), 1.0);
          const ShiftResult sums =
              shift_sums(in, true, threads, isa, shift_kernel, 4.0, summation.data(), sum_kernel);
          EXPECT_TRUE(same_bits(summation, expected)) << "threads " << threads;
          EXPECT_TRUE(same_bits(sums, plain)) << "threads " << threads;
        }
      }
      EXPECT_GT(expected[0] - 1.0, in.s.particles.mass[0]);  // the neighbours' terms were added
    }
  }
}

/// Antuono's gradient sums (sweeps::gradient_pairs) of the field rho of `in`, volumes m / rho:
/// B (xx, xy, yy) and G (x, y).
using GradientResult = std::array<std::vector<double>, 5>;
/// With `summation`, the sweep also adds its density sums there (GradientPairs::summation).
GradientResult gradient_sums(const Inputs& in, int threads, sweeps::Isa isa, KernelKind kernel,
                             double* summation = nullptr) {
  const Particles& p = in.s.particles;
  std::vector<double> volume(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    volume[i] = p.mass[i] / p.density[i];
  GradientResult sums;
  for (std::vector<double>& sum : sums)
    sum.assign(p.size(), 0.0);
  sweeps::gradient_pairs({.grid = &in.grid,
                          .threads = threads,
                          .smoothing_length = in.s.params.smoothing_length,
                          .x = p.x.data(),
                          .y = p.y.data(),
                          .field = p.density.data(),
                          .volume = volume.data(),
                          .moment_xx = sums[0].data(),
                          .moment_xy = sums[1].data(),
                          .moment_yy = sums[2].data(),
                          .gradient_x = sums[3].data(),
                          .gradient_y = sums[4].data(),
                          .kernel = kernel,
                          .mass = summation != nullptr ? p.mass.data() : nullptr,
                          .summation = summation},
                         isa);
  return sums;
}

// The gradient's sweep: the same bits on 1 and 2 threads and in every instruction set, for
// every kernel and equal or unequal masses; and the same bits as the shift's sweep gives for
// B and, with rho for both velocity components, U's first row (the terms it replaces).
TEST(PairSweeps, GradientSumsAreTheShiftSumsOfTheDensityOnEveryThreadCountAndInstructionSet) {
  using sweeps::Isa;
  for (const bool equal : {true, false}) {
    Inputs in(equal);
    for (const KernelKind kernel :
         {KernelKind::cubic_spline, KernelKind::wendland_c2, KernelKind::wendland_c4}) {
      SCOPED_TRACE(::testing::Message()
                   << "equal masses " << equal << ", kernel " << static_cast<int>(kernel));
      const GradientResult one = gradient_sums(in, 1, Isa::baseline, kernel);
      const auto same = [&](const GradientResult& other) {
        for (std::size_t k = 0; k < one.size(); ++k) {
          if (!same_bits(one[k], other[k])) return false;
        }
        return true;
      };
      EXPECT_TRUE(same(gradient_sums(in, 2, Isa::baseline, kernel)));
      for (const Isa isa : vector_copies()) {
        EXPECT_TRUE(same(gradient_sums(in, 1, isa, kernel))) << sweeps::name(isa);
        EXPECT_TRUE(same(gradient_sums(in, 2, isa, kernel))) << sweeps::name(isa);
      }
      Particles& p = in.s.particles;
      const std::vector<double> vx = p.vx, vy = p.vy;
      p.vx = p.density;
      p.vy = p.density;
      const ShiftResult shift = shift_sums(in, true, 1, Isa::baseline, kernel);
      p.vx = vx;
      p.vy = vy;
      EXPECT_TRUE(same_bits(one[0], shift[2]));  // B
      EXPECT_TRUE(same_bits(one[1], shift[3]));
      EXPECT_TRUE(same_bits(one[2], shift[4]));
      EXPECT_TRUE(same_bits(one[3], shift[5]));  // sum V (rho_j - rho_i) grad W = U_x.
      EXPECT_TRUE(same_bits(one[4], shift[6]));
      EXPECT_GT(one[0][0], 0.5);  // B ~ I on a (jittered) lattice
      EXPECT_NE(one[3][0], 0.0);  // the densities vary: a gradient
    }
  }
}

// The density sum the gradient's sweep can take along (GradientPairs::summation, for the
// shift's mean density change with Antuono's diffusion): the same bits as density_pairs()
// with uniform false, for every kernel and equal or unequal masses, on 1 and 2 threads and
// in every instruction set's copy; and the gradient's own sums are those of a sweep
// without it.
TEST(PairSweeps, GradientSweepsDensitySumIsTheDensitySweepsBits) {
  using sweeps::Isa;
  std::vector<Isa> isas = vector_copies();
  isas.insert(isas.begin(), Isa::baseline);
  for (const bool equal : {true, false}) {
    const Inputs in(equal);
    for (const KernelKind kernel :
         {KernelKind::cubic_spline, KernelKind::wendland_c2, KernelKind::wendland_c4}) {
      SCOPED_TRACE(::testing::Message()
                   << "equal masses " << equal << ", kernel " << static_cast<int>(kernel));
      // density_sums() starts each sum at 1 (a self term): the same start here.
      const std::vector<double> expected = density_sums(in, false, 1, Isa::baseline, kernel);
      const GradientResult plain = gradient_sums(in, 1, Isa::baseline, kernel);
      for (const Isa isa : isas) {
        for (const int threads : {1, 2}) {
          std::vector<double> summation(expected.size(), 1.0);
          const GradientResult sums = gradient_sums(in, threads, isa, kernel, summation.data());
          EXPECT_TRUE(same_bits(summation, expected))
              << sweeps::name(isa) << ", threads " << threads;
          for (std::size_t k = 0; k < sums.size(); ++k)
            EXPECT_TRUE(same_bits(sums[k], plain[k])) << sweeps::name(isa) << ", sum " << k;
        }
      }
      EXPECT_GT(expected[0] - 1.0, in.s.particles.mass[0]);  // the neighbours' terms were added
    }
  }
}

}  // namespace
}  // namespace sph
