#include "particles.hpp"

#include <algorithm>

#include "parallel.hpp"

namespace sph {

void Particles::resize(std::size_t n) {
  for (auto* v : {&x, &y, &vx, &vy, &ax, &ay, &mass, &density, &pressure, &density_rate}) {
    v->resize(n, 0.0);
  }
  id.resize(n, 0);
  kind.resize(n, ParticleKind::fluid);
}

namespace {
template <class T>
void permute_array(std::vector<T>& values, const std::vector<std::uint32_t>& order) {
  std::vector<T> reordered(values.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    reordered[k] = values[order[k]];
  values.swap(reordered);
}
}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& order) {
  for (auto* v : {&x, &y, &vx, &vy, &ax, &ay, &mass, &density, &pressure, &density_rate}) {
    permute_array(*v, order);
  }
  permute_array(id, order);
  permute_array(kind, order);
}

template <class T>
void permute_prefix(std::vector<T>& values, const std::vector<std::uint32_t>& order,
                    std::vector<T>& scratch, int threads) {
  if (values.size() < order.size()) return;
  scratch.resize(values.size());
  const auto n = static_cast<std::int64_t>(order.size());
  const T* from = values.data();
  const std::uint32_t* index = order.data();
  T* to = scratch.data();
#pragma omp parallel for schedule(static) num_threads(thread_count(threads))
  for (std::int64_t k = 0; k < n; ++k)
    to[k] = from[index[k]];
  std::copy(values.begin() + n, values.end(), scratch.begin() + n);
  values.swap(scratch);
}

template void permute_prefix(std::vector<double>&, const std::vector<std::uint32_t>&,
                             std::vector<double>&, int);
template void permute_prefix(std::vector<std::uint32_t>&, const std::vector<std::uint32_t>&,
                             std::vector<std::uint32_t>&, int);
template void permute_prefix(std::vector<ParticleKind>&, const std::vector<std::uint32_t>&,
                             std::vector<ParticleKind>&, int);

void Particles::permute_prefix(const std::vector<std::uint32_t>& order, Scratch& scratch,
                               int threads) {
  for (auto* v : {&x, &y, &vx, &vy, &ax, &ay, &mass, &density, &pressure, &density_rate}) {
    sph::permute_prefix(*v, order, scratch.real, threads);
  }
  sph::permute_prefix(id, order, scratch.index, threads);
  sph::permute_prefix(kind, order, scratch.kind, threads);
}

void Particles::permute_state_prefix(const std::vector<std::uint32_t>& order, Scratch& scratch,
                                     int threads, bool density_is_state) {
  for (auto* v : {&x, &y, &vx, &vy, &mass}) {
    sph::permute_prefix(*v, order, scratch.real, threads);
  }
  if (density_is_state) sph::permute_prefix(density, order, scratch.real, threads);
  sph::permute_prefix(id, order, scratch.index, threads);
  sph::permute_prefix(kind, order, scratch.kind, threads);
}

}  // namespace sph
