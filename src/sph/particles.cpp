#include "particles.hpp"

#include <algorithm>

#include "parallel.hpp"

namespace sph {

void Particles::resize(std::size_t n) {
  for_each_particle_field([&](const auto& field) {
    using T = typename std::decay_t<decltype(field)>::Element;
    (this->*field.member).resize(n, T{});
  });
}

void Particles::permute(const std::vector<std::uint32_t>& order) {
  for_each_particle_field([&](const auto& field) {
    auto& values = this->*field.member;
    std::decay_t<decltype(values)> reordered(values.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      reordered[k] = values[order[k]];
    values.swap(reordered);
  });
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
  parallel_for(n, thread_count(threads), kIndexChunk,
               [&](std::int64_t k) { to[k] = from[index[k]]; });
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
  for_each_particle_field([&](const auto& field) {
    using T = typename std::decay_t<decltype(field)>::Element;
    sph::permute_prefix(this->*field.member, order, scratch.buffer<T>(), threads);
  });
}

void Particles::permute_state_prefix(const std::vector<std::uint32_t>& order, Scratch& scratch,
                                     int threads, bool density_is_state) {
  for_each_particle_field([&](const auto& field) {
    using T = typename std::decay_t<decltype(field)>::Element;
    const bool state =
        field.evaluation == FieldEvaluation::keeps ||
        (density_is_state && field.evaluation == FieldEvaluation::overwrites_with_summation);
    if (state) sph::permute_prefix(this->*field.member, order, scratch.buffer<T>(), threads);
  });
}

}  // namespace sph
