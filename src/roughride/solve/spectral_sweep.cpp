// spectral_sweep: independent spectral analyses spread over the cores,
// one case per work item.
#include "roughride/parallel.hpp"
#include "roughride/solve/spectral.hpp"

namespace roughride {

std::vector<SpectralResult> spectral_sweep(std::span<const SpectralCase> cases, int jobs) {
  std::vector<SpectralResult> results(cases.size());
  const auto errors = detail::parallel_for(cases.size(), detail::worker_count(cases.size(), jobs), [&](std::size_t i) {
    results[i] = spectral_analysis(*cases[i].model, cases[i].road, cases[i].options);
  });
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return results;
}

}  // namespace roughride
