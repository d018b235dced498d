#pragma once
/// \file pair_sweeps.hpp
/// The pair sweeps: the two of a force evaluation (forces.hpp), the density gradient of
/// Antuono's diffusion (ForceEvaluator::density_gradient) and particle shifting's
/// (shifting.hpp), compiled three times: for baseline x86-64, for AVX2 and for AVX-512, chosen
/// at run time by what the CPU has.
///
/// All copies run the pair loops on blocks of four neighbours (two SSE2 registers, one AVX2
/// register, or with AVX-512 two blocks as the halves of one register of eight) with the
/// same operations on each lane in the same order, no fused multiply-add, each block's
/// terms added to a particle's sums in the same order, and the four lanes summed as
/// (l0 + l1) + (l2 + l3): they give the same bits (tests/pair_sweeps_test.cpp), so a result
/// does not depend on the CPU it ran on.

#include <cstdint>

#include "neighbor_grid.hpp"
#include "spline_pieces.hpp"

namespace sph::sweeps {

/// (S-11) without its normalisation: sum[i] += sum_j m_j f(q_ij) over the pairs i != j
/// within the support, each pair once (sum[] holds the self terms on entry), with m = 1
/// for all when `uniform`.
struct DensityPairs {
  const NeighborGrid* grid;
  int threads;  ///< >= 1
  double smoothing_length;
  const double* x;
  const double* y;
  const double* mass;
  double* sum;
  bool uniform;
  KernelKind kernel = KernelKind::cubic_spline;  ///< f(q) of W = sigma/h^2 f(q)
};

/// The viscous terms of a force sweep (ViscosityParams): each variant is its own compiled
/// loop, so a sweep without a term does none of its work.
enum class Viscosity : std::uint8_t {
  none,
  artificial,  ///< Pi_ij (S-20, S-21)
  laminar,     ///< Morris, Fox & Zhu (1997), ForcePairs::kinematic_viscosity
  both,        ///< artificial and laminar
};

/// The momentum equation's pair terms, each pair once (ForceEvaluator::force_sweep): adds
/// to ax, ay (and density_rate; heating is set) the sums of the pairs, with m = 1 for all
/// when `uniform`. The arrays are zero on entry.
struct ForcePairs {
  const NeighborGrid* grid;
  int threads;  ///< >= 1
  double smoothing_length;
  double eta2;     ///< Pi_ij's eta^2 (S-21)
  double alpha_c;  ///< alpha c (S-20)
  double beta;     ///< beta (S-20)
  /// nu of the laminar viscosity (Morris et al. 1997, ViscosityParams), with mu = rho nu:
  ///   a_i += m_j K v_ij,  a_j -= m_i K v_ij,
  ///   K = nu (rho_i + rho_j) (r_ij . grad_i W_ij) / (rho_i rho_j (r^2 + eta_l^2 h^2)) <= 0,
  /// and the heating gains -m_i m_j K |v_ij|^2 >= 0, the power the pair loses.
  double kinematic_viscosity = 0.0;
  double laminar_eta2 = 0.01;  ///< eta_l^2 (Morris et al. 1997: 0.01)
  const double* x;
  const double* y;
  const double* vx;
  const double* vy;
  const double* mass;
  const double* density;
  const double* p_over_rho2;
  double* ax;
  double* ay;
  double* density_rate;  ///< continuity only
  /// Viscosity without diffusion: m_i times the sum of its forward pairs' heating. With
  /// diffusion the sweep writes none: the caller takes the whole heating from the rates
  /// (ForceEvaluator::force_sweep).
  double* heating;
  Viscosity viscosity;
  bool continuity;
  bool uniform;
  KernelKind kernel = KernelKind::cubic_spline;  ///< grad W of W = sigma/h^2 f(q)
  /// Density diffusion (DiffusionParams, continuity only): with C = delta h c, A = 2 C rho
  /// (diffusion_density), grad_i W_ij = F r_ij, and
  ///   s = F [(A_i - A_j) - C (2 k + G_i + G_j) . r_ij]   (= C psi_ij . grad_i W_ij),
  ///   d rho_i/dt += s m_j / rho_j,  d rho_j/dt -= s m_i / rho_i.
  /// k is the
  /// hydrostatic density gradient (Fourtakas; else 0), G the renormalised density gradient
  /// (Antuono; both arrays or neither: null is G = 0, and then the sweep's own copy loads
  /// no gradient). diffusion = 0: off.
  double diffusion = 0.0;  ///< C = delta h c
  double hydrostatic_x = 0.0;
  double hydrostatic_y = 0.0;
  const double* density_gradient_x = nullptr;
  const double* density_gradient_y = nullptr;
  const double* inverse_density = nullptr;    ///< 1 / rho (diffusion only): no division per pair
  const double* diffusion_density = nullptr;  ///< A = 2 C rho (diffusion only)
};

/// The sums of the shift's pair loop (ParticleShifter, shifting.hpp), one array each
/// [particles], with V_j = m_j / rho_j and dx_i = sqrt(m_i / rho0), over the neighbours
/// j != i of each particle i:
struct ShiftSums {
  /// sum_j V_j [1 + R (W_ij / W(dx_i))^n] grad_i W_ij [1/length] (Sun et al. 2017 eq. 7)
  double* gradient_x;
  double* gradient_y;
  /// B = sum_j V_j (r_j - r_i) (x) grad_i W_ij [-] (Randles & Libersky 1996): symmetric
  /// (grad_i W_ij is parallel to r_i - r_j), so B_yx is B_xy
  double* moment_xx;
  double* moment_xy;
  double* moment_yy;
  /// U = sum_j V_j (v_j - v_i) (x) grad_i W_ij [1/time]
  double* velocity_xx;
  double* velocity_xy;
  double* velocity_yx;
  double* velocity_yy;
};

/// The pair loop of particle shifting (ParticleShifter): adds the ShiftSums of every
/// particle of the grid to its arrays (zero on entry), each pair once (the forward
/// stencil, as the force sweep), grad_j W_ji = -grad_i W_ij:
///   i gains V_j [1 + R (W_ij / W(dx_i))^n] g,  j gains -V_i [1 + R (W_ij / W(dx_j))^n] g,
///   both -V (r_i - r_j) (x) g in B and V (v_j - v_i) (x) g in U (V the other's volume),
/// with g = grad_i W_ij.
struct ShiftPairs {
  const NeighborGrid* grid;
  int threads;  ///< >= 1
  double smoothing_length;
  double anti_clumping;           ///< R [-]
  double anti_clumping_exponent;  ///< n [-]
  const double* x;
  const double* y;
  const double* vx;
  const double* vy;
  const double* volume;  ///< V = m / rho [length^2]
  /// 1 / f(dx_i / h) [-], f the kernel's shape (W = sigma/h^2 f): W_ij / W(dx_i) =
  /// f(q_ij) / f(dx_i / h)
  const double* inverse_reference;
  ShiftSums sums;
  /// B and U too (the Taylor velocity correction); else their arrays are not touched (they
  /// may be null).
  bool correct_velocity;
  KernelKind kernel = KernelKind::cubic_spline;  ///< W and grad W of W = sigma/h^2 f(q)
  /// Where non-null, also (S-11) without its normalisation in summation_kernel's shape, as
  /// DensityPairs with `uniform` false and these masses: summation[i] += sum_j m_j f(q_ij)
  /// over the same pairs, the same terms in the same order, so the same bits as
  /// density_pairs() (the shift's sums need not use the same kernel).
  const double* mass = nullptr;
  double* summation = nullptr;
  KernelKind summation_kernel = KernelKind::cubic_spline;
};

/// The sums of Antuono et al.'s (2010) renormalised gradient of a field f (ForceEvaluator's
/// density gradient, with f = rho), over the neighbours j != i of each particle i, each pair
/// once (the forward stencil), with V_j = m_j / rho_j and g = grad_i W_ij (grad_j W_ji = -g):
///   B_i = sum_j V_j (r_j - r_i) (x) g  [-]   (i gains -V_j d (x) g, j gains -V_i d (x) g,
///                                             d = r_i - r_j; symmetric: xy stands for yx)
///   G_i = sum_j V_j (f_j - f_i) g  [f/length]  (i gains V_j (f_j - f_i) g, j gains
///                                               V_i (f_j - f_i) g)
/// added to its five arrays (zero on entry). The same terms in the same order as the
/// shift's B and U (ShiftPairs with f for both velocity components), so the same bits,
/// with five sums per pair where that sweep has nine.
struct GradientPairs {
  const NeighborGrid* grid;
  int threads;  ///< >= 1
  double smoothing_length;
  const double* x;
  const double* y;
  const double* field;   ///< f
  const double* volume;  ///< V = m / rho [length^2]
  double* moment_xx;
  double* moment_xy;
  double* moment_yy;
  double* gradient_x;
  double* gradient_y;
  KernelKind kernel = KernelKind::cubic_spline;  ///< grad W of W = sigma/h^2 f(q)
  /// Where non-null, also (S-11) without its normalisation, of the same kernel, as
  /// DensityPairs with `uniform` false and these masses: summation[i] += sum_j m_j f(q_ij)
  /// over the same pairs, the same terms in the same order, so the same bits as
  /// density_pairs() (ShiftPairs::summation likewise).
  const double* mass = nullptr;
  double* summation = nullptr;
};

/// The instruction sets the sweeps are compiled for.
enum class Isa { baseline, avx2, avx512 };

/// Whether this build has the `isa` sweeps and this CPU can run them.
bool available(Isa isa);
/// The fastest available: avx512 where the CPU has it (AVX-512 F, VL and DQ), else avx2
/// where it has that.
Isa best_isa();
/// "baseline", "avx2" or "avx512".
const char* name(Isa isa);

void density_pairs(const DensityPairs& in, Isa isa = best_isa());
void force_pairs(const ForcePairs& in, Isa isa = best_isa());
void shift_pairs(const ShiftPairs& in, Isa isa = best_isa());
void gradient_pairs(const GradientPairs& in, Isa isa = best_isa());

// One set per instruction set (pair_sweeps.inl); call them through the functions above.
namespace baseline {
void density_pairs(const DensityPairs& in);
void force_pairs(const ForcePairs& in);
void shift_pairs(const ShiftPairs& in);
void gradient_pairs(const GradientPairs& in);
}  // namespace baseline
namespace avx2 {
void density_pairs(const DensityPairs& in);
void force_pairs(const ForcePairs& in);
void shift_pairs(const ShiftPairs& in);
void gradient_pairs(const GradientPairs& in);
}  // namespace avx2
namespace avx512 {
void density_pairs(const DensityPairs& in);
void force_pairs(const ForcePairs& in);
void shift_pairs(const ShiftPairs& in);
void gradient_pairs(const GradientPairs& in);
}  // namespace avx512

}  // namespace sph::sweeps
